// Lab 4: direct light from diffuse area lights.
//
// You write directLight() in area_light.cpp. Everything else is given: the scenes, the camera
// loop, the closest hit of each camera ray, and the driver that renders the images.
//
// The light leaving a diffuse surface point x (albedo ρ, normal n) toward the camera is
//     L(x) = ρ/π · ∫ Lᵢ(x, ω′) (n·ω′) dω′.
// Over the lights' surfaces instead of directions, with y a point on a light of radiance Lₑ,
// normal n_y, r = |y − x| and ω′ = (y − x)/r:
//     L(x) = ρ/π · Σ_lights ∫ Lₑ · V(x, y) · cos θ · cos θ′ / r² dA(y),
// where cos θ = n·ω′, cos θ′ = n_y·(−ω′) and V(x, y) is 1 when nothing lies between x and y.
// A light emits from its front side only (its +normal side), so cos θ′ ≤ 0 contributes nothing.
// Choosing y uniformly by area on a light of area A (pdf 1/A with respect to area), each sample
// contributes Lₑ · V · cos θ · cos θ′ / r² · A.
#pragma once

#include "mc/rng.h"
#include "mc/surface.h"
#include "mc/tracer.h"

namespace lab4 {

/// The direct light leaving the diffuse surface point `x` toward the camera: ρ/π times the
/// irradiance from every quad, disc and triangle light of tracer.scene() (sphere lights are
/// lab 5's: skip them), as linear RGB radiance (W·sr⁻¹·m⁻²).
///
/// `lightSamples` = k² (k ≥ 1) points on each light, chosen uniformly by area from a k × k
/// jittered set lab2::jittered2D(k, k, rng), drawn afresh for each light, pushed through each
/// light's map:
///   - quad (corner c, edges e₁, e₂):  y = c + u·e₁ + v·e₂, area |e₁ × e₂|;
///   - disc (center, unit normal, radius R): lab3::squareToDiscConcentric(u) scaled by R in
///     mc::Frame(normal), area πR²;
///   - triangle (p0, p1, p2): lab3::sampleTrianglePoint(p0, p1, p2, u), pdf
///     lab3::trianglePointPdf(p0, p1, p2).
/// Each light's estimate is the average of its k² samples; the lights' estimates add up.
/// Visibility: at most one shadow ray per sample, tracer.unoccluded(mc::spawnRayTo(x.p,
/// x.pError, x.n, y)), which leaves x without hitting it and stops just short of y; none for a
/// sample that contributes 0 anyway (cos θ ≤ 0 or cos θ′ ≤ 0).
///
/// `x.n` is x's unit geometric normal, facing the side the camera sees it from. Returns finite,
/// non-negative values for every input (a sample with r = 0 or cos θ ≤ 0 contributes 0).
mc::Vec3 directLight(const mc::SurfacePoint& x, const mc::Vec3& albedo, int lightSamples,
                     mc::Tracer& tracer, mc::Rng& rng);

} // namespace lab4
