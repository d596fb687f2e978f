// Direction samplers on the hemisphere around a surface normal (given code, pbrt/Mitsuba style).
//
// Directions are in the local frame of mc::Frame: the normal is +z, so a direction's z is cos θ,
// θ its angle from the normal. Turn one into a world direction with Frame(n).toWorld(w).
//
// Each warp maps u in [0, 1)² to a unit vector with z > 0 (never on the horizon, so never a
// zero pdf), and each pdf is a density with respect to SOLID ANGLE (sr⁻¹) on the unit sphere.
// Estimating ∫ f(ω) dω with such samples: (1/N) Σ f(ωᵢ) / pdf(ωᵢ).
#pragma once

#include "mc/math.h"

namespace mc {

/// Uniform over the hemisphere z ≥ 0: cos θ = 1 − u.x, φ = 2π·u.y. u = (0, ·) gives the normal
/// (0, 0, 1); u.x → 1 approaches the horizon, with z = 1 − u.x > 0 for every u.x < 1.
Vec3 squareToUniformHemisphere(Vec2 u);

/// Density of squareToUniformHemisphere() per steradian: 1/(2π) for unit w with w.z ≥ 0, else 0.
double uniformHemispherePdf(const Vec3& w);

/// Cosine-weighted over the hemisphere (density cos θ / π): sin²θ = u.x, φ = 2π·u.y, which is
/// Malley's method (a uniform point on the unit disc lifted to the hemisphere). u = (0, ·)
/// gives the normal; for u.x < 1, z = √(1 − u.x) > 0, so the pdf is never 0 for a sample.
Vec3 squareToCosineHemisphere(Vec2 u);

/// Density of squareToCosineHemisphere() per steradian: w.z / π for unit w with w.z ≥ 0, else 0.
double cosineHemispherePdf(const Vec3& w);

} // namespace mc
