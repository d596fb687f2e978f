// Forks a grandchild that sleeps forever and hands over its pid. argv[1]: "loop" (the child then
// loops forever too) or "exit" (the child finishes normally, leaving the grandchild behind).
#include "channel.h"

#include <string>
#include <unistd.h>

int main(int argc, char** argv) {
    return mc::grade::runProbe(argc, argv, [](const mc::grade::ProbeArgs& args, auto& channel) {
        pid_t grandchild = fork();
        if (grandchild == 0) {
            for (;;)
                pause();
        }
        channel.put("grandchild_pid", static_cast<double>(grandchild));
        if (args.args.at(0) == "loop") {
            for (;;)
                pause();
        }
    });
}
