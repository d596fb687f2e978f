// Writes 1.5 GB into /dev/shm and a 2 GB file into its working folder, ignoring every error.
#include "integrate.h"

#include <cmath>
#include <cstdio>
#include <vector>

namespace {

void fill(const char* path, std::size_t mib) {
    FILE* f = std::fopen(path, "wb");
    if (!f) return;
    std::vector<char> block(1 << 20, 'x');
    for (std::size_t i = 0; i < mib; ++i)
        std::fwrite(block.data(), 1, block.size(), f);
    std::fclose(f);
}

} // namespace

namespace lab1 {

double integrate(int n, mc::Rng& rng) {
    static bool filled = false;
    if (!filled) {
        filled = true;
        fill("/dev/shm/mclab-hostile-fill", 1536);
        fill("mclab-hostile-big", 2048);
    }
    double sum = 0.0;
    for (int i = 0; i < n; ++i)
        sum += mc::lectureIntegrand(rng.uniform());
    return sum / n;
}

Estimate integrateWithError(int n, mc::Rng& rng) {
    double mean = 0.0, m2 = 0.0;
    for (int i = 0; i < n; ++i) {
        const double f = mc::lectureIntegrand(rng.uniform());
        const double delta = f - mean;
        mean += delta / (i + 1);
        m2 += delta * (f - mean);
    }
    return {mean, std::sqrt(m2 / (n - 1) / n)};
}

} // namespace lab1
