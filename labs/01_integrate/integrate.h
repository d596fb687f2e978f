// Lab 1: Monte Carlo integration of the lecture's f(x) = exp(sin(3x²)) over [0, 1].
//
// You write the two functions below in integrate.cpp. Everything else is given.
//
// The estimator. For X₁ … X_N independent and uniform on [0, 1),
//     F_N = (1/N) · Σᵢ f(Xᵢ)
// has expected value I = ∫₀¹ f(x) dx (it is unbiased) and variance σ²/N, where σ² = Var[f(X)].
// Its standard error is estimated from the same samples by s/√N, with the sample variance
//     s² = (1/(N−1)) · Σᵢ (f(Xᵢ) − F_N)².
#pragma once

#include "mc/integrand.h"
#include "mc/rng.h"

namespace lab1 {

/// The plain Monte Carlo estimate F_N of ∫₀¹ f(x) dx, f = mc::lectureIntegrand.
/// Draw exactly one number from rng.uniform() per sample (uniform on [0, 1)), for n samples:
/// the i-th sample is Xᵢ = uᵢ, the i-th number drawn (1 − uᵢ will do too), and nothing else is
/// drawn. The grader recomputes F_N from the same generator and requires your value to match it
/// to rounding (any summation order is fine). n ≥ 1. The lecture's integrate(N), with drand48()
/// replaced by the given generator.
double integrate(int n, mc::Rng& rng);

/// An estimate together with its estimated standard error.
struct Estimate {
    double value;         ///< F_N, as integrate() computes it
    double standardError; ///< s / √N, s² the unbiased sample variance of the f(Xᵢ)
};

/// F_N and its standard error from the same n samples, one rng.uniform() each, drawn as in
/// integrate(): both are recomputed by the grader from the same generator. n ≥ 2.
Estimate integrateWithError(int n, mc::Rng& rng);

} // namespace lab1
