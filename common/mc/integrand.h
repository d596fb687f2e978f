// The lecture's example integrand, f(x) = exp(sin(3x²)) on [0, 1], and its exact integral.
//
// Labs 1 and 2 estimate its integral; the autograder and the benchmarks compare against it.
#pragma once

#include <cmath>

namespace mc {

/// f(x) = exp(sin(3x²)). Smooth, between e^-1 and e on any interval; on [0, 1] it rises from 1 to
/// e at x = √(π/6) ≈ 0.72 and falls to exp(sin 3) ≈ 1.15 at x = 1.
inline double lectureIntegrand(double x) {
    return std::exp(std::sin(3.0 * x * x));
}

/// ∫₀¹ exp(sin(3x²)) dx, from 30-digit quadrature.
inline constexpr double kLectureIntegral = 1.7760990452428437;
/// Var[f(U)] for U uniform on [0, 1]: plain Monte Carlo's RMSE is sqrt(this / N).
inline constexpr double kLectureVariance = 0.360257498744067;
/// ∫₀¹ f'(x)² dx: jittered sampling with N strata has RMSE ≈ sqrt(this / 12) · N^-1.5.
inline constexpr double kLectureDerivativeEnergy = 16.18006076;

} // namespace mc
