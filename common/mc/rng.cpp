#include "mc/rng.h"

namespace mc {

std::uint64_t mixBits(std::uint64_t v) {
    v ^= v >> 30;
    v *= 0xbf58476d1ce4e5b9ULL;
    v ^= v >> 27;
    v *= 0x94d049bb133111ebULL;
    v ^= v >> 31;
    return v;
}

Rng Rng::forPixelSample(std::uint64_t seed, std::uint64_t pixelIndex, std::uint64_t sampleIndex) {
    // Stream per pixel, state per (seed, sample): distinct pixels never share a sequence.
    return Rng(mixBits(seed ^ mixBits(sampleIndex + 0x9e3779b97f4a7c15ULL)),
               mixBits(pixelIndex ^ seed));
}

std::uint32_t Rng::uniformInt(std::uint32_t bound) {
    // Lemire's rejection: reject the 2^32 mod bound lowest values.
    std::uint32_t threshold = (~bound + 1u) % bound;
    for (;;) {
        std::uint32_t r = nextUInt32();
        if (r >= threshold) return r % bound;
    }
}

} // namespace mc
