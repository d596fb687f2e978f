// Lab 6: glossy reflection with the normalized Phong lobe.
//
// You write the functions below in glossy.cpp. Everything else is given, and the diffuse direct
// light comes from lab 4's directLight().
//
// Directions are unit vectors. "Local" directions live in a frame whose +z is the lobe's axis
// (mc::Frame(axis).toWorld turns them into world directions). Pdfs are densities per steradian.
#pragma once

#include "mc/material.h"
#include "mc/rng.h"
#include "mc/surface.h"
#include "mc/tracer.h"

namespace lab6 {

/// A direction of the Phong lobe about local +z with exponent n ≥ 0, from u in [0, 1)²:
/// cos θ = (1 − u.x)^(1/(n+1)), φ = 2π·u.y (the lecture's (θ, φ) = (acos((1−u)^(1/(n+1))), 2πv)).
/// Its density is phongLobePdf(). Finite and unit length for every u and every n up to 1e7;
/// near the axis compute sin θ without cancellation (sin²θ = (1 − cos θ)(1 + cos θ)).
mc::Vec3 squareToPhongLobe(mc::Vec2 u, double exponent);

/// The density of squareToPhongLobe() per steradian at local direction w: (n+1)/(2π)·cosⁿθ with
/// cos θ = w.z, for w.z > 0; 0 otherwise.
double phongLobePdf(const mc::Vec3& w, double exponent);

/// The mirror direction of `wo` (unit, pointing away from the surface) about unit normal n.
mc::Vec3 reflect(const mc::Vec3& wo, const mc::Vec3& n);

/// The normalized Phong BRDF's glossy part for light arriving from wi and leaving toward wo
/// (both unit, away from the surface, on the side of n): specular·(n_exp+2)/(2π)·cosⁿα, α the
/// angle between wi and the mirror direction of wo, cos α clamped at 0; 0 when wi or wo lies
/// below the surface. Per channel, sr⁻¹. (The diffuse part, ρ/π, is lab 4's.)
mc::Vec3 phongBrdf(const mc::Material& m, const mc::Vec3& n, const mc::Vec3& wo,
                   const mc::Vec3& wi);

/// The glossy reflection at surface point x toward wo (unit, away from the surface), with
/// `samples` directions of the Phong lobe about the mirror direction reflect(wo, x.n), each from
/// its own u = (rng.uniform(), rng.uniform()): a direction below the surface (ωᵢ·n ≤ 0)
/// contributes 0; otherwise trace it (tracer.trace(mc::spawnRay(x.p, x.pError, x.n, ωᵢ))) and
/// at its closest hit take the incoming radiance Lᵢ: a light's emission (front side), plus the
/// diffuse direct light lab4::directLight(hit, hit's diffuse albedo, lightSamples, ...) there
/// (the hit's normal flipped to face the ray), and weight it by
/// phongBrdf(m, x.n, wo, ωᵢ)·(ωᵢ·n)/pdf(ωᵢ). Returns the average over the samples, RGB.
mc::Vec3 glossyReflection(const mc::SurfacePoint& x, const mc::Vec3& wo, const mc::Material& m,
                          int samples, int lightSamples, mc::Tracer& tracer, mc::Rng& rng);

} // namespace lab6
