// Quad: the parallelogram corner + s·edge1 + t·edge2, s, t in [0, 1].
// Front side n = normalize(edge1 × edge2); a quad light emits on its front side only.
#pragma once

#include "mc/bounds.h"
#include "mc/surface.h"

namespace mc {

class Scene;

struct Quad {
    Vec3 corner, edge1, edge2; // edge1 × edge2 ≠ 0

    /// Nearest t in (0, tMax) where ray meets the quad, either side. uv = (s, t) above.
    bool intersect(const Ray& ray, double tMax, ShapeHit& hit) const;
    SurfacePoint surfaceAt(const Ray& ray, const ShapeHit& hit) const;

    Vec3 normal() const { return glm::normalize(glm::cross(edge1, edge2)); }
    Vec3 pointAt(double s, double t) const { return corner + s * edge1 + t * edge2; }
    Bounds3 bounds() const {
        Bounds3 b(corner, corner + edge1);
        b.extend(corner + edge2);
        b.extend(corner + edge1 + edge2);
        return b;
    }
    double area() const { return glm::length(glm::cross(edge1, edge2)); }

private:
    friend class Scene;
    /// intersect() for a ray already known to be traceable: Scene checks once per ray, not once
    /// per candidate shape.
    bool intersectTraceable(const Ray& ray, double tMax, ShapeHit& hit) const;
};

/// The side × side square centred at `center` whose front side faces unit vector `normal`
/// (edges from mc::Frame(normal), so edge1 × edge2 points along `normal`). side > 0.
Quad squareFacing(const Vec3& center, const Vec3& normal, double side);

} // namespace mc
