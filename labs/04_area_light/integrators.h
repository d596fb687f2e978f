// Lab 4's camera-ray integrators (given): what turns directLight() into an image, and the two
// direction-sampling estimators the driver compares it with.
#pragma once

#include "mc/render.h"

namespace lab4 {

/// How the direct light at a camera ray's hit is estimated.
enum class Strategy {
    LightArea, ///< directLight(): points chosen by area on each light, shadow rays
    /// directLight() called `samples` times with 1 sample each and averaged: the same points by
    /// area, but independent instead of stratified (for the benchmark's comparison).
    LightAreaIndependent,
    UniformHemisphere, ///< directions uniform over the hemisphere (mc/hemisphere.h)
    CosineHemisphere,  ///< directions with density cos θ / π
};

/// "light area", "uniform hemisphere", "cosine hemisphere".
const char* strategyName(Strategy strategy);

/// The radiance along `cameraRay` with `samples` = k² samples per camera ray (k ≥ 1): the
/// light's radiance where the ray meets a light (black on its back side), else the direct light
/// reflected by the diffuse surface it meets, with the surface normal flipped to face the camera.
///
/// LightArea calls lab4::directLight(x, albedo, samples, ...). The hemisphere strategies trace
/// each direction of a k × k jittered set (lab2::jittered2D) warped onto the hemisphere around
/// the normal, and count the light the ray hits, front side only:
///     L = ρ/π · (1/N) Σ Lₑ(ωᵢ) cos θᵢ / pdf(ωᵢ).
/// No random number is drawn and no ray traced beyond the camera ray when it misses everything.
mc::Vec3 shade(Strategy strategy, int samples, const mc::Ray& cameraRay, mc::Tracer& tracer,
               mc::Rng& rng);

/// shade() with its strategy and sample count bound, for mc::render().
mc::Integrator makeIntegrator(Strategy strategy, int samples);

} // namespace lab4
