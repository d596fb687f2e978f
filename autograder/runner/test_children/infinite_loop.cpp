// Never finishes (a loop with a side effect, so it is not undefined behaviour).
#include "channel.h"

int main(int argc, char** argv) {
    return mc::grade::runProbe(argc, argv, [](const mc::grade::ProbeArgs&, auto&) {
        volatile unsigned long spins = 0;
        for (;;)
            spins = spins + 1;
    });
}
