#include "mc/disc.h"

#include <algorithm>

namespace mc {

bool Disc::intersect(const Ray& ray, double tMax, ShapeHit& hit) const {
    if (!isTraceable(Ray{ray.o, ray.d, tMax}) || !intersectTraceable(ray, tMax, hit)) return false;
    hit.uv = uvAt(ray, hit);
    return true;
}

bool Disc::intersectTraceable(const Ray& ray, double tMax, ShapeHit& hit) const {

    // Every check below only rejects, so their order does not change the answer: the cheap
    // sign test, which rejects most rays (planes behind the origin, the one a spawned ray
    // leaves), comes first. t = num / denom has the sign of num·denom exactly (or is 0).
    double denom = glm::dot(ray.d, normal);
    Vec3 toCenter = center - ray.o;
    double num = glm::dot(toCenter, normal);
    if (!(num > 0.0 ? denom > 0.0 : num < 0.0 && denom < 0.0)) return false;
    // Parallel within rounding: no meaningful hit, and an uncertain sign of d·n could turn a
    // ray leaving the disc into one that re-enters it.
    double denomError = gamma(3) * glm::dot(absVec(ray.d), absVec(normal));
    if (!(std::fabs(denom) > denomError)) return false;
    double t = num / denom;
    if (!(t < tMax)) return false;
    // Conservative t > 0: a t within its error of 0 is the surface the ray leaves. The bound
    // covers the rounding of center − o and of the dot product.
    double numError = gamma(5) * glm::dot(absVec(toCenter), absVec(normal));
    if (!(t > numError / std::fabs(denom))) return false;

    Vec3 local = t * ray.d - toCenter; // hit point relative to the centre, in the plane
    if (!(glm::dot(local, local) <= radius * radius)) return false;
    hit.t = t;
    return true;
}

Vec2 Disc::uvAt(const Ray& ray, const ShapeHit& hit) const {
    // The test's own hit point, recomputed from the same t by the same operations.
    Vec3 local = hit.t * ray.d - (center - ray.o);
    double r2 = glm::dot(local, local);
    Frame frame(normal);
    double phi = std::atan2(glm::dot(local, frame.t), glm::dot(local, frame.s));
    if (phi < 0.0) phi += kTwoPi;
    return {std::min(std::sqrt(r2) / radius, 1.0), std::min(phi * kInv2Pi, kOneMinusEpsilon)};
}

SurfacePoint Disc::surfaceAt(const Ray& /*ray*/, const ShapeHit& hit) const {
    Frame frame(normal);
    double r = hit.uv.x * radius, phi = hit.uv.y * kTwoPi;
    Vec3 offset = (r * std::cos(phi)) * frame.s + (r * std::sin(phi)) * frame.t;
    // The frame is orthogonal to the normal only within a few ulp; project so the offset lies
    // in the plane within the rounding of this line, whatever the frame's accuracy.
    offset -= glm::dot(offset, normal) * normal;
    SurfacePoint sp;
    sp.p = center + offset;
    // Out of plane the offset is off by ≤ ~8 ulp of r (dot product, product, difference); the
    // final sum rounds once more, by ≤ 1 ulp of |center| + r.
    sp.pError = gamma(2) * absVec(center) + gamma(12) * Vec3(r);
    sp.n = glm::normalize(normal);
    return sp;
}

Bounds3 Disc::bounds() const {
    // Along axis i the disc reaches r·sin(angle between normal and axis i) = r·√(1 − n_i²);
    // written as √(n_j² + n_k²)/|n| so that it does not cancel when n is near the axis. Padded
    // by a few ulp so the box never cuts the disc by rounding.
    Vec3 n2 = normal * normal;
    double invLen = 1.0 / std::sqrt(n2.x + n2.y + n2.z);
    Vec3 extent = radius * invLen *
                  Vec3(std::sqrt(n2.y + n2.z), std::sqrt(n2.z + n2.x), std::sqrt(n2.x + n2.y));
    extent *= 1.0 + gamma(6);
    Bounds3 b(center - extent, center + extent);
    for (int i = 0; i < 3; ++i) {
        b.lo[i] = nextDown(b.lo[i]);
        b.hi[i] = nextUp(b.hi[i]);
    }
    return b;
}

} // namespace mc
