// Axis-aligned bounding boxes, and a ray-box test that never misses a box because of rounding.
#pragma once

#include "mc/ray.h"

#include <algorithm>

namespace mc {

struct Bounds3 {
    Vec3 lo{kInfinity, kInfinity, kInfinity}; // empty by default: lo > hi
    Vec3 hi{-kInfinity, -kInfinity, -kInfinity};

    Bounds3() = default;
    Bounds3(const Vec3& a, const Vec3& b) : lo(glm::min(a, b)), hi(glm::max(a, b)) {}

    bool isEmpty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
    void extend(const Vec3& p) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    void extend(const Bounds3& b) {
        lo = glm::min(lo, b.lo);
        hi = glm::max(hi, b.hi);
    }
    Vec3 centroid() const { return 0.5 * (lo + hi); }
    Vec3 diagonal() const { return hi - lo; }
    double surfaceArea() const {
        if (isEmpty()) return 0.0;
        Vec3 d = diagonal();
        return 2.0 * (d.x * d.y + d.y * d.z + d.z * d.x);
    }
    int longestAxis() const {
        Vec3 d = diagonal();
        return (d.x >= d.y && d.x >= d.z) ? 0 : (d.y >= d.z ? 1 : 2);
    }

    /// Slab test against the ray's parameter range [0, tMax]. `invDir` = 1 / ray.d per axis
    /// (±inf for a zero component works). The far distance is widened by 2·gamma(3) so that
    /// rounding never culls a box the ray truly enters (pbrt-v4, Bounds3::IntersectP).
    bool hit(const Ray& ray, const Vec3& invDir, double tMax) const {
        double t0 = 0.0, t1 = tMax;
        for (int a = 0; a < 3; ++a) {
            double tNear = (lo[a] - ray.o[a]) * invDir[a];
            double tFar = (hi[a] - ray.o[a]) * invDir[a];
            if (tNear > tFar) std::swap(tNear, tFar);
            tFar *= 1.0 + 2.0 * gamma(3);
            // Written so that NaN (0 · inf on a slab boundary) leaves t0, t1 unchanged.
            t0 = tNear > t0 ? tNear : t0;
            t1 = tFar < t1 ? tFar : t1;
            if (t0 > t1) return false;
        }
        return true;
    }
};

inline Bounds3 unite(Bounds3 a, const Bounds3& b) {
    a.extend(b);
    return a;
}

} // namespace mc
