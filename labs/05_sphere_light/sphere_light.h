// Lab 5: direct light from a sphere light, three ways.
//
// You write the functions below in sphere_light.cpp. Everything else is given.
//
// A sphere light (centre c, radius R, radiance Lₑ on its outside) seen from a diffuse point x
// (albedo ρ, unit normal n) at distance d = |c − x| > R fills a cone of half-angle θmax,
// sin θmax = R/d. The reflected radiance is L(x) = ρ/π · ∫ Lₑ · V · (n·ω) dω over that cone. With
// the sphere wholly above x's horizon and nothing in the way, E = π·Lₑ·sin²θmax·cos θc, θc the
// angle between n and the direction to c.
//
// Three estimators of the same integral, from the lecture's "naive rejection" to "sampling the
// light". Each takes `samples` directions or points per sphere light, each from its own
// u = (rng.uniform(), rng.uniform()), sums over every sphere light of tracer.scene() (the quad,
// disc and triangle lights are lab 4's: skip them), and returns ρ/π times the estimated
// irradiance, as linear RGB radiance. Each must be unbiased, finite and ≥ 0 for every input:
// a tiny far sphere (R/d down to 1e-6), a sphere partly below the horizon, x on the light's
// surface or inside it.
#pragma once

#include "mc/rng.h"
#include "mc/surface.h"
#include "mc/tracer.h"

namespace lab5 {

/// Naive: directions uniform over x's hemisphere (mc::squareToUniformHemisphere in
/// mc::Frame(x.n), pdf 1/(2π)); trace each (tracer.trace(mc::spawnRay(x.p, x.pError, x.n, ω)));
/// a ray whose closest hit is this light's outside counts Lₑ·cos θ / pdf, the rest count 0.
mc::Vec3 sphereLightNaive(const mc::SurfacePoint& x, const mc::Vec3& albedo, int samples,
                          mc::Tracer& tracer, mc::Rng& rng);

/// Area: points y uniform on the whole sphere's surface (pdf 1/(4πR²) per unit area), converted
/// to solid angle: each visible sample counts Lₑ·cos θ·cos θ′/|y − x|² · 4πR², where cos θ′ =
/// n_y·(x − y)/|x − y| is ≤ 0 on the far half, which therefore contributes nothing. Visibility:
/// tracer.unoccluded(mc::spawnRayTo(x.p, x.pError, x.n, y)).
mc::Vec3 sphereLightArea(const mc::SurfacePoint& x, const mc::Vec3& albedo, int samples,
                         mc::Tracer& tracer, mc::Rng& rng);

/// Explicit: directions uniform in the cone the sphere subtends (squareToCone about the
/// direction to the centre, in mc::Frame of that axis), each traced to test visibility; a ray
/// that reaches this light counts Lₑ·cos θ / conePdf(cos θmax). When x is on the sphere or
/// inside it (d ≤ R) there is no cone: fall back to sphereLightArea's sampling.
mc::Vec3 sphereLightCone(const mc::SurfacePoint& x, const mc::Vec3& albedo, int samples,
                         mc::Tracer& tracer, mc::Rng& rng);

/// A direction uniform in the cone {ω : ω·z ≥ cos θmax} about local +z: cos θ = 1 − u.x·(1 −
/// cos θmax), φ = 2π·u.y. Unit length; cosThetaMax in [-1, 1) (−1: the whole sphere).
mc::Vec3 squareToCone(mc::Vec2 u, double cosThetaMax);

/// Its density per steradian: 1 / (2π·(1 − cos θmax)) inside the cone, 0 outside.
double conePdf(double cosThetaMax);

/// cos θmax of a sphere of radius R seen from distance d > R: √(1 − (R/d)²), computed so that a
/// tiny far sphere keeps its precision (1 − cos θmax must stay ≈ (R/d)²/2, not round to 0).
double coneCosThetaMax(double radius, double distance);

} // namespace lab5
