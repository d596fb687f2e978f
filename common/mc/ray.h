// Rays, and how to spawn them from surfaces without hitting the surface they leave.
//
// A computed hit point is off the true surface by up to its error bound `pError` (per axis,
// world units). Rays leave from a point pushed along the geometric normal just past that bound,
// so no fixed epsilon is needed and the same code works at scale 1e-6 and 1e6.
#pragma once

#include "mc/math.h"

namespace mc {

/// A ray o + t·d for t in (0, tMax). `d` need not be unit length; t is in units of |d|.
struct Ray {
    Vec3 o;
    Vec3 d;
    double tMax = kInfinity;

    Vec3 at(double t) const { return o + t * d; }
};

/// Fraction of a shadow segment cut off at its far end, so the segment stops short of the
/// surface it aims at. Relative to the segment's length, so independent of scene scale.
inline constexpr double kShadowEpsilon = 1e-7;

/// True when a ray can be traced: finite origin, finite non-zero direction, tMax > 0 (NaN fails).
/// Inline and branch-free: it runs once per ray query.
inline bool isTraceable(const Ray& ray) {
    // x - x is +0 for finite x and NaN for ±inf or NaN, so the sum is 0 exactly when all six
    // coordinates are finite. A sum of non-negative terms rounds to 0 only when all are 0.
    const double notFinite = (ray.o.x - ray.o.x) + (ray.o.y - ray.o.y) + (ray.o.z - ray.o.z) +
                             (ray.d.x - ray.d.x) + (ray.d.y - ray.d.y) + (ray.d.z - ray.d.z);
    const double dSize = std::fabs(ray.d.x) + std::fabs(ray.d.y) + std::fabs(ray.d.z);
    return (notFinite == 0.0) & (dSize > 0.0) & (ray.tMax > 0.0);
}

/// `p` moved off its surface along the geometric normal `n` (unit), to the side of direction `w`
/// (the +n side when w·n = 0), past the error box: by dot(|n|, pError) along ±n, then one more
/// ulp per axis (so even a point with a zero bound leaves its surface). Every coordinate moves
/// strictly the way ±n points. A ray from the result toward `w` cannot re-hit the surface at p.
Vec3 offsetRayOrigin(const Vec3& p, const Vec3& pError, const Vec3& n, const Vec3& w);

/// A ray leaving surface point p (error bound pError, geometric normal n) in direction w.
Ray spawnRay(const Vec3& p, const Vec3& pError, const Vec3& n, const Vec3& w);

/// A shadow segment from surface point p toward target point q, which is NOT on a surface (or
/// whose surface may be hit): d = q - origin, tMax = 1 - kShadowEpsilon.
Ray spawnRayTo(const Vec3& p, const Vec3& pError, const Vec3& n, const Vec3& q);

/// A shadow segment between two surface points: both ends are offset off their surfaces, so
/// the segment hits neither (the usual visibility test from a shading point to a light sample).
Ray spawnRayBetween(const Vec3& p0, const Vec3& pError0, const Vec3& n0, const Vec3& p1,
                    const Vec3& pError1, const Vec3& n1);

} // namespace mc
