// Closes stdout and stderr early, keeps running for 0.3 s, then hands over its result.
#include "channel.h"

#include <chrono>
#include <cstdio>
#include <thread>
#include <unistd.h>

int main(int argc, char** argv) {
    return mc::grade::runProbe(argc, argv, [](const mc::grade::ProbeArgs&, auto& channel) {
        std::printf("closing stdout now\n");
        std::fflush(stdout);
        close(1);
        close(2);
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
        channel.put("still_running", 1.0);
    });
}
