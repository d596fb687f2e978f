// Lab 1, reference solution.
#include "integrate.h"

#include <cmath>

namespace lab1 {

double integrate(int n, mc::Rng& rng) {
    double sum = 0.0;
    for (int i = 0; i < n; ++i)
        sum += mc::lectureIntegrand(rng.uniform());
    return sum / n;
}

Estimate integrateWithError(int n, mc::Rng& rng) {
    // Welford's update: the naive Σf² − n·mean² cancels badly when the variance is small.
    double mean = 0.0, m2 = 0.0;
    for (int i = 0; i < n; ++i) {
        double f = mc::lectureIntegrand(rng.uniform());
        double delta = f - mean;
        mean += delta / (i + 1);
        m2 += delta * (f - mean);
    }
    double sampleVariance = m2 / (n - 1);
    return {mean, std::sqrt(sampleVariance / n)};
}

} // namespace lab1
