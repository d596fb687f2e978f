// Lab 1 written as a student would, and correct: the base that the catalogue's lab 1 mistakes
// patch (their expect.json "base"), so that each differs from it by its mistake alone.
#include "integrate.h"

#include <cmath>

namespace lab1 {

double integrate(int n, mc::Rng& rng) {
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
        double x = rng.uniform();
        sum += mc::lectureIntegrand(x);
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
