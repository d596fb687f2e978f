// The exact answer of lab 6's diffuse-hit case (lobe_math.h), for the judge.
//
// At normal incidence the lobe's axis is +z, so a direction ωᵢ at θ from it has cos α = cos θᵢ =
// cos θ, and the Phong glossy part weighs it by k_s·(n+2)/(2π)·cosⁿθ·cos θ. A direction meets the
// plane of D at p = (x, y, h) with cos θ = h/r (r = |p|) and dω = (h/r)·dA/r². On the diffuse
// frame it brings ρ/π·Lₑ·Ē(p), Ē the lower light's irradiance per unit radiance at p on D's lit
// side (Lambert's polygon formula, labs/04_area_light/irradiance.h); on the hole's light, whose
// back it meets, nothing. So
//     E[glossyReflection] = k_s·(n+2)/(2π) · ρ/π · Lₑ · ∫_frame (h/r)^(n+2)·Ē(p)/r² dA.
// Directions that miss D see nothing.
#pragma once

#include "mc/math.h"

namespace mc::grade::lab6 {

/// The mean of one call of glossyReflection() at the diffuse-hit case, RGB: the same for D facing
/// x and facing away. By composite Gauss-Legendre with `pieces` pieces a side (the integrand is
/// smooth; 16 resolve its peak, of width about 1/√n, to about 12 digits).
Vec3 diffuseHitMean(int pieces = 16);

/// What a glossyReflection() that also counts the emission of a light's back side adds to the
/// exact mean: k_s·(n+2)/(2π)·Lₑ·∫_hole (h/r)^(n+2)/r² dA, RGB.
Vec3 backEmissionExcess(int pieces = 16);

/// What every call's estimate lies within, RGB, for any glossyReflection() that keeps the
/// contract: each sample's weight f·cos θᵢ/pdf is k_s·(n+2)/(n+1)·cos θᵢ ≤ k_s·(n+2)/(n+1), and
/// each of directLight()'s light samples Lₑ·cos θ·cos θ′·A/r² ≤ Lₑ·A/d² (D and the lower light
/// are parallel at distance d, so cos θ = cos θ′ = d/r ≤ 1 and r ≥ d; the hole's light is in D's
/// plane and gives D nothing), times ρ/π.
Vec3 diffuseHitBound();

} // namespace mc::grade::lab6
