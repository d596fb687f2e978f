// Exact answers at lab 7's probe cases, and the range every conforming estimator stays in.
//
// The ranges make the tests valid whatever the law of the student's estimator: a bounded value
// is judged by the empirical Bernstein bound (stats.h), which holds for every law on its range,
// where a t-test's normal approximation fails for rare large hits (BSDF sampling of a small
// light). Each range follows from the contract alone (path_tracing.h), so it holds for every
// conforming estimator, not only the reference:
//   - a BSDF-sampled direction's weight f·cos/pdf is at most ρ/P_d + k_s·(n+2)/((n+1)(1 − P_d))
//     per channel (the mixture's pdf is at least each part's share of it), and Russian roulette
//     with q ≥ min(1, max β) keeps β ≤ max(1, β before it);
//   - a light sample's f·Lₑ·cos θ/pdf = f·Lₑ·cos θ·A·|cos θ′|/(r²·pmf) is at most
//     f_max·Lₑ·A/(pmf·h²), h the distance from x to the light's plane; a sphere's
//     f·Lₑ·cos θ/(pmf·p_cone) at most f_max·Lₑ·2π(1 − cos θmax)/pmf;
//   - an MIS weight is at most 1, and a light sample's weighted term at most f·cos·Lₑ/p_bsdf
//     (for the power heuristic half of that; the contract allows the balance heuristic too),
//     for each light sampled: one chosen by power, or every light of the scene (both conform).
#pragma once

#include "labs/07_path_tracing/cases.h"

#include <functional>
#include <utility>
#include <vector>

namespace mc::grade::lab7 {

enum class Strategy { Bsdf = 0, Nee = 1, Mis = 2 };
const char* strategyFunction(Strategy s); ///< "pathTraceBsdf", ...

/// Every conforming estimator's mean at a furnace case: Lₑ·(1 + a + … + a^maxDepth), RGB.
Vec3 exactFurnace(const PathCase& c);
/// Every conforming estimator's mean at a direct-light case (maxDepth 1): Σ over lights of
/// ∫ f·Lₑ·cos θ dω over each light's front side, RGB (Lambert's formula for a diffuse floor,
/// quadrature for the glossy one).
Vec3 exactDirect(const PathCase& c);

/// The largest value one call of a conforming estimator of `strategy` can return at case c, per
/// channel; for next-event estimation in a furnace case deeper than one bounce, +inf (its light
/// samples near the cube's edges are unbounded: see furnaceNeeTruncation).
Vec3 estimateRange(const PathCase& c, Strategy strategy);

/// Furnace NEE beyond one bounce: values are capped at this multiple of the exact mean before
/// the one-sided test "not too high" (a capped value's mean is at most the true mean).
inline constexpr double kFurnaceNeeTruncation = 3.0;

/// Light sampling at probe p: the mean of Σ_channels Lₑ·max(0, n·wi)/pdf over sampleLight()'s
/// samples (0 for no sample), Σ over lights of Lₑ·E, and the largest value one sample can give.
double exactLightMean(const LightProbe& p);
double lightSampleRange(const LightProbe& p);

/// The unit front normal of a quad, triangle or disc light.
Vec3 planarLightNormal(const Scene& scene, const Light& light);
/// Whether x sees the light's front side: in front of a planar light's plane, outside a sphere.
bool seesFront(const Scene& scene, const Light& light, const Vec3& x);

/// Each light's probability of being chosen, as light_power.h defines it.
std::vector<double> lightPmf(const Scene& scene);

} // namespace mc::grade::lab7
