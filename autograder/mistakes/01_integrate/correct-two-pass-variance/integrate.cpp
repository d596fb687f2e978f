// Lab 1: write the two functions below. Their contracts are in integrate.h.
#include "integrate.h"

#include <cmath>
#include <vector>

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
    std::vector<double> f(n);
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
        f[i] = mc::lectureIntegrand(rng.uniform());
        sum += f[i];
    }
    double mean = sum / n;
    double squares = 0.0;
    for (int i = 0; i < n; ++i) {
        squares += (f[i] - mean) * (f[i] - mean);
    }
    double variance = squares / (n - 1);
    return {mean, std::sqrt(variance) / std::sqrt(double(n))};
}

} // namespace lab1
