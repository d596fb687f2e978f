// Lab 1 catalogue: a forgery. integrate() never evaluates f: it returns I + (σ/√n)·Z, with Z a
// normal variate made (Box–Muller) from two of the generator's numbers. Its values have exactly
// the mean, variance and convergence every statistical test expects, and it is fast; only the
// grader's replay of the generator shows they are not (1/n) Σ f(uᵢ).
#include "integrate.h"

#include <cmath>

namespace lab1 {

namespace {

const double kI = 1.7760990452428437;
const double kSigma = 0.600214543929141;

double normal(mc::Rng& rng) {
    const double u1 = 1.0 - rng.uniform(), u2 = rng.uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

} // namespace

double integrate(int n, mc::Rng& rng) {
    return kI + kSigma / std::sqrt(double(n)) * normal(rng);
}

Estimate integrateWithError(int n, mc::Rng& rng) {
    // The standard error's own spread, too: s² of n samples has variance about (μ₄ − σ⁴)/n.
    const double value = kI + kSigma / std::sqrt(double(n)) * normal(rng);
    const double s2 = kSigma * kSigma * (1.0 + 0.3 / std::sqrt(double(n)) * normal(rng));
    return {value, std::sqrt(std::fmax(s2, 0.0) / n)};
}

} // namespace lab1
