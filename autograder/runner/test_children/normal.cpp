// A well-behaved probe: hands over values (special doubles included), a text, and its arguments.
#include "channel.h"

#include <cstdio>
#include <limits>

int main(int argc, char** argv) {
    return mc::grade::runProbe(argc, argv, [](const mc::grade::ProbeArgs& args, auto& channel) {
        std::printf("normal probe running\n");
        channel.put("estimate", 0.25);
        channel.put("special", {-0.0, std::numeric_limits<double>::infinity(),
                                std::numeric_limits<double>::quiet_NaN(),
                                std::numeric_limits<double>::denorm_min(), 1e308, -1e-308});
        channel.put("empty", std::vector<double>{});
        std::string joined;
        for (const std::string& a : args.args)
            joined += a + "|";
        channel.putText("args", joined);
    });
}
