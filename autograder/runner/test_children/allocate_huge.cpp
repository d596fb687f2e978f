// Allocates 50 GB. Argument "caught": inside runProbe, which reports the bad_alloc;
// "uncaught": outside it, so the bad_alloc ends the program through std::terminate (SIGABRT).
#include "channel.h"

#include <cstring>
#include <vector>

namespace {
// Kept in a global so that no compiler may elide the allocation (clang removes a new/delete pair
// whose memory never escapes).
std::vector<char> huge;
void allocate() {
    huge.assign(std::size_t{50} << 30, 1); // filled: touched, not just reserved
}
} // namespace

int main(int argc, char** argv) {
    if (argc > 1 && std::strcmp(argv[1], "uncaught") == 0) {
        allocate();
        return 0;
    }
    return mc::grade::runProbe(argc, argv, [](const mc::grade::ProbeArgs&, auto&) { allocate(); });
}
