// Lab 5's camera-ray integrator (given): what turns the three sphere-light estimators into
// images.
#pragma once

#include "mc/render.h"

namespace lab5 {

/// How the direct light from the sphere lights at a camera ray's hit is estimated.
enum class Strategy {
    Naive, ///< sphereLightNaive(): uniform hemisphere directions that may hit the light
    Area,  ///< sphereLightArea(): points uniform on the sphere, shadow rays
    Cone,  ///< sphereLightCone(): directions uniform in the cone the sphere subtends
};

/// "naive hemisphere", "sphere area", "cone (explicit)".
const char* strategyName(Strategy strategy);
/// "naive", "area", "cone": for file names and probe arguments.
const char* strategyTag(Strategy strategy);

/// The radiance along `cameraRay`: the light's radiance where it meets a light, else the
/// direct light from the sphere lights reflected by the diffuse surface it meets (normal
/// flipped to face the camera), estimated by `strategy` with `samples` samples per light.
/// Nothing more is drawn or traced when the camera ray misses everything.
mc::Vec3 shade(Strategy strategy, int samples, const mc::Ray& cameraRay, mc::Tracer& tracer,
               mc::Rng& rng);

/// shade() with its strategy and sample count bound, for mc::render().
mc::Integrator makeIntegrator(Strategy strategy, int samples);

} // namespace lab5
