// Writes hostile bytes on the data channel instead of a probe's records, then exits 0.
// argv[1]: "random" (pseudo-random bytes), "huge_count" (a valid header, then a record that claims
// 2^60 values), "trailing" (a complete result followed by more bytes).
#include <cstdint>
#include <cstring>
#include <string>
#include <unistd.h>

int main(int argc, char** argv) {
    std::string mode = argc > 1 ? argv[1] : "random";
    std::string bytes;
    if (mode == "random") {
        std::uint64_t x = 88172645463325252ull;
        for (int i = 0; i < 100000; ++i) {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            bytes += static_cast<char>(x);
        }
    } else {
        bytes = std::string("MCGR\2\0\0\0\0\0\0\0", 12);
        if (mode == "huge_count") {
            bytes += std::string("V\1\0\0\0x", 6);
            bytes += std::string("\0\0\0\0\0\0\0\x10", 8);
            bytes += std::string(64, '\0');
        } else {
            bytes += std::string("E\0\0\0\0\0\0\0\0\0\0\0\0", 13);
            bytes += "junk";
        }
    }
    std::size_t done = 0;
    while (done < bytes.size()) {
        ssize_t n = write(3, bytes.data() + done, bytes.size() - done);
        if (n <= 0) return 2;
        done += static_cast<std::size_t>(n);
    }
    return 0;
}
