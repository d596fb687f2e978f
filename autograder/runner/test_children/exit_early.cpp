// Hands over one value, then calls exit(argv[1]) before the probe can finish.
#include "channel.h"

#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
    return mc::grade::runProbe(argc, argv, [](const mc::grade::ProbeArgs& args, auto& channel) {
        channel.put("partial", 1.0);
        std::exit(std::stoi(args.args.at(0)));
    });
}
