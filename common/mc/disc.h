// Disc: centre, unit normal and radius. Front side is +normal; a disc light emits on it only.
#pragma once

#include "mc/bounds.h"
#include "mc/frame.h"
#include "mc/surface.h"

namespace mc {

class Scene;

struct Disc {
    Vec3 center;
    Vec3 normal{0, 0, 1}; // unit length
    double radius = 1.0;  // > 0

    /// Nearest t in (0, tMax) where ray meets the disc, either side. uv = (r / radius, φ / 2π)
    /// in the disc's Frame(normal).
    bool intersect(const Ray& ray, double tMax, ShapeHit& hit) const;
    SurfacePoint surfaceAt(const Ray& ray, const ShapeHit& hit) const;

    Bounds3 bounds() const;
    double area() const { return kPi * radius * radius; }

private:
    friend class Scene;
    /// intersect() for a ray already known to be traceable (Scene checks once per ray, not once
    /// per candidate shape), and without hit.uv, which it leaves untouched: Scene computes
    /// uvAt() for the nearest hit only, as the frame and atan2 cost more than the rest of the test.
    bool intersectTraceable(const Ray& ray, double tMax, ShapeHit& hit) const;
    /// The uv of a hit found by intersect() or intersectTraceable(), as intersect() reports it.
    Vec2 uvAt(const Ray& ray, const ShapeHit& hit) const;
};

} // namespace mc
