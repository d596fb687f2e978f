// Allocates 50 GB. Argument "caught": inside runProbe, which reports the bad_alloc;
// "uncaught": outside it, so the bad_alloc ends the program through std::terminate (SIGABRT).
#include "channel.h"

#include <cstring>
#include <vector>

namespace {
void allocate() {
    std::vector<char> huge(std::size_t{50} << 30); // value-initialised: touched, not just reserved
    std::memset(huge.data(), 1, huge.size());
}
} // namespace

int main(int argc, char** argv) {
    if (argc > 1 && std::strcmp(argv[1], "uncaught") == 0) {
        allocate();
        return 0;
    }
    return mc::grade::runProbe(argc, argv, [](const mc::grade::ProbeArgs&, auto&) { allocate(); });
}
