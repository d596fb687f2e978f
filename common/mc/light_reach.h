// Culling: can a light send any light to a surface point at all?
//
// Asked before sampling a light, so that a light facing away, or one wholly below the point's
// horizon, costs no sample and no shadow ray.
#pragma once

#include "mc/scene.h"

namespace mc {

/// False only when no point of `light`'s emitting side can reach the surface point (p, n): the
/// point lies behind a planar light's emitting plane (or in it), or the whole light lies on or
/// below the point's horizon (the plane through p with normal n, n unit). Conservative: true
/// does not promise light arrives (it may be occluded or partly below the horizon).
bool lightMayReach(const Scene& scene, const Light& light, const Vec3& p, const Vec3& n);

} // namespace mc
