// Sphere: centre and radius. Its normal points outward; it emits outward when it is a light.
#pragma once

#include "mc/bounds.h"
#include "mc/surface.h"

namespace mc {

class Scene;

/// The ray's unit direction as the sphere test computes it (scaled by its largest component
/// first, so |d| cannot overflow or underflow): computed once per ray and shared by all the
/// spheres it is tested against, with the same values, bit for bit.
struct SphereRayDirection {
    double scale = 1.0;     ///< max |d_i|
    double lenScaled = 1.0; ///< |d / scale|, in [1, √3]
    Vec3 dn{0, 0, 1};       ///< d / scale / lenScaled

    SphereRayDirection() = default;
    /// For a ray direction d ≠ 0 (finite).
    explicit SphereRayDirection(const Vec3& d);
};

struct Sphere {
    Vec3 center;
    double radius = 1.0; // > 0

    /// Nearest t in (0, tMax) where ray meets the sphere; from inside, the exit point. The
    /// quadratic is solved in a cancellation-free form (stable for radius 1e-4 at distance 1e4
    /// and for radius 1e4). uv = (φ/2π, θ/π) about +z of surfaceAt()'s normal at the hit.
    /// Untraceable rays never hit.
    bool intersect(const Ray& ray, double tMax, ShapeHit& hit) const;
    /// The point of a hit found by intersect(), re-projected onto the sphere.
    SurfacePoint surfaceAt(const Ray& ray, const ShapeHit& hit) const;

    Bounds3 bounds() const { return {center - Vec3(radius), center + Vec3(radius)}; }
    double area() const { return 4.0 * kPi * radius * radius; }

private:
    friend class Scene;
    /// intersect() for a ray already known to be traceable (Scene checks once per ray), and
    /// without hit.uv, which it leaves untouched: Scene computes uvAt() for the nearest hit only,
    /// as atan2 and acos cost more than the rest of the test.
    bool intersectTraceable(const Ray& ray, double tMax, ShapeHit& hit) const {
        return intersectTraceable(ray, SphereRayDirection(ray.d), tMax, hit);
    }
    /// The same, with `dir` = SphereRayDirection(ray.d) computed once by the caller.
    bool intersectTraceable(const Ray& ray, const SphereRayDirection& dir, double tMax,
                            ShapeHit& hit) const;
    /// The uv of a hit found by intersect() or intersectTraceable(), as intersect() reports it,
    /// from the hit's surface point (surfaceAt()), so a caller that needs both computes it once.
    static Vec2 uvAt(const SurfacePoint& surface);
};

} // namespace mc
