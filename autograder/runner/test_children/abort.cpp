// Calls std::abort(), as a failed assert() does.
#include "channel.h"

#include <cstdlib>

int main(int argc, char** argv) {
    return mc::grade::runProbe(argc, argv,
                               [](const mc::grade::ProbeArgs&, auto&) { std::abort(); });
}
