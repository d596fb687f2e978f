// Quad: the parallelogram corner + s·edge1 + t·edge2, s, t in [0, 1].
// Front side n = normalize(edge1 × edge2); a quad light emits on its front side only.
#pragma once

#include "mc/bounds.h"
#include "mc/surface.h"

namespace mc {

class Scene;
struct Quad;

/// What a quad's ray test derives from its edges alone, computed once per quad (Scene::build)
/// instead of once per test. The same values as the test would compute, so the same answers,
/// bit for bit.
struct QuadTestData {
    Vec3 n;             ///< edge1 × edge2, not normalised: the test is scale-free
    Vec3 nBound;        ///< per-axis bound on |n|, covering the rounding of the cross product
    Vec3 dual1;         ///< edge2 × n: s = w·dual1 / |n|² for w = s·edge1 + t·edge2
    Vec3 dual2;         ///< n × edge1: t = w·dual2 / |n|²
    double invN2 = 0.0; ///< 1 / |n|²
    Vec3 unitNormal;    ///< normalize(n), the front side (Quad::normal())

    explicit QuadTestData(const Quad& q);
};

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
    /// intersect() for a ray already known to be traceable (Scene checks once per ray, not once
    /// per candidate shape), with this quad's QuadTestData precomputed.
    bool intersectTraceable(const QuadTestData& data, const Ray& ray, double tMax,
                            ShapeHit& hit) const;
    /// surfaceAt() with the unit normal known (QuadTestData::unitNormal).
    SurfacePoint surfaceAt(const ShapeHit& hit, const Vec3& unitNormal) const;
};

/// The side × side square centred at `center` whose front side faces unit vector `normal`
/// (edges from mc::Frame(normal), so edge1 × edge2 points along `normal`). side > 0.
Quad squareFacing(const Vec3& center, const Vec3& normal, double side);

} // namespace mc
