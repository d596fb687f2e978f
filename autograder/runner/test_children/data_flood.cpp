// Hands over argv[1] doubles at once: more result data than the runner allows.
#include "channel.h"

#include <string>
#include <vector>

int main(int argc, char** argv) {
    return mc::grade::runProbe(argc, argv, [](const mc::grade::ProbeArgs& args, auto& channel) {
        channel.put("flood", std::vector<double>(std::stoul(args.args.at(0)), 1.0));
    });
}
