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
#include "stats/stats.h"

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
/// 1 − cos θmax of (radius, distance), s²/(1 + √(1 − s²)) in long double: to full relative
/// precision however small the sphere (1 − exactCosThetaMax rounds to 0 below R/d ≈ 3e-10).
long double exactOneMinusCosThetaMax(double radius, double distance);

/// The exact variance of ONE sample (one direction or point) of each strategy, in channel k,
/// at a case with one light wholly above the horizon and nothing in the way.
struct SampleVariances {
    double naive = 0, area = 0, cone = 0;
};
SampleVariances sampleVariances(const ProbeCase& c, int channel);

/// The law of ONE naive sample at a case of sphere lights whose cones seen from x are disjoint,
/// nothing in the way and x outside every light (naiveLawKnown): the direction ω is uniform over
/// x's hemisphere, and the sample's weight in channel k is W = 2·ρ·Lₑ·(n·ω) when ω lies in the
/// cone of a light of radiance Lₑ, else 0 (a rare hit times a large weight for a small light).
/// naiveMgfMinusOne returns an upper bound on E[e^{s·W}] − 1 within 1/4096 of each light's
/// range of W: the hit probability of each of 4096 bins of n·ω by quadrature over the part of
/// each cone above the horizon (cached per geometry), each bin taken at the end that makes
/// e^{sW} larger, summed over the lights. Its central difference at 0 is the exact mean.
bool naiveLawKnown(const ProbeCase& c);
double naiveMgfMinusOne(const ProbeCase& c, int channel, double s);
/// The largest weight one naive sample can have in channel k: 2·ρ·Lₑ of the brightest light.
double naiveMaxWeight(const ProbeCase& c, int channel);

/// The test of the naive estimator's mean at such a case: `reps` estimates of `samples`
/// samples each, whose mean is `mean`, are the average of n = samples·reps independent samples
/// of the law above. Chernoff's bound on that sum, P(|T/n − μ| ≥ |x − μ|) ≤ 2·exp(−n·I(x)) with
/// I(x) = sup_θ (θx − log E[e^{θW}]), is the p-value: valid whatever the shape of the law (a
/// false failure has probability at most α), where the t-test's normal approximation is not.
/// The statistic is n·I(x); `label` reads "n·I = 12.3 over 40000 samples".
HypothesisTest naiveMeanTest(const ProbeCase& c, int channel, double mean, std::size_t reps,
                             int samples);

/// Predicted means of catalogued mistakes, RGB, at a case of lights wholly above the horizon:
/// area samples counted as Lₑ·cos θ·4πR² (not converted to solid angle: cos θ′/r² missing).
Vec3 areaWithoutSolidAngle(const ProbeCase& c);

} // namespace mc::grade::lab5cases
