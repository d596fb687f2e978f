// Deterministic integrals for the grader's predictions: what a correct solution, and each
// catalogued mistake, should produce on average.
#pragma once

#include "mc/math.h"

#include <functional>
#include <vector>

namespace mc::grade {

/// The 10-point Gauss-Legendre rule on [-1, 1]: nodes ±kGauss10Nodes[i], weights
/// kGauss10Weights[i].
inline constexpr double kGauss10Nodes[5] = {0.1488743389816312, 0.4333953941292472,
                                            0.6794095682990244, 0.8650633666889845,
                                            0.9739065285171717};
inline constexpr double kGauss10Weights[5] = {0.2955242247147529, 0.2692667193099963,
                                              0.2190863625159820, 0.1494513491505806,
                                              0.0666713443086881};

/// ∫_a^b f(x) dx by composite 10-point Gauss-Legendre on `pieces` equal pieces. Exact for
/// polynomials of degree 19 on each piece; for the smooth integrands of the labs, 64 pieces give
/// about 15 digits.
double integrate1D(const std::function<double(double)>& f, double a, double b, int pieces = 64);

// ---------------------------------------------------------------------------------------------
// Cell integrals of 2D densities: the expected count of a histogram cell is N times the
// probability of the cell, and the cells of a histogram of a disc or triangle sampler straddle
// the domain's edge, where the density jumps. Both helpers below split the integral where the
// integrand is not smooth, so they stay accurate (to ~1e-13) on cut cells.

/// A probability density on the unit disc in polar form: the radius r and the angle θ are
/// independent, r with the CDF radialCdf (F(0) = 0, F(1) = 1, continuous and smooth on (0, 1]),
/// θ in (-π, π] with the density angularDensity (integrates to 1; smooth between consecutive
/// angularBreaks, which lie in (-π, π]). Its density with respect to area is a(θ)·F'(r)/r.
struct PolarDensity {
    std::function<double(double)> radialCdf;
    std::function<double(double)> angularDensity;
    std::vector<double> angularBreaks;
};

/// The probability of the rectangle [x0, x1] × [y0, y1] (x0 < x1, y0 < y1; any position) under
/// `d`: ∫ a(θ)·(F(r_out(θ)) − F(r_in(θ))) dθ over the rays from the origin that cross the
/// rectangle, with [r_in, r_out] the part of the ray inside it, cut at r = 1. The θ integral is
/// split at the rectangle's corners, the unit circle's crossings of its edges and the angular
/// breaks, and each smooth piece is integrated by integrate1D.
double polarDensityOverRect(const PolarDensity& d, double x0, double x1, double y0, double y1);

/// ∫ (c0 + c1·x + c2·y) over the intersection of the rectangle [x0, x1] × [y0, y1] with the
/// convex polygon `polygon` (vertices in counter-clockwise order): exact up to rounding (the
/// polygon is clipped, and a linear function integrates to area × value at the centroid).
double linearDensityOverRect(const std::vector<Vec2>& polygon, double c0, double c1, double c2,
                             double x0, double x1, double y0, double y1);

} // namespace mc::grade
