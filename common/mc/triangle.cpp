#include "mc/triangle.h"

namespace mc {

// The test itself is Triangle::hitTerms, inline in triangle.h.
bool Triangle::intersect(const Ray& ray, double tMax, ShapeHit& hit) const {
    return isTraceable(Ray{ray.o, ray.d, tMax}) && intersectTraceable(ray, tMax, hit);
}

namespace {

Vec3 permute(const Vec3& v, int x, int y, int z) {
    return {v[x], v[y], v[z]};
}

} // namespace

TriangleRay::TriangleRay(const Ray& ray) {
    Vec3 dAbs = absVec(ray.d);
    kz = (dAbs.x > dAbs.y) ? (dAbs.x > dAbs.z ? 0 : 2) : (dAbs.y > dAbs.z ? 1 : 2);
    kx = (kz + 1) % 3;
    ky = (kx + 1) % 3;
    o = permute(ray.o, kx, ky, kz);
    Vec3 d = permute(ray.d, kx, ky, kz);
    sx = -d.x / d.z;
    sy = -d.y / d.z;
    sz = 1.0 / d.z;
}

bool Triangle::intersectTraceable(const TriangleRay& ray, double tMax, ShapeHit& hit) const {
    TriangleHitTerms terms;
    if (!hitTerms(ray, tMax, terms)) return false;
    hit.t = terms.t;
    hit.uv = Vec2(terms.e1 * terms.invDet, terms.e2 * terms.invDet);
    return true;
}

SurfacePoint Triangle::surfaceAt(const Ray& /*ray*/, const ShapeHit& hit) const {
    double b1 = hit.uv.x, b2 = hit.uv.y, b0 = 1.0 - b1 - b2;
    SurfacePoint sp;
    sp.p = b0 * p0 + b1 * p1 + b2 * p2;
    // The products and sums round (gamma(3)); b0 + b1 + b2 is 1 only within 2 ulp, which moves
    // the point by up to 2 ulp of |p|: gamma(7) covers both (pbrt-v4).
    sp.pError = gamma(7) * (absVec(b0 * p0) + absVec(b1 * p1) + absVec(b2 * p2));
    sp.n = normal();
    return sp;
}

} // namespace mc
