#include "mc/triangle.h"

#include <glm/gtc/type_ptr.hpp>

namespace mc {

namespace {

/// a·b − c·d for the edge functions. Watertightness needs no exact sign: a shared edge is
/// evaluated from the same operands in both triangles, swapped, and round-to-nearest is
/// symmetric, so the two values are exact negatives: both triangles see the ray on the same
/// side of the edge, and it cannot slip between them. The plain form is therefore enough; it must
/// not be contracted into an fma, which would break that symmetry, so where the target has fma (and
/// the compiler may contract) the Kahan form is used instead, whose sign is exact (Jeannerod,
/// Louvet, Muller 2013), which is watertight as well. Without -mfma std::fma is a slow libm call,
/// hence not used there.
inline double differenceOfProducts(double a, double b, double c, double d) {
#ifdef __FMA__
    double cd = c * d;
    double err = std::fma(-c, d, cd); // exact: cd - c·d
    double dop = std::fma(a, b, -cd);
    return dop + err;
#else
    return a * b - c * d;
#endif
}

Vec3 permute(const Vec3& v, int x, int y, int z) {
    return {v[x], v[y], v[z]};
}

/// The largest of three values, none NaN: plain comparisons, as std::fmax may be a library call.
double max3(double a, double b, double c) {
    double m = a > b ? a : b;
    return c > m ? c : m;
}

} // namespace

// Woop, Benthin, Wald 2013, as in pbrt-v4's Triangle::Intersect: move the ray to the origin,
// permute and shear so it runs along +z, then test the 2D edge functions at (0, 0). Every
// vertex is transformed by the same arithmetic whichever triangle it belongs to, and the edge
// functions have exact signs, so a ray through a shared edge or vertex cannot slip between.
bool Triangle::intersect(const Ray& ray, double tMax, ShapeHit& hit) const {
    return isTraceable(Ray{ray.o, ray.d, tMax}) && intersectTraceable(ray, tMax, hit);
}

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
    // Permuting and then translating is the same arithmetic as translating and then permuting.
    // Indexed through value_ptr: glm's operator[] is a switch on the index, a chain of
    // branches per coordinate (5% of a shadow ray's instructions on a large mesh).
    const int kx = ray.kx, ky = ray.ky, kz = ray.kz;
    const double sx = ray.sx, sy = ray.sy, sz = ray.sz;
    const double *v0 = glm::value_ptr(p0), *v1 = glm::value_ptr(p1), *v2 = glm::value_ptr(p2);
    Vec3 a(v0[kx] - ray.o.x, v0[ky] - ray.o.y, v0[kz] - ray.o.z);
    Vec3 b(v1[kx] - ray.o.x, v1[ky] - ray.o.y, v1[kz] - ray.o.z);
    Vec3 c(v2[kx] - ray.o.x, v2[ky] - ray.o.y, v2[kz] - ray.o.z);
    a.x += sx * a.z;
    a.y += sy * a.z;
    b.x += sx * b.z;
    b.y += sy * b.z;
    c.x += sx * c.z;
    c.y += sy * c.z;

    // e0 is opposite p0 (edge p1 p2) and so on: the unnormalised barycentrics.
    double e0 = differenceOfProducts(b.x, c.y, b.y, c.x);
    double e1 = differenceOfProducts(c.x, a.y, c.y, a.x);
    double e2 = differenceOfProducts(a.x, b.y, a.y, b.x);
    // Bitwise, not short-circuit: one branch instead of a chain, each as hard to predict.
    const bool anyNegative = (e0 < 0.0) | (e1 < 0.0) | (e2 < 0.0);
    const bool anyPositive = (e0 > 0.0) | (e1 > 0.0) | (e2 > 0.0);
    if (anyNegative & anyPositive) return false;
    double det = e0 + e1 + e2;
    if (det == 0.0) return false; // ray in the triangle's plane
    // A degenerate triangle has no inside; checked only here, for the few rays that get this far.
    Vec3 areaVector = glm::cross(p1 - p0, p2 - p0);
    if (glm::dot(areaVector, areaVector) == 0.0) return false;

    double maxZRaw =
        max3(std::fabs(a.z), std::fabs(b.z), std::fabs(c.z)); // before scaling to t units
    a.z *= sz;
    b.z *= sz;
    c.z *= sz;
    double tScaled = e0 * a.z + e1 * b.z + e2 * c.z;
    double invDet = 1.0 / det;
    double t = tScaled * invDet;
    if (!(t < tMax)) return false;

    // Conservative t > 0 (pbrt-v4, "Ensure that computed triangle t is conservatively greater
    // than zero"): a hit within t's error bound of the origin is the surface the ray left.
    // Unlike pbrt-v4, the sheared x, y bounds use the actual shear |sx|, |sy| and the unscaled z
    // (world units, like x and y): still a bound, independent of |d|, and not so loose that it
    // rejects grazing rays (pbrt-v4's bound fails rays within ~1e-13 of the plane).
    double maxZ = max3(std::fabs(a.z), std::fabs(b.z), std::fabs(c.z));
    double maxX = max3(std::fabs(a.x), std::fabs(b.x), std::fabs(c.x));
    double maxY = max3(std::fabs(a.y), std::fabs(b.y), std::fabs(c.y));
    double deltaZ = gamma(3) * maxZ;
    // x = X + sx·Z rounds in X (translation), sx, the product and the sum; |X| ≤ |x| + |sx·Z|.
    double deltaX = gamma(5) * (maxX + 2.0 * std::fabs(sx) * maxZRaw);
    double deltaY = gamma(5) * (maxY + 2.0 * std::fabs(sy) * maxZRaw);
    double deltaE = 2.0 * (gamma(2) * maxX * maxY + deltaY * maxX + deltaX * maxY);
    double maxE = max3(std::fabs(e0), std::fabs(e1), std::fabs(e2));
    double deltaT =
        3.0 * (gamma(3) * maxE * maxZ + deltaE * maxZ + deltaZ * maxE) * std::fabs(invDet);
    if (!(t > deltaT)) return false;

    hit.t = t;
    hit.uv = Vec2(e1 * invDet, e2 * invDet);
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
