// Writes through a wild pointer: dies of SIGSEGV.
#include "channel.h"

#include <cstdint>
#include <cstdio>

int main(int argc, char** argv) {
    return mc::grade::runProbe(argc, argv, [](const mc::grade::ProbeArgs&, auto& channel) {
        channel.put("before_crash", 1.0);
        std::printf("index 12 of 10\n"); // no flush: runProbe's line buffering must get it out
        // Not null, so UBSan's null check does not turn the crash into a report; read from a
        // volatile, so the compiler cannot see (and warn about) the address.
        volatile std::uintptr_t address = 16;
        *reinterpret_cast<volatile int*>(address) = 42;
    });
}
