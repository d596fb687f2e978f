// Triangle (p0, p1, p2). Its front side is the one from which the vertices run counter-clockwise:
// n = normalize((p1 - p0) × (p2 - p0)).
#pragma once

#include "mc/bounds.h"
#include "mc/surface.h"

namespace mc {

class Scene;

/// The ray as the triangle test sees it: the axis permutation that makes z the direction's
/// largest component, the permuted origin, and the shear that maps the direction onto +z (Woop,
/// Benthin, Wald 2013). Computed once per ray and shared by all the triangles it is tested
/// against; the test's values are the same, bit for bit, as when it computes them itself.
struct TriangleRay {
    int kx = 0, ky = 1, kz = 2;
    Vec3 o;                              ///< (o[kx], o[ky], o[kz])
    double sx = 0.0, sy = 0.0, sz = 1.0; ///< -d[kx]/d[kz], -d[ky]/d[kz], 1/d[kz]

    TriangleRay() = default;
    /// For a traceable ray (see ray.h).
    explicit TriangleRay(const Ray& ray);
};

struct Triangle {
    Vec3 p0, p1, p2; // non-degenerate (area > 0)

    /// Nearest t in (0, tMax) where ray meets the triangle, either side. uv = barycentrics
    /// (b1, b2) of the hit: point = (1 - b1 - b2)·p0 + b1·p1 + b2·p2. Watertight: a ray
    /// through a shared edge hits one of the two triangles (Woop, Benthin, Wald 2013).
    bool intersect(const Ray& ray, double tMax, ShapeHit& hit) const;
    /// The point of a hit, from its barycentrics (with that sum's error bound).
    SurfacePoint surfaceAt(const Ray& ray, const ShapeHit& hit) const;

    Vec3 normal() const { return glm::normalize(glm::cross(p1 - p0, p2 - p0)); }
    Bounds3 bounds() const {
        Bounds3 b(p0, p1);
        b.extend(p2);
        return b;
    }
    double area() const { return 0.5 * glm::length(glm::cross(p1 - p0, p2 - p0)); }

private:
    friend class Scene;
    /// intersect() for a ray already known to be traceable: Scene checks once per ray, not once
    /// per candidate shape.
    bool intersectTraceable(const Ray& ray, double tMax, ShapeHit& hit) const {
        return intersectTraceable(TriangleRay(ray), tMax, hit);
    }
    /// The same, with TriangleRay(ray) computed once by the caller.
    bool intersectTraceable(const TriangleRay& ray, double tMax, ShapeHit& hit) const;
};

} // namespace mc
