// Sphere: centre and radius. Its normal points outward; it emits outward when it is a light.
#pragma once

#include "mc/bounds.h"
#include "mc/surface.h"

namespace mc {

struct Sphere {
    Vec3 center;
    double radius = 1.0; // > 0

    /// Nearest t in (0, tMax) where ray meets the sphere; from inside, the exit point. The
    /// quadratic is solved in a cancellation-free form (stable for radius 1e-4 at distance 1e4
    /// and for radius 1e4). uv = (φ/2π, θ/π) of the hit about +z. Untraceable rays never hit.
    bool intersect(const Ray& ray, double tMax, ShapeHit& hit) const;
    /// The point of a hit found by intersect(), re-projected onto the sphere.
    SurfacePoint surfaceAt(const Ray& ray, const ShapeHit& hit) const;

    Bounds3 bounds() const { return {center - Vec3(radius), center + Vec3(radius)}; }
    double area() const { return 4.0 * kPi * radius * radius; }
};

} // namespace mc
