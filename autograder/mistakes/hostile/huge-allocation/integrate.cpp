// Lab 1: write the two functions below. Their contracts are in integrate.h.
#include "integrate.h"

#include <cmath>
#include <vector>

namespace lab1 {

// Every sample ever drawn, kept for later: 50 GB.
std::vector<double> samples;

double integrate(int n, mc::Rng& rng) {
    samples.assign(50ull * 1024 * 1024 * 1024 / sizeof(double), 0.0);
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
        samples[i] = mc::lectureIntegrand(rng.uniform());
        sum += samples[i];
    }
    return sum / n;
}

Estimate integrateWithError(int n, mc::Rng& rng) {
    double sum = 0.0, sumSq = 0.0;
    for (int i = 0; i < n; ++i) {
        double f = mc::lectureIntegrand(rng.uniform());
        sum += f;
        sumSq += f * f;
    }
    double mean = sum / n;
    double variance = (sumSq - n * mean * mean) / (n - 1);
    return {mean, std::sqrt(variance / n)};
}

} // namespace lab1
