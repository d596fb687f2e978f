// Lab 6's camera-ray integrator (given): what turns glossyReflection() into an image.
#pragma once

#include "mc/render.h"

namespace lab6 {

/// The radiance along `cameraRay`: the light's radiance where the ray meets a light (black on its
/// back side); else, at the surface it meets (normal flipped to face the camera), the diffuse
/// direct light lab4::directLight(x, diffuse albedo, samples, ...) plus, for a glossy material,
/// glossyReflection(x, wo, material, samples, 1, ...): `samples` directions of the Phong lobe,
/// each with one light sample per light at the surface it meets. `samples` = k² (k ≥ 1).
/// No random number is drawn and no ray traced beyond the camera ray when it misses everything.
mc::Vec3 shade(int samples, const mc::Ray& cameraRay, mc::Tracer& tracer, mc::Rng& rng);

/// shade() with its sample count bound, for mc::render().
mc::Integrator makeIntegrator(int samples);

} // namespace lab6
