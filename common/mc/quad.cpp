#include "mc/quad.h"

#include "mc/frame.h"

namespace mc {

namespace {

/// Per-axis bound on |edge1 × edge2| that also covers the rounding of the computed cross
/// product: |n_x| ≤ |e1_y e2_z| + |e1_z e2_y|, and so on.
Vec3 crossMagnitudeBound(const Vec3& a, const Vec3& b) {
    return {std::fabs(a.y * b.z) + std::fabs(a.z * b.y),
            std::fabs(a.z * b.x) + std::fabs(a.x * b.z),
            std::fabs(a.x * b.y) + std::fabs(a.y * b.x)};
}

} // namespace

QuadTestData::QuadTestData(const Quad& q)
    : n(glm::cross(q.edge1, q.edge2)), nBound(crossMagnitudeBound(q.edge1, q.edge2)),
      dual1(glm::cross(q.edge2, n)), dual2(glm::cross(n, q.edge1)), invN2(1.0 / glm::dot(n, n)),
      unitNormal(glm::normalize(n)) {}

bool Quad::intersect(const Ray& ray, double tMax, ShapeHit& hit) const {
    return isTraceable(Ray{ray.o, ray.d, tMax}) &&
           intersectTraceable(QuadTestData(*this), ray, tMax, hit);
}

bool Quad::intersectTraceable(const QuadTestData& data, const Ray& ray, double tMax,
                              ShapeHit& hit) const {
    // Every check below only rejects, so their order does not change the answer: the cheap
    // sign test, which rejects most rays (planes behind the origin, the one a spawned ray
    // leaves), comes first. t = num / denom has the sign of num·denom exactly (or is 0).
    double denom = glm::dot(ray.d, data.n);
    Vec3 toCorner = corner - ray.o;
    double num = glm::dot(toCorner, data.n);
    if (!(num > 0.0 ? denom > 0.0 : num < 0.0 && denom < 0.0)) return false;
    // A ray parallel to the plane within rounding has no meaningful hit, and an uncertain sign
    // of d·n could turn a ray leaving the surface into one that re-enters it.
    double denomError = gamma(6) * glm::dot(absVec(ray.d), data.nBound);
    if (!(std::fabs(denom) > denomError)) return false;
    double t = num / denom;
    if (!(t < tMax)) return false;
    // Conservative t > 0, as for triangles: a t within its error of 0 is the surface the ray
    // leaves. The bound covers the rounding of corner − o, of n and of the dot product.
    double numError = gamma(7) * glm::dot(absVec(toCorner), data.nBound);
    if (!(t > numError / std::fabs(denom))) return false;

    // Edge coordinates from the dual basis (QuadTestData).
    Vec3 w = t * ray.d - toCorner; // hit point relative to the corner
    double s = glm::dot(w, data.dual1) * data.invN2;
    double u = glm::dot(w, data.dual2) * data.invN2;
    if (!(s >= 0.0 && s <= 1.0 && u >= 0.0 && u <= 1.0)) return false;

    hit.t = t;
    hit.uv = Vec2(s, u);
    return true;
}

SurfacePoint Quad::surfaceAt(const Ray& /*ray*/, const ShapeHit& hit) const {
    return surfaceAt(hit, normal());
}

SurfacePoint Quad::surfaceAt(const ShapeHit& hit, const Vec3& unitNormal) const {
    Vec3 a = hit.uv.x * edge1, b = hit.uv.y * edge2;
    SurfacePoint sp;
    sp.p = corner + a + b; // from the surface parameters, not o + t·d: a smaller error
    // Two products and two sums, each rounding once.
    sp.pError = gamma(4) * (absVec(corner) + absVec(a) + absVec(b));
    sp.n = unitNormal;
    return sp;
}

Quad squareFacing(const Vec3& center, const Vec3& normal, double side) {
    const Frame f(normal);
    return Quad{center - 0.5 * side * (f.s + f.t), side * f.s, side * f.t};
}

} // namespace mc
