#include "mc/sphere.h"

#include <algorithm>

namespace mc {

namespace {

/// (φ/2π, θ/π) of unit vector u about +z, φ in [0, 2π), θ in [0, π].
Vec2 sphericalUv(const Vec3& u) {
    double phi = std::atan2(u.y, u.x);
    if (phi < 0.0) phi += kTwoPi;
    double theta = std::acos(std::clamp(u.z, -1.0, 1.0));
    return {std::min(phi * kInv2Pi, kOneMinusEpsilon), theta * kInvPi};
}

} // namespace

bool Sphere::intersect(const Ray& ray, double tMax, ShapeHit& hit) const {
    if (!isTraceable(Ray{ray.o, ray.d, tMax}) || !intersectTraceable(ray, tMax, hit)) return false;
    hit.uv = uvAt(surfaceAt(ray, hit));
    return true;
}

Vec2 Sphere::uvAt(const SurfacePoint& surface) {
    return sphericalUv(surface.n);
}

SphereRayDirection::SphereRayDirection(const Vec3& d) {
    // Work with the unit direction: the discriminant below is then a squared distance. Dividing
    // by the largest component first keeps |d| from overflowing or underflowing.
    scale = maxComponent(absVec(d));
    Vec3 dScaled = d / scale;
    lenScaled = glm::length(dScaled); // in [1, √3]
    dn = dScaled / lenScaled;
}

bool Sphere::intersectTraceable(const Ray& ray, const SphereRayDirection& dir, double tMax,
                                ShapeHit& hit) const {
    const Vec3& dn = dir.dn;
    const double scale = dir.scale, lenScaled = dir.lenScaled;

    Vec3 f = ray.o - center;
    double r2 = radius * radius;
    double ff = glm::dot(f, f);
    double b = glm::dot(f, dn); // half the usual b, with a = 1
    // r² − (distance from the centre to the line)², not b² − c: no cancellation when the sphere
    // is small and far away (Ray Tracing Gems, ch. 7).
    Vec3 perp = f - b * dn;
    double disc = r2 - glm::dot(perp, perp);
    if (!(disc >= 0.0)) return false;
    double c = ff - r2;
    // Add terms of the same sign only; the other root follows from t0·t1 = c.
    double q = -(b + std::copysign(std::sqrt(disc), b));
    if (q == 0.0) return false; // origin on the sphere, ray tangent: both roots are 0
    double tNear = q, tFar = c / q;
    if (tNear > tFar) std::swap(tNear, tFar);

    // A root whose sign rounding can flip is not a hit: it is the surface the ray starts on.
    // c is off by at most gamma(7)·(|f|² + r²) (f itself rounds once), and that error reaches the
    // small root as Δc/|q|; the second term covers the rounding of q itself.
    double tError = gamma(16) * (ff + r2) / std::fabs(q) + gamma(8) * (std::sqrt(ff) + radius);
    double tUnit = tNear > tError ? tNear : tFar;
    if (!(tUnit > tError)) return false;
    double t = tUnit / lenScaled / scale;
    if (!(t > 0.0 && t < tMax)) return false;
    hit.t = t;
    return true;
}

SurfacePoint Sphere::surfaceAt(const Ray& ray, const ShapeHit& hit) const {
    Vec3 local = (ray.o - center) + hit.t * ray.d;
    double len = glm::length(local);
    Vec3 u = (len > 0.0 && std::isfinite(len)) ? local / len : Vec3(0, 0, 1);
    SurfacePoint sp;
    // Re-projected: off the sphere by the rounding of this line only, not by that of o + t·d.
    sp.p = center + radius * u;
    // Per axis: |u| is 1 within 3.5 ulp (radial error ≤ 4.5 ulp·r), plus one rounding of the
    // sum, |p| ≤ |center| + r. Holds whatever the distance of the centre from the origin.
    sp.pError = gamma(6) * (absVec(center) + Vec3(radius));
    sp.n = u;
    return sp;
}

} // namespace mc
