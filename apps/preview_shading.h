// The demo's preview shading: diffuse surfaces lit by each light as if all its power left from
// one point (its centre), with hard shadows.
//
// It is deliberately not a lab's answer: the labs integrate over the light's area and get soft
// shadows; this approximates each light by a point and gets hard ones.
#pragma once

#include "mc/render.h"

namespace mc {

/// Radiance along a camera ray under the preview model above. Uses no random numbers.
Vec3 previewShade(const Ray& cameraRay, Tracer& tracer, Rng& rng);

} // namespace mc
