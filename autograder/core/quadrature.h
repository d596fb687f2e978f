// Deterministic integrals for the grader's predictions: what a correct solution, and each
// catalogued mistake, should produce on average.
#pragma once

#include <functional>

namespace mc::grade {

/// ∫_a^b f(x) dx by composite 10-point Gauss-Legendre on `pieces` equal pieces. Exact for
/// polynomials of degree 19 on each piece; for the smooth integrands of the labs, 64 pieces give
/// about 15 digits.
double integrate1D(const std::function<double(double)>& f, double a, double b, int pieces = 64);

} // namespace mc::grade
