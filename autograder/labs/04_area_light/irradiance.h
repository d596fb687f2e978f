// Exact direct light at lab 4's probe points, for the judge: Lambert's formula for polygons.
//
// The irradiance at x (normal n) from a polygon of uniform radiance L, wholly above x's horizon
// and unoccluded, is E = L·(1/2)·|Σᵢ Θᵢ·(n·γ̂ᵢ)| over its edges (vᵢ, vᵢ₊₁), with Θᵢ the angle the
// edge subtends at x and γ̂ᵢ the unit normal of the plane through x and the edge (Lambert 1760;
// Arvo 1995). A polygon that reaches below the horizon is clipped to it first; an occluder
// (convex, between x and the light) is projected from x onto the light's plane and the part of
// the light it hides is subtracted. A disc is a regular polygon of the same area with 4096
// sides (relative error below 1e-9).
#pragma once

#include "cases.h"

#include <vector>

namespace mc::grade::lab4cases {

/// ∫ cos θ dω over the polygon `poly` (planar, convex, vertices in order) as seen from x with
/// normal n, the part below the horizon clipped away: the irradiance per unit radiance.
double polygonIrradiance(const std::vector<Vec3>& poly, const Vec3& x, const Vec3& n);

/// The light's outline as a polygon (a disc: 4096 sides, same area).
std::vector<Vec3> lightPolygon(const LightSpec& light);

/// The exact outgoing radiance ρ/π·E at the case's point, RGB: every light's front side seen
/// from x, minus what the blockers hide. Requires each blocker to lie wholly between x and
/// each light's plane (the cases are made so).
Vec3 exactRadiance(const ProbeCase& c);

/// Sutherland–Hodgman: the part of convex polygon `poly` with dot(p, planeNormal) ≥ offset.
std::vector<Vec3> clipToHalfSpace(const std::vector<Vec3>& poly, const Vec3& planeNormal,
                                  double offset);

} // namespace mc::grade::lab4cases

namespace mc::grade::lab4cases {

/// The exact variance, in channel `channel`, of one call of the reference estimator at the case:
/// k × k jittered points on its single quad light, unoccluded, as the contract asks. (1/k⁴) Σ
/// over cells of each cell's variance, by Gauss–Legendre quadrature cell by cell.
double jitteredVariance(const ProbeCase& c, int k, int channel);

} // namespace mc::grade::lab4cases
