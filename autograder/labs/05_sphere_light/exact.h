// Exact answers at lab 5's probe points, for the judge.
//
// A sphere light (centre c, radius R) seen from x at distance d > R fills the cone of
// half-angle θmax, sin θmax = R/d, about a = (c − x)/d. The irradiance per unit radiance is
// ∫_cone max(0, n·ω) dω: π·sin²θmax·cos θc when the cone lies wholly above x's horizon
// (cos θc = n·a), otherwise by quadrature: with n·ω = cos θ·cos α + sin θ·sin α·cos φ in the
// cone's polar coordinates, the φ integral of max(0, ·) is closed-form, and the θ integral is
// Gauss–Legendre, split where the horizon starts and stops cutting the rings.
#pragma once

#include "cases.h"

namespace mc::grade::lab5cases {

/// ∫_cone max(0, n·ω) dω by quadrature; any position of the cone (d > R).
double coneIrradiance(const Vec3& x, const Vec3& n, const Vec3& centre, double radius);
/// π·sin²θmax·cos θc, valid when wholly above x's horizon (whollyAbove).
double closedFormIrradiance(const Vec3& x, const Vec3& n, const Vec3& centre, double radius);
/// θc + θmax < π/2 (with a margin of 1e-9 rad).
bool whollyAbove(const Vec3& x, const Vec3& n, const Vec3& centre, double radius);

/// The exact radiance ρ/π·Σ Lₑ·E of a case, RGB: 0 for Known::Zero, the d → R⁺ limit ρ·Lₑ
/// summed over the lights for Known::Bounded (the upper bound).
Vec3 exactRadiance(const ProbeCase& c);

/// cos θmax of (radius, distance) in long double (64-bit significand): 1 − s²/(1 + √(1 − s²)),
/// accurate to ~1e-19, far below the half-ulp of a double near 1 (5.6e-17).
long double exactCosThetaMax(double radius, double distance);

/// The exact variance of ONE sample (one direction or point) of each strategy, in channel k,
/// at a case with one light wholly above the horizon and nothing in the way.
struct SampleVariances {
    double naive = 0, area = 0, cone = 0;
};
SampleVariances sampleVariances(const ProbeCase& c, int channel);

/// Predicted means of catalogued mistakes, RGB, at a case of lights wholly above the horizon:
/// area samples counted as Lₑ·cos θ·4πR² (not converted to solid angle: cos θ′/r² missing).
Vec3 areaWithoutSolidAngle(const ProbeCase& c);

} // namespace mc::grade::lab5cases
