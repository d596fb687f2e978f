// Lab 7: global illumination. A path tracer for the rendering equation, three ways.
//
// You write the functions below in path_tracing.cpp. Everything else is given: the BSDF
// (bsdf.h), the choice of a light by power (light_power.h), the camera loop (integrators.h), the
// scenes and the driver.
//
// The rendering equation: the radiance leaving x toward ωo is
//     L(x, ωo) = Lₑ(x, ωo) + ∫ f(x, ωo, ωi) · L(x′, −ωi) · (n·ωi) dωi,
// x′ the first surface seen from x along ωi. A path tracer estimates it with one path a sample:
// from the camera's first hit x₀, a direction ωi is sampled, x₁ found, and so on; the path's
// throughput β (the product of the f·cos/pdf weights so far) multiplies what it collects.
//
// Conventions shared by the three estimators:
//   - A surface may emit (scene.lightOf(primitive), scene.emitted(), front side only) and
//     reflect (scene.materialOf(primitive); a black material reflects nothing). Both count.
//   - At a hit, use the geometric normal flipped to the side the path arrives from (the side
//     facing −ray.d): every surface reflects on both sides, and no path continues below the
//     surface it leaves (bsdfSample() returns false then).
//   - Depth: the camera ray's hit is vertex 0. A path makes at most `maxDepth` bounces, so its
//     last vertex is vertex maxDepth: emission is collected at vertices 0..maxDepth, and light
//     is sampled (next-event estimation) at vertices 0..maxDepth−1. maxDepth = 0 sees emission
//     only; maxDepth = 1 is direct light.
//   - Russian roulette: after a bounce, a path may end with probability 1 − q and go on with its
//     throughput divided by q, for any q with min(1, max channel of β) ≤ q ≤ 1 (so that β never
//     grows past max(1, β before it): the grader bounds each call's value by that), from any
//     vertex on. The reference uses q = min(1, max channel of β) from vertex 3 on.
//   - Random numbers come from `rng` only (rng.uniform()), as many as you like.
//   - Returned radiance is linear RGB (W·sr⁻¹·m⁻²), finite and ≥ 0 for every input, and
//     unbiased: its mean over many calls is the maxDepth-truncated solution of the equation.
//
// The three estimators differ only in how light reaches the path:
//   - pathTraceBsdf: by BSDF sampling alone; emission counts at every vertex a path reaches.
//   - pathTraceNee: next-event estimation (one light sample a vertex, sampleLight()); emission
//     counts on the camera ray only (vertex 0), since the light samples already count the rest.
//   - pathTraceMis: both, weighted by the power heuristic, so that every path of length k is
//     counted once in total: a light sample at vertex j with weight w_light, and the emission
//     the BSDF-sampled ray from vertex j meets with weight w_bsdf, w_light + w_bsdf = 1.
#pragma once

#include "light_power.h"
#include "mc/ray.h"
#include "mc/rng.h"
#include "mc/surface.h"
#include "mc/tracer.h"

#include <cstdint>

namespace lab7 {

/// What the estimators share for one scene.
struct PathContext {
    const LightPower* lights = nullptr; ///< the scene's lights by power: not null
    int maxDepth = 5;                   ///< bounces, ≥ 0 (see above)
};

/// A point on a light, as seen from a shading point x.
struct LightSample {
    mc::SurfacePoint y;  ///< the point on the light's surface, its normal the light's outward/front
    mc::Vec3 wi;         ///< unit direction from x to y
    double distance = 0; ///< |y − x| > 0
    mc::Vec3
        radiance; ///< Lₑ the light sends toward x: its radiance if x is on its front side, else 0
    double pdf = 0; ///< density per steradian at x of the direction wi, the light's choice included
    std::uint32_t light = 0; ///< which light (index into scene.lights)
};

/// Next-event estimation's sample: one light chosen with lights.pick(uLight) (probability
/// lights.pmf(l)), then a point on it from u in [0, 1)²:
///   - quad (corner c, edges e₁, e₂): y = c + u.x·e₁ + u.y·e₂, uniform by area;
///   - disc: lab3::squareToDiscConcentric(u) scaled by R in mc::Frame(normal), uniform by area;
///   - triangle: lab3::sampleTrianglePoint(p0, p1, p2, u), uniform by area;
///   - sphere (centre c, radius R), seen from d = |c − x| > R: a direction uniform in the cone
///     it subtends (lab5::squareToCone about the direction to c, lab5::coneCosThetaMax), and y
///     the sphere's point that direction meets first. No sample when d ≤ R (x on or inside the
///     sphere sees none of its outside).
/// pdf is in SOLID ANGLE at x and includes the choice: pmf(l)·p_ω, with p_ω = r²/(A·|cos θ′|)
/// for a point uniform by area on a planar light of area A (r = |y − x|, cos θ′ = n_y·(−wi)) and
/// p_ω = the cone's density for a sphere. Returns false (no sample, the vertex gets no light from
/// it) when the light cannot send light along wi: r = 0, cos θ′ = 0, or no cone.
bool sampleLight(const mc::Scene& scene, const LightPower& lights, const mc::SurfacePoint& x,
                 double uLight, mc::Vec2 u, LightSample& sample);

/// The density per steradian at x with which sampleLight(scene, lights, x, ...) produces the
/// direction toward point y of the light of primitive `primitive` (a light's primitive, y on
/// it, as a ray from x found it): the same pmf(l)·p_ω as sampleLight's pdf; 0 when sampleLight
/// could not have produced it (a sphere seen from on or inside it, cos θ′ = 0).
double lightPdf(const mc::Scene& scene, const LightPower& lights, const mc::Vec3& x,
                std::uint32_t primitive, const mc::SurfacePoint& y);

/// The power heuristic with β = 2 for a sample drawn from strategy a: p_a² / (p_a² + p_b²), for
/// densities p_a, p_b ≥ 0 in the same measure (per steradian); 0 when p_a = 0. Finite for every
/// finite input, including densities up to 1e200 and down to 1e-200.
double powerHeuristic(double pdfA, double pdfB);

/// The radiance arriving along `cameraRay` (traced with tracer.traceCamera(); every other ray
/// with tracer.trace(mc::spawnRay(x.p, x.pError, x.n, ωi)), shadow rays with tracer.unoccluded()),
/// by BSDF sampling alone: at each vertex, the emission there (scene.emitted toward the ray's
/// origin) times β; then a direction from bsdfSample(), β *= its weight, and on to the next vertex.
mc::Vec3 pathTraceBsdf(const mc::Ray& cameraRay, const PathContext& context, mc::Tracer& tracer,
                       mc::Rng& rng);

/// The same radiance with next-event estimation: at each vertex j < maxDepth with a material
/// that reflects, one sampleLight() sample, which adds β·f·Lₑ·(n·wi)/pdf when y is visible from
/// the vertex (one shadow ray, tracer.unoccluded(mc::spawnRayTo(x.p, x.pError, x.n, y.p)));
/// emission counted at vertex 0 only. (One sample of every light instead, each light's choice
/// made certain and its pmf divided out, is as right; the efficiency test compares your MIS with
/// your NEE, so sample the lights the same way in both.)
mc::Vec3 pathTraceNee(const mc::Ray& cameraRay, const PathContext& context, mc::Tracer& tracer,
                      mc::Rng& rng);

/// The same radiance with multiple importance sampling: pathTraceNee's light sample weighted by
/// powerHeuristic(its pdf, bsdfPdf of its direction), and the emission met by the BSDF-sampled
/// ray from vertex j weighted by powerHeuristic(the bsdf pdf, lightPdf() of the point it hit);
/// emission at vertex 0 counts in full. (Any heuristic whose two weights sum to 1 is unbiased:
/// the balance heuristic p_a/(p_a + p_b) in its place passes this function's tests, though
/// powerHeuristic() itself must be the power heuristic.)
mc::Vec3 pathTraceMis(const mc::Ray& cameraRay, const PathContext& context, mc::Tracer& tracer,
                      mc::Rng& rng);

} // namespace lab7
