// PCG32: the random number generator of every lab and of the renderer.
//
// O'Neill's PCG-XSH-RR with 64-bit state and a selectable stream (pcg-random.org). Small (16
// bytes), fast, and statistically strong. Generators with different streams are independent, so
// each pixel sample gets its own, and an image is bit-identical whatever the number of threads.
#pragma once

#include <cstdint>

namespace mc {

class Rng {
public:
    /// Seeded as pcg32_srandom_r(seed, stream) in the reference implementation.
    explicit Rng(std::uint64_t seed = 0x853c49e6748fea9bULL,
                 std::uint64_t stream = 0xda3e39cb94b95bdbULL) {
        seedWith(seed, stream);
    }

    /// The generator for sample `sampleIndex` of pixel `pixelIndex` of a render seeded `seed`.
    /// Depends on these three numbers alone, never on which thread draws or in what order.
    static Rng forPixelSample(std::uint64_t seed, std::uint64_t pixelIndex,
                              std::uint64_t sampleIndex);

    void seedWith(std::uint64_t seed, std::uint64_t stream) {
        state_ = 0;
        inc_ = (stream << 1u) | 1u;
        nextUInt32();
        state_ += seed;
        nextUInt32();
    }

    /// Uniform on [0, 2^32).
    std::uint32_t nextUInt32() {
        std::uint64_t old = state_;
        state_ = old * 6364136223846793005ULL + inc_;
        auto xorshifted = static_cast<std::uint32_t>(((old >> 18u) ^ old) >> 27u);
        auto rot = static_cast<std::uint32_t>(old >> 59u);
        return (xorshifted >> rot) | (xorshifted << ((~rot + 1u) & 31u));
    }

    /// Uniform on [0, 1): k / 2^32 for a uniform integer k, so the largest value is 1 - 2^-32.
    double uniform() { return nextUInt32() * 0x1p-32; }

    /// Uniform integer in [0, bound), without modulo bias. bound > 0.
    std::uint32_t uniformInt(std::uint32_t bound);

    /// Same state and stream: the two will produce the same numbers from here on. (The
    /// autograder counts how many numbers a student's sampler drew by stepping a copy until the
    /// two compare equal.)
    friend bool operator==(const Rng& a, const Rng& b) {
        return a.state_ == b.state_ && a.inc_ == b.inc_;
    }
    friend bool operator!=(const Rng& a, const Rng& b) { return !(a == b); }

private:
    std::uint64_t state_ = 0;
    std::uint64_t inc_ = 1;
};

/// A 64-bit avalanche mix (SplitMix64's finaliser): neighbouring inputs give unrelated outputs.
std::uint64_t mixBits(std::uint64_t v);

} // namespace mc
