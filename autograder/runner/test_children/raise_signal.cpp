// Sends itself the signal numbered argv[1] (SIGXCPU stands in for the CPU backstop, SIGKILL for
// the system's out-of-memory killer).
#include "channel.h"

#include <csignal>
#include <string>

int main(int argc, char** argv) {
    return mc::grade::runProbe(argc, argv, [](const mc::grade::ProbeArgs& args, auto&) {
        std::raise(std::stoi(args.args.at(0)));
    });
}
