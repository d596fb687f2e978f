// Lab 1: write the two functions below. Their contracts are in integrate.h.
#include "integrate.h"

#include "mc/not_implemented.h"

#include <cmath>

namespace lab1 {

double integrate(int n, mc::Rng& rng) {
    // TODO: draw n uniform numbers x = rng.uniform(), average f(x) = mc::lectureIntegrand(x).
    (void)n;
    (void)rng;
    throw mc::NotImplemented("lab1::integrate");
}

Estimate integrateWithError(int n, mc::Rng& rng) {
    // TODO: the same average, and from the same samples the standard error s / sqrt(n), where
    // s² is the sample variance with the n - 1 divisor. One pass: keep the sum of f and of f².
    (void)n;
    (void)rng;
    throw mc::NotImplemented("lab1::integrateWithError");
}

} // namespace lab1
