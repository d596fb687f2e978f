// What a ray query returns about the surface it met.
#pragma once

#include "mc/math.h"

namespace mc {

/// The first result of a ray-shape test: where along the ray, and the shape's own surface
/// parameters there (barycentrics (b1, b2) for a triangle, edge coordinates for a quad, (u, v)
/// as documented by each shape otherwise). Cheap: the point itself is built only for the
/// closest hit, by the shape's surfaceAt().
///
/// Every shape's intersect(ray, tMax, hit) reports only t in (0, tMax), strictly, with tMax the
/// argument (ray.tMax is ignored); it returns false for an untraceable ray (see isTraceable)
/// and leaves `hit` untouched on a miss. A hit whose t is within its own rounding error of 0 is
/// not reported: it is the surface a spawned ray leaves.
struct ShapeHit {
    double t = kInfinity;
    Vec2 uv;
};

/// A point on a surface, as the shading code needs it.
struct SurfacePoint {
    Vec3 p;      ///< the point, world space
    Vec3 pError; ///< per-axis bound on |p - true point| (world units); see ray.h
    Vec3 n;      ///< unit geometric normal: the shape's outward (sphere) or front (planar) side
};

} // namespace mc
