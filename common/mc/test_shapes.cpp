// Ray tests of the four shapes: exact cases, grazing and tangent rays, watertightness, rays
// spawned from hits, extreme scales against a 113-bit reference, and bad input.
#include "mc/disc.h"
#include "mc/quad.h"
#include "mc/rng.h"
#include "mc/scene.h"
#include "mc/sphere.h"
#include "mc/triangle.h"
#include "mclab_catch.h"

#include <boost/multiprecision/cpp_bin_float.hpp>
#include <functional>
#include <string>
#include <vector>

using namespace mc;

namespace {

const double kNan = std::numeric_limits<double>::quiet_NaN();

// ---- Reference arithmetic: IEEE quad precision (113-bit significand), exact on double inputs
// up to its own rounding, ~1e-34.
using Real = boost::multiprecision::cpp_bin_float_quad;

struct RVec {
    Real x, y, z;
};
RVec toReal(const Vec3& v) {
    return {Real(v.x), Real(v.y), Real(v.z)};
}
RVec operator-(const RVec& a, const RVec& b) {
    return {a.x - b.x, a.y - b.y, a.z - b.z};
}
Real dot(const RVec& a, const RVec& b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
RVec cross(const RVec& a, const RVec& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

/// Exact t where `ray` meets the plane through c with (any-length) normal n.
double referencePlaneT(const Ray& ray, const RVec& c, const RVec& n) {
    RVec o = toReal(ray.o), d = toReal(ray.d);
    return double(dot(c - o, n) / dot(d, n));
}
/// Exact smallest positive root for the sphere; -1 if none.
double referenceSphereT(const Ray& ray, const Sphere& s) {
    RVec f = toReal(ray.o) - toReal(s.center), d = toReal(ray.d);
    Real r = s.radius;
    Real a = dot(d, d), b = dot(f, d), c = dot(f, f) - r * r;
    Real disc = b * b - a * c;
    if (disc < 0) return -1.0;
    Real sq = boost::multiprecision::sqrt(disc);
    Real t0 = (-b - sq) / a, t1 = (-b + sq) / a;
    if (t0 > 0) return double(t0);
    if (t1 > 0) return double(t1);
    return -1.0;
}

// Distance of a point from each shape's exact surface (its plane for planar shapes).
double surfaceDistance(const Sphere& s, const Vec3& p) {
    RVec v = toReal(p) - toReal(s.center);
    return double(boost::multiprecision::sqrt(dot(v, v)) - Real(s.radius));
}
double planeDistance(const Vec3& p, const Vec3& onPlane, const RVec& n) {
    return double(dot(toReal(p) - toReal(onPlane), n) / boost::multiprecision::sqrt(dot(n, n)));
}
RVec exactNormal(const Triangle& t) {
    return cross(toReal(t.p1) - toReal(t.p0), toReal(t.p2) - toReal(t.p0));
}
RVec exactNormal(const Quad& q) {
    return cross(toReal(q.edge1), toReal(q.edge2));
}
double surfaceDistance(const Triangle& t, const Vec3& p) {
    return planeDistance(p, t.p0, exactNormal(t));
}
double surfaceDistance(const Quad& q, const Vec3& p) {
    return planeDistance(p, q.corner, exactNormal(q));
}
double surfaceDistance(const Disc& d, const Vec3& p) {
    return planeDistance(p, d.center, toReal(d.normal));
}

// ---- Sampling helpers.
Vec3 randomUnit(Rng& rng) {
    double z = 1.0 - 2.0 * rng.uniform();
    double r = safeSqrt(1.0 - z * z);
    double phi = kTwoPi * rng.uniform();
    return {r * std::cos(phi), r * std::sin(phi), z};
}
/// Uniform in [lo, hi): keeps sampled targets away from the rims, where the rounding of a
/// target far from the origin could put it outside the shape.
double uniformIn(Rng& rng, double lo, double hi) {
    return lo + (hi - lo) * rng.uniform();
}

Vec3 samplePoint(const Sphere& s, Rng& rng) {
    return s.center + s.radius * randomUnit(rng);
}
Vec3 samplePoint(const Triangle& t, Rng& rng) {
    double su = std::sqrt(uniformIn(rng, 0.01, 0.99)), v = uniformIn(rng, 0.01, 0.99);
    return (1.0 - su) * t.p0 + su * (1.0 - v) * t.p1 + su * v * t.p2;
}
Vec3 samplePoint(const Quad& q, Rng& rng) {
    return q.pointAt(uniformIn(rng, 0.01, 0.99), uniformIn(rng, 0.01, 0.99));
}
Vec3 samplePoint(const Disc& d, Rng& rng) {
    Frame f(d.normal);
    double r = d.radius * std::sqrt(uniformIn(rng, 0.0, 0.98)), phi = kTwoPi * rng.uniform();
    return d.center + f.toWorld(Vec3(r * std::cos(phi), r * std::sin(phi), 0.0));
}

constexpr bool isClosed(const Sphere&) {
    return true;
}
template <class S>
constexpr bool isClosed(const S&) {
    return false;
}

// ---- The shapes every scale test is run on: size `scale`, moved by `shift`.
const std::vector<double> kScales = {1e-6, 1.0, 1e6};
const std::vector<Vec3> kShifts = {Vec3(0.0), Vec3(1e5, -0.7e5, 0.3e5)};

Sphere makeSphere(double scale, const Vec3& shift) {
    return {shift + scale * Vec3(0.3, -0.2, 0.1), scale};
}
Triangle makeTriangle(double scale, const Vec3& shift) {
    return {shift + scale * Vec3(-0.4, -0.3, 0.1), shift + scale * Vec3(0.6, -0.2, -0.2),
            shift + scale * Vec3(0.1, 0.7, 0.3)};
}
Quad makeQuad(double scale, const Vec3& shift) {
    return {shift + scale * Vec3(-0.5, -0.4, 0.2), scale * Vec3(1.0, 0.2, -0.1),
            scale * Vec3(-0.15, 0.9, 0.35)};
}
Disc makeDisc(double scale, const Vec3& shift) {
    return {shift + scale * Vec3(0.1, 0.2, -0.3), glm::normalize(Vec3(0.3, -0.5, 0.8)), scale};
}

bool isUnit(const Vec3& n) {
    return std::fabs(glm::length(n) - 1.0) < 1e-14;
}

/// Hits from random rays aimed at the shape; from each, rays spawned with spawnRay in random
/// and grazing directions (for the sphere: outward ones) must not hit the shape again. Also
/// checks each hit's pError bounds its true distance from the surface.
template <class S>
void checkSpawnedRaysNeverReHit(const S& shape, double scale, const Vec3& shift, Rng& rng) {
    const int kRays = 2000;
    int hits = 0, reHits = 0, badBounds = 0, badPoints = 0;
    for (int i = 0; i < kRays; ++i) {
        Vec3 target = samplePoint(shape, rng);
        Vec3 origin = target + (scale * uniformIn(rng, 0.2, 2.0)) * randomUnit(rng);
        Ray ray{origin, target - origin};
        ShapeHit h;
        if (!shape.intersect(ray, kInfinity, h)) continue;
        ++hits;
        SurfacePoint sp = shape.surfaceAt(ray, h);
        if (!isFinite(sp.p) || !isFinite(sp.pError) || !isUnit(sp.n)) {
            ++badPoints;
            continue;
        }
        // The error box must reach the true surface along the normal.
        double reach = glm::dot(absVec(sp.n), sp.pError);
        if (std::fabs(surfaceDistance(shape, sp.p)) > reach) ++badBounds;

        for (int k = 0; k < 4; ++k) {
            Vec3 w = randomUnit(rng);
            if (k >= 2) { // grazing: 10^-1 to 10^-17 off the tangent plane
                Vec3 tangent = glm::normalize(glm::cross(sp.n, w));
                double lift = std::pow(10.0, -uniformIn(rng, 1.0, 17.0));
                w = tangent + (k == 2 ? lift : -lift) * sp.n;
            }
            if (isClosed(shape) && glm::dot(w, sp.n) < 0.0) w = -w; // leave the sphere
            Ray spawned = spawnRay(sp.p, sp.pError, sp.n, w);
            ShapeHit again;
            if (shape.intersect(spawned, kInfinity, again)) {
                ++reHits;
                UNSCOPED_INFO("re-hit at t = " << again.t << " from p = (" << sp.p.x << ", "
                                               << sp.p.y << ", " << sp.p.z
                                               << "), w·n = " << glm::dot(w, sp.n));
            }
        }
    }
    INFO("scale " << scale << ", shift " << shift.x << ": " << hits << " hits");
    CHECK(hits >= kRays * 99 / 100);
    CHECK(badPoints == 0);
    CHECK(badBounds == 0);
    CHECK(reHits == 0);
}

template <class S>
void checkUntraceableRaysMiss(const S& shape) {
    const Vec3 o(0.1, 0.2, 5.0), d(0.0, 0.0, -1.0);
    std::vector<Ray> bad = {
        {Vec3(kNan, 0, 0), d}, {Vec3(0, kInfinity, 0), d},  {o, Vec3(0, 0, kNan)},
        {o, Vec3(kNan)},       {o, Vec3(0, 0, -kInfinity)}, {o, Vec3(kInfinity, 0, -1)},
        {o, Vec3(0.0)},        {o, Vec3(-0.0, 0.0, -0.0)}};
    for (const Ray& r : bad) {
        ShapeHit h;
        CHECK_FALSE(shape.intersect(r, kInfinity, h));
        CHECK(h.t == kInfinity); // untouched
    }
    // The ray itself is fine; the limit passed is not.
    ShapeHit h;
    REQUIRE(shape.intersect(Ray{o, d}, kInfinity, h));
    for (double tMax : {0.0, -1.0, kNan, -kInfinity})
        CHECK_FALSE(shape.intersect(Ray{o, d}, tMax, h));
}

/// The limit is strict and is the argument, not ray.tMax.
template <class S>
void checkTMax(const S& shape, const Ray& ray) {
    ShapeHit h;
    REQUIRE(shape.intersect(ray, kInfinity, h));
    double t = h.t;
    ShapeHit h2;
    CHECK_FALSE(shape.intersect(ray, t, h2));
    CHECK_FALSE(shape.intersect(ray, 0.5 * t, h2));
    CHECK(shape.intersect(ray, nextUp(t), h2));
    CHECK(h2.t == t);
    Ray shortRay = ray;
    shortRay.tMax = 0.25 * t; // ignored by intersect
    CHECK(shape.intersect(shortRay, kInfinity, h2));
}

/// The same hit distance whatever the length of the direction (t scales as 1/|d|).
template <class S>
void checkDirectionLength(const S& shape, const Ray& ray) {
    ShapeHit h;
    REQUIRE(shape.intersect(ray, kInfinity, h));
    double distance = h.t * glm::length(ray.d);
    // |d|² over- or underflows at 1e±200: the shapes must not square |d| unscaled.
    for (double k : {1e-200, 1e-3, 7.0, 1e200}) {
        Ray scaled{ray.o, k * ray.d};
        ShapeHit hs;
        INFO("direction scaled by " << k);
        REQUIRE(shape.intersect(scaled, kInfinity, hs));
        CHECK(hs.t * k * glm::length(ray.d) == Approx(distance).epsilon(1e-13));
    }
}

} // namespace

// ---------------------------------------------------------------------------------------------
// Exact cases.

TEST_CASE("Sphere: direct hits give the known t, point, outward normal and uv", "[shapes]") {
    Sphere s{Vec3(1, 2, 3), 2.0};
    struct Case {
        Vec3 o, d, p, n;
        double t;
        Vec2 uv;
    };
    std::vector<Case> cases = {
        {Vec3(1, 2, 10), Vec3(0, 0, -1), Vec3(1, 2, 5), Vec3(0, 0, 1), 5.0, Vec2(0.0, 0.0)},
        {Vec3(10, 2, 3), Vec3(-2, 0, 0), Vec3(3, 2, 3), Vec3(1, 0, 0), 3.5, Vec2(0.0, 0.5)},
        {Vec3(1, -10, 3), Vec3(0, 4, 0), Vec3(1, 0, 3), Vec3(0, -1, 0), 2.5, Vec2(0.75, 0.5)},
        {Vec3(-3, 2, 3), Vec3(1, 0, 0), Vec3(-1, 2, 3), Vec3(-1, 0, 0), 2.0, Vec2(0.5, 0.5)},
        {Vec3(1, 2, -7), Vec3(0, 0, 1), Vec3(1, 2, 1), Vec3(0, 0, -1), 8.0, Vec2(0.0, 1.0)},
    };
    for (const Case& c : cases) {
        Ray ray{c.o, c.d};
        ShapeHit h;
        REQUIRE(s.intersect(ray, kInfinity, h));
        CHECK(h.t == Approx(c.t).epsilon(1e-15));
        CHECK(h.uv.y == Approx(c.uv.y).margin(1e-15));
        if (c.uv.y > 0.0 && c.uv.y < 1.0) CHECK(h.uv.x == Approx(c.uv.x).margin(1e-15));
        SurfacePoint sp = s.surfaceAt(ray, h);
        CHECK(glm::length(sp.p - c.p) < 1e-15);
        CHECK(glm::length(sp.n - c.n) < 1e-15);
        CHECK(minComponent(sp.pError) > 0.0);
    }
    CHECK(s.bounds().lo == Vec3(-1, 0, 1));
    CHECK(s.bounds().hi == Vec3(3, 4, 5));
}

TEST_CASE("Triangle: direct hits from both sides, front normal, barycentrics", "[shapes]") {
    Triangle tri{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
    for (double side : {1.0, -1.0}) {
        Ray ray{Vec3(0.25, 0.5, 2.0 * side), Vec3(0, 0, -side)};
        ShapeHit h;
        REQUIRE(tri.intersect(ray, kInfinity, h));
        CHECK(h.t == Approx(2.0).epsilon(1e-15));
        CHECK(h.uv.x == Approx(0.25).epsilon(1e-15));
        CHECK(h.uv.y == Approx(0.5).epsilon(1e-15));
        SurfacePoint sp = tri.surfaceAt(ray, h);
        CHECK(glm::length(sp.p - Vec3(0.25, 0.5, 0.0)) < 1e-15);
        CHECK(sp.n == Vec3(0, 0, 1)); // the front normal from either side
    }
    ShapeHit h;
    CHECK_FALSE(tri.intersect(Ray{Vec3(0.75, 0.5, 1.0), Vec3(0, 0, -1)}, kInfinity, h)); // outside
    CHECK_FALSE(tri.intersect(Ray{Vec3(0.25, 0.25, 1.0), Vec3(0, 0, 1)}, kInfinity, h)); // behind
}

TEST_CASE("Quad: direct hits from both sides, front normal, edge coordinates", "[shapes]") {
    Quad q{Vec3(1, 1, 1), Vec3(2, 0, 0), Vec3(0, 3, 0)};
    for (double side : {1.0, -1.0}) {
        Ray ray{Vec3(2.5, 1.75, 1.0 + 4.0 * side), Vec3(0, 0, -2.0 * side)};
        ShapeHit h;
        REQUIRE(q.intersect(ray, kInfinity, h));
        CHECK(h.t == Approx(2.0).epsilon(1e-15));
        CHECK(h.uv.x == Approx(0.75).epsilon(1e-15));
        CHECK(h.uv.y == Approx(0.25).epsilon(1e-15));
        SurfacePoint sp = q.surfaceAt(ray, h);
        CHECK(glm::length(sp.p - Vec3(2.5, 1.75, 1.0)) < 1e-15);
        CHECK(sp.n == Vec3(0, 0, 1));
    }
    ShapeHit h;
    CHECK_FALSE(q.intersect(Ray{Vec3(3.5, 2, 2), Vec3(0, 0, -1)}, kInfinity, h)); // s > 1
    CHECK_FALSE(q.intersect(Ray{Vec3(2, 0.5, 2), Vec3(0, 0, -1)}, kInfinity, h)); // t < 0
    CHECK_FALSE(q.intersect(Ray{Vec3(2, 2, 2), Vec3(0, 0, 1)}, kInfinity, h));    // behind
}

TEST_CASE("Disc: direct hits from both sides, front normal, (r/R, φ/2π)", "[shapes]") {
    Disc d{Vec3(0, 0, 1), Vec3(0, 0, 1), 2.0};
    Frame f(d.normal);
    for (double side : {1.0, -1.0}) {
        Vec3 target = Vec3(0, 0, 1) + f.toWorld(Vec3(0.0, 1.5, 0.0)); // φ = π/2
        Ray ray{target + Vec3(0, 0, 3.0 * side), Vec3(0, 0, -side)};
        ShapeHit h;
        REQUIRE(d.intersect(ray, kInfinity, h));
        CHECK(h.t == Approx(3.0).epsilon(1e-15));
        CHECK(h.uv.x == Approx(0.75).epsilon(1e-15));
        CHECK(h.uv.y == Approx(0.25).epsilon(1e-15));
        SurfacePoint sp = d.surfaceAt(ray, h);
        CHECK(glm::length(sp.p - target) < 1e-15);
        CHECK(sp.n == Vec3(0, 0, 1));
    }
    ShapeHit h;
    CHECK_FALSE(d.intersect(Ray{Vec3(1.5, 1.5, 2), Vec3(0, 0, -1)}, kInfinity, h)); // r > R
    CHECK_FALSE(d.intersect(Ray{Vec3(0, 0, 2), Vec3(0, 0, 1)}, kInfinity, h));      // behind
}

TEST_CASE("Disc::bounds is the tight box of the disc", "[shapes]") {
    Disc flat{Vec3(1, 2, 3), Vec3(0, 0, 1), 2.0};
    Bounds3 b = flat.bounds();
    CHECK(b.lo.x == Approx(-1.0).epsilon(1e-14));
    CHECK(b.hi.y == Approx(4.0).epsilon(1e-14));
    CHECK(b.hi.z - b.lo.z < 1e-14);
    CHECK(b.lo.z <= 3.0);
    CHECK(b.hi.z >= 3.0);

    Rng rng(21, 5);
    for (int i = 0; i < 500; ++i) {
        Disc d{Vec3(1e5 * (rng.uniform() - 0.5)), randomUnit(rng),
               std::pow(10.0, uniformIn(rng, -6, 6))};
        Bounds3 box = d.bounds();
        for (int a = 0; a < 3; ++a) {
            double extent = d.radius * std::sqrt(std::max(0.0, 1.0 - d.normal[a] * d.normal[a]));
            CHECK(box.hi[a] - d.center[a] ==
                  Approx(extent).epsilon(1e-9).margin(1e-15 * std::fabs(d.center[a])));
            CHECK(d.center[a] - box.lo[a] ==
                  Approx(extent).epsilon(1e-9).margin(1e-15 * std::fabs(d.center[a])));
        }
        // Points on the rim lie in the box.
        Frame f(d.normal);
        for (int k = 0; k < 16; ++k) {
            double phi = kTwoPi * k / 16.0;
            Vec3 p = d.center + f.toWorld(d.radius * Vec3(std::cos(phi), std::sin(phi), 0.0));
            for (int a = 0; a < 3; ++a) {
                double slack = 4.0 * gamma(1) * (std::fabs(d.center[a]) + d.radius);
                CHECK(p[a] >= box.lo[a] - slack);
                CHECK(p[a] <= box.hi[a] + slack);
            }
        }
    }
}

TEST_CASE("Every shape: tMax is strict and is the argument, not ray.tMax", "[shapes]") {
    Ray down{Vec3(0.1, 0.2, 5.0), Vec3(0, 0, -1)};
    checkTMax(Sphere{Vec3(0.0), 1.0}, down);
    checkTMax(Sphere{Vec3(0.0), 10.0}, down); // from inside
    checkTMax(Triangle{Vec3(-1, -1, 0), Vec3(1, -1, 0), Vec3(0, 1, 0)}, down);
    checkTMax(Quad{Vec3(-1, -1, 0), Vec3(2, 0, 0), Vec3(0, 2, 0)}, down);
    checkTMax(Disc{Vec3(0.0), Vec3(0, 0, 1), 1.0}, down);
}

TEST_CASE("Every shape: a hit behind the origin is not reported", "[shapes]") {
    Ray up{Vec3(0.1, 0.2, 5.0), Vec3(0, 0, 1)};
    ShapeHit h;
    CHECK_FALSE(Sphere{Vec3(0.0), 1.0}.intersect(up, kInfinity, h));
    CHECK_FALSE(
        Triangle{Vec3(-1, -1, 0), Vec3(1, -1, 0), Vec3(0, 1, 0)}.intersect(up, kInfinity, h));
    CHECK_FALSE(Quad{Vec3(-1, -1, 0), Vec3(2, 0, 0), Vec3(0, 2, 0)}.intersect(up, kInfinity, h));
    CHECK_FALSE(Disc{Vec3(0.0), Vec3(0, 0, 1), 1.0}.intersect(up, kInfinity, h));
    CHECK(h.t == kInfinity);
}

TEST_CASE("Every shape: NaN, Inf and zero directions, NaN origins and bad limits miss",
          "[shapes]") {
    checkUntraceableRaysMiss(Sphere{Vec3(0.0), 1.0});
    checkUntraceableRaysMiss(Triangle{Vec3(-1, -1, 0), Vec3(1, -1, 0), Vec3(0, 1, 0)});
    checkUntraceableRaysMiss(Quad{Vec3(-1, -1, 0), Vec3(2, 0, 0), Vec3(0, 2, 0)});
    checkUntraceableRaysMiss(Disc{Vec3(0.0), Vec3(0, 0, 1), 1.0});
}

TEST_CASE("Every shape: directions need not be unit length", "[shapes]") {
    Ray ray{Vec3(0.1, 0.2, 5.0), glm::normalize(Vec3(0.01, -0.02, -1))};
    checkDirectionLength(Sphere{Vec3(0.0), 1.0}, ray);
    checkDirectionLength(Triangle{Vec3(-1, -1, 0), Vec3(1, -1, 0), Vec3(0, 1, 0)}, ray);
    checkDirectionLength(Quad{Vec3(-1, -1, 0), Vec3(2, 0, 0), Vec3(0, 2, 0)}, ray);
    checkDirectionLength(Disc{Vec3(0.0), Vec3(0, 0, 1), 1.0}, ray);
}

// ---------------------------------------------------------------------------------------------
// Grazing, tangent and edge rays.

TEST_CASE("Planar shapes: grazing rays hit at the right t down to 1e-300 of slope", "[shapes]") {
    Triangle tri{Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 2, 0)};
    Quad quad{Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 2, 0)};
    Disc disc{Vec3(0, 0, 0), Vec3(0, 0, 1), 1.0};
    for (double side : {1.0, -1.0}) {
        for (int k = 1; k <= 300; k += 7) {
            // From height h, sloping down to meet the plane at (0.5, 0.25, 0), t = 1.5.
            double h = side * std::pow(10.0, -k);
            Ray ray{Vec3(-1.0, 0.25, h), Vec3(1.0, 0.0, -h / 1.5)};
            INFO("height " << h);
            ShapeHit ht, hq, hd;
            REQUIRE(tri.intersect(ray, kInfinity, ht));
            REQUIRE(quad.intersect(ray, kInfinity, hq));
            REQUIRE(disc.intersect(ray, kInfinity, hd));
            CHECK(ht.t == Approx(1.5).epsilon(1e-14));
            CHECK(hq.t == Approx(1.5).epsilon(1e-14));
            CHECK(hd.t == Approx(1.5).epsilon(1e-14));
            CHECK(ht.uv.x == Approx(0.25).epsilon(1e-14));
            CHECK(hq.uv.x == Approx(0.25).epsilon(1e-14));
            CHECK(hd.uv.x == Approx(std::sqrt(0.3125)).epsilon(1e-14));
        }
    }
    // Parallel above the plane, and in the plane itself: no hit and no NaN.
    for (const Ray& ray :
         {Ray{Vec3(-1.0, 0.25, 1e-10), Vec3(1, 0, 0)}, Ray{Vec3(-1.0, 0.25, 0.0), Vec3(1, 0, 0)},
          Ray{Vec3(-1.0, 0.25, 0.0), Vec3(1, 0.1, 0)}}) {
        ShapeHit h;
        CHECK_FALSE(tri.intersect(ray, kInfinity, h));
        CHECK_FALSE(quad.intersect(ray, kInfinity, h));
        CHECK_FALSE(disc.intersect(ray, kInfinity, h));
    }
}

TEST_CASE("Quad and triangle: rays along and onto an edge", "[shapes]") {
    Triangle tri{Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 2, 0)};
    Quad quad{Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 2, 0)};
    Disc disc{Vec3(0, 0, 0), Vec3(0, 0, 1), 1.0};
    ShapeHit h;
    // Lying in the plane, along the edge y = 0: parallel, so no hit (and no NaN).
    for (const Ray& along :
         {Ray{Vec3(-1, 0, 0), Vec3(1, 0, 0)}, Ray{Vec3(0.5, 0, 0), Vec3(1, 0, 0)}}) {
        CHECK_FALSE(tri.intersect(along, kInfinity, h));
        CHECK_FALSE(quad.intersect(along, kInfinity, h));
    }
    // Onto the edge (and the corner) from above: exactly representable, so the edge counts.
    for (const Vec3& onEdge : {Vec3(1, 0, 0), Vec3(0, 0, 0), Vec3(0, 1.5, 0), Vec3(1, 1, 0)}) {
        Ray ray{onEdge + Vec3(0, 0, 1), Vec3(0, 0, -1)};
        INFO("point " << onEdge.x << ", " << onEdge.y);
        REQUIRE(tri.intersect(ray, kInfinity, h));
        CHECK(h.t == 1.0);
        REQUIRE(quad.intersect(ray, kInfinity, h));
        CHECK(h.t == 1.0);
    }
    // The rim of the disc.
    REQUIRE(disc.intersect(Ray{Vec3(1, 0, 1), Vec3(0, 0, -1)}, kInfinity, h));
    CHECK(h.uv.x == 1.0);
    // The edge of the quad at s = 1.
    REQUIRE(quad.intersect(Ray{Vec3(2, 1, 1), Vec3(0, 0, -1)}, kInfinity, h));
    CHECK(h.uv.x == 1.0);
}

TEST_CASE("Sphere: tangent rays just hit or just miss, never NaN", "[shapes]") {
    Sphere s{Vec3(0.0), 1.0};
    // Offsets around the exact tangent y = 1.
    for (int ulps = -64; ulps <= 64; ++ulps) {
        double y = 1.0;
        for (int k = 0; k < std::abs(ulps); ++k)
            y = ulps > 0 ? nextUp(y) : nextDown(y);
        Ray ray{Vec3(-5.0, y, 0.0), Vec3(1, 0, 0)};
        ShapeHit h;
        if (s.intersect(ray, kInfinity, h)) {
            CHECK(std::isfinite(h.t));
            CHECK(std::fabs(h.t - 5.0) < 1e-6); // the tangent point is only √ε-sharp
            CHECK(std::isfinite(h.uv.x));
            SurfacePoint sp = s.surfaceAt(ray, h);
            CHECK(isFinite(sp.p));
            CHECK(isUnit(sp.n));
        }
    }
    ShapeHit h;
    CHECK_FALSE(s.intersect(Ray{Vec3(-5.0, 1.0 + 1e-7, 0.0), Vec3(1, 0, 0)}, kInfinity, h));
    REQUIRE(s.intersect(Ray{Vec3(-5.0, 1.0 - 1e-7, 0.0), Vec3(1, 0, 0)}, kInfinity, h));
    CHECK(h.t == Approx(5.0 - std::sqrt(1.0 - sqr(1.0 - 1e-7))).epsilon(1e-12));

    // Random tangent rays at every scale.
    Rng rng(31, 5);
    for (double scale : kScales) {
        for (const Vec3& shift : kShifts) {
            Sphere sphere = makeSphere(scale, shift);
            int hits = 0;
            for (int i = 0; i < 2000; ++i) {
                Vec3 d = randomUnit(rng);
                Vec3 perp = glm::normalize(glm::cross(d, randomUnit(rng)));
                Vec3 o = sphere.center + sphere.radius * perp - 3.0 * sphere.radius * d;
                Ray ray{o, d};
                if (!sphere.intersect(ray, kInfinity, h)) continue;
                ++hits;
                REQUIRE(std::isfinite(h.t));
                REQUIRE(std::fabs(h.t - 3.0 * scale) <= 1e-6 * scale + 1e-9 * glm::length(shift));
                SurfacePoint sp = sphere.surfaceAt(ray, h);
                REQUIRE(isFinite(sp.p));
                REQUIRE(isUnit(sp.n));
            }
            (void)hits; // either way is right for a tangent ray
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Watertightness.

TEST_CASE("Triangle: rays through a shared edge hit at least one of the two triangles",
          "[shapes]") {
    Rng rng(41, 5);
    for (double scale : kScales) {
        for (const Vec3& shift : kShifts) {
            int holes = 0, rays = 0;
            for (int pair = 0; pair < 50; ++pair) {
                // A planar pair a b c, b a d with no sliver: c off the edge's middle.
                Vec3 a = shift + scale * randomUnit(rng);
                Vec3 edge = scale * uniformIn(rng, 0.3, 1.5) * randomUnit(rng);
                Vec3 b = a + edge;
                Vec3 across = glm::normalize(glm::cross(edge, randomUnit(rng)));
                Vec3 c = a + uniformIn(rng, 0.2, 0.8) * edge +
                         (glm::length(edge) * uniformIn(rng, 0.3, 1.0)) * across;
                Vec3 dOpp = a + b - c; // the parallelogram's fourth corner
                Triangle t1{a, b, c}, t2{b, a, dOpp};
                Vec3 n = t1.normal();
                for (int i = 0; i < 400; ++i) {
                    // Rounding puts the target just off the edge, on either side.
                    Vec3 target = a + uniformIn(rng, 0.01, 0.99) * (b - a);
                    Vec3 dir = randomUnit(rng);
                    if (std::fabs(glm::dot(dir, n)) < 1e-3) continue; // in-plane: no hit is right
                    Ray ray{target - scale * uniformIn(rng, 0.5, 3.0) * dir, dir};
                    ShapeHit h;
                    ++rays;
                    if (!t1.intersect(ray, kInfinity, h) && !t2.intersect(ray, kInfinity, h))
                        ++holes;
                }
            }
            INFO("scale " << scale << ", shift " << shift.x << ", rays " << rays);
            CHECK(holes == 0);
        }
    }
}

TEST_CASE("Triangle: rays through a shared vertex hit at least one triangle of the fan",
          "[shapes]") {
    Rng rng(42, 5);
    for (double scale : kScales) {
        for (const Vec3& shift : kShifts) {
            int holes = 0, rays = 0;
            for (int fan = 0; fan < 50; ++fan) {
                Vec3 center = shift + scale * randomUnit(rng);
                Frame f(randomUnit(rng));
                std::vector<Triangle> tris;
                const int kSides = 5 + fan % 4;
                double phase = kTwoPi * rng.uniform();
                auto ring = [&](int k) { // bit-identical vertices where triangles meet
                    double phi = phase + kTwoPi * (k % kSides) / kSides;
                    return center + f.toWorld(scale * Vec3(std::cos(phi), std::sin(phi), 0.0));
                };
                for (int k = 0; k < kSides; ++k)
                    tris.push_back({center, ring(k), ring(k + 1)});
                for (int i = 0; i < 200; ++i) {
                    Vec3 dir = randomUnit(rng);
                    if (std::fabs(glm::dot(dir, f.n)) < 1e-3) continue;
                    Ray ray{center - scale * uniformIn(rng, 0.5, 3.0) * dir, dir};
                    ++rays;
                    bool any = false;
                    for (const Triangle& t : tris) {
                        ShapeHit h;
                        any = any || t.intersect(ray, kInfinity, h);
                    }
                    if (!any) ++holes;
                }
            }
            INFO("scale " << scale << ", shift " << shift.x << ", rays " << rays);
            CHECK(holes == 0);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Rays leaving a surface.

TEST_CASE("Sphere: spawned rays never re-hit it, at every scale", "[shapes]") {
    Rng rng(51, 5);
    for (double scale : kScales)
        for (const Vec3& shift : kShifts)
            checkSpawnedRaysNeverReHit(makeSphere(scale, shift), scale, shift, rng);
}

TEST_CASE("Triangle: spawned rays never re-hit it, at every scale", "[shapes]") {
    Rng rng(52, 5);
    for (double scale : kScales)
        for (const Vec3& shift : kShifts)
            checkSpawnedRaysNeverReHit(makeTriangle(scale, shift), scale, shift, rng);
}

TEST_CASE("Quad: spawned rays never re-hit it, at every scale", "[shapes]") {
    Rng rng(53, 5);
    for (double scale : kScales)
        for (const Vec3& shift : kShifts)
            checkSpawnedRaysNeverReHit(makeQuad(scale, shift), scale, shift, rng);
}

TEST_CASE("Disc: spawned rays never re-hit it, at every scale", "[shapes]") {
    Rng rng(54, 5);
    for (double scale : kScales)
        for (const Vec3& shift : kShifts)
            checkSpawnedRaysNeverReHit(makeDisc(scale, shift), scale, shift, rng);
}

TEST_CASE("Sphere: from inside, the hit is the exit point", "[shapes]") {
    Rng rng(55, 5);
    for (double scale : kScales) {
        for (const Vec3& shift : kShifts) {
            Sphere s = makeSphere(scale, shift);
            for (int i = 0; i < 1000; ++i) {
                Vec3 o = s.center + (s.radius * uniformIn(rng, 0.0, 0.9)) * randomUnit(rng);
                Ray ray{o, randomUnit(rng) * uniformIn(rng, 0.1, 10.0)};
                ShapeHit h;
                REQUIRE(s.intersect(ray, kInfinity, h));
                double ref = referenceSphereT(ray, s);
                REQUIRE(h.t == Approx(ref).epsilon(1e-9));
                SurfacePoint sp = s.surfaceAt(ray, h);
                REQUIRE(glm::dot(sp.n, ray.d) > 0.0); // leaving through the outward side
            }
            // Spawned inward from a hit, a ray crosses the sphere and exits at the far side of
            // the chord, 2r·cos θ away.
            for (int i = 0; i < 1000; ++i) {
                Vec3 n = randomUnit(rng);
                Ray in{s.center + 3.0 * s.radius * n, -n + 0.5 * randomUnit(rng)};
                ShapeHit h;
                if (!s.intersect(in, kInfinity, h)) continue;
                SurfacePoint sp = s.surfaceAt(in, h);
                Vec3 w = -sp.n + uniformIn(rng, 0.0, 2.0) * randomUnit(rng);
                if (!(glm::dot(glm::normalize(w), sp.n) < -0.1)) continue;
                Ray spawned = spawnRay(sp.p, sp.pError, sp.n, w);
                ShapeHit exit;
                REQUIRE(s.intersect(spawned, kInfinity, exit));
                double chord = 2.0 * s.radius * -glm::dot(glm::normalize(w), sp.n);
                double travelled = exit.t * glm::length(w);
                // Within the rounding of points at the sphere's distance from the origin.
                double margin = 1e3 * gamma(1) * (glm::length(s.center) + s.radius);
                REQUIRE(travelled == Approx(chord).epsilon(1e-6).margin(margin));
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Extreme scales, against the 113-bit reference.

TEST_CASE("Sphere: radius 1e-4 at distance 1e4, and radius 1e4, to 1e-12 in t", "[shapes]") {
    Rng rng(61, 5);
    struct Setup {
        double radius, distance, originSpread;
    };
    for (const Setup& setup : {Setup{1e-4, 1e4, 1.0}, Setup{1e4, 0.0, 3e4}, Setup{1e4, 1e5, 1e3}}) {
        double worst = 0.0, worstPoint = 0.0;
        int badBounds = 0;
        for (int i = 0; i < 2000; ++i) {
            Sphere s{setup.distance * randomUnit(rng), setup.radius};
            Vec3 o = setup.originSpread * uniformIn(rng, 0.0, 1.0) * randomUnit(rng);
            Vec3 target = s.center + (s.radius * uniformIn(rng, 0.0, 0.999)) * randomUnit(rng);
            Ray ray{o, (target - o) * uniformIn(rng, 0.5, 2.0)};
            double ref = referenceSphereT(ray, s);
            REQUIRE(ref > 0.0);
            ShapeHit h;
            REQUIRE(s.intersect(ray, kInfinity, h));
            worst = std::max(worst, std::fabs(h.t - ref) / ref);
            SurfacePoint sp = s.surfaceAt(ray, h);
            double radial = std::fabs(surfaceDistance(s, sp.p));
            worstPoint = std::max(worstPoint, radial / s.radius);
            if (radial > glm::dot(absVec(sp.n), sp.pError)) ++badBounds;
        }
        INFO("radius " << setup.radius << " at " << setup.distance << ": worst relative t error "
                       << worst << ", worst radial point error / r " << worstPoint);
        CHECK(worst < 1e-12);
        CHECK(badBounds == 0); // the reprojected point is within its stated error of the sphere
    }
}

namespace {

template <class S>
void checkPlanarAccuracy(const S& shape, const RVec& onPlane, const RVec& n, double scale, Rng& rng,
                         double& worst) {
    for (int i = 0; i < 2000; ++i) {
        Vec3 target = samplePoint(shape, rng);
        Vec3 dir = randomUnit(rng);
        Vec3 nApprox(double(n.x), double(n.y), double(n.z));
        if (std::fabs(glm::dot(dir, glm::normalize(nApprox))) < 0.01) continue;
        Ray ray{target - scale * uniformIn(rng, 0.5, 2.0) * dir, dir};
        ShapeHit h;
        REQUIRE(shape.intersect(ray, kInfinity, h));
        RVec o = onPlane;
        double ref = referencePlaneT(ray, o, n);
        worst = std::max(worst, std::fabs(h.t - ref) / ref);
    }
}

} // namespace

TEST_CASE("Triangle, quad and disc of size 1e-6 and 1e6: t to 1e-12", "[shapes]") {
    Rng rng(62, 5);
    for (double scale : {1e-6, 1e6}) {
        for (const Vec3& shift : kShifts) {
            double worstT = 0.0, worstQ = 0.0, worstD = 0.0;
            Triangle t = makeTriangle(scale, shift);
            Quad q = makeQuad(scale, shift);
            Disc d = makeDisc(scale, shift);
            checkPlanarAccuracy(t, toReal(t.p0), exactNormal(t), scale, rng, worstT);
            checkPlanarAccuracy(q, toReal(q.corner), exactNormal(q), scale, rng, worstQ);
            checkPlanarAccuracy(d, toReal(d.center), toReal(d.normal), scale, rng, worstD);
            INFO("scale " << scale << ", shift " << shift.x << ": worst relative t error " << worstT
                          << " (triangle), " << worstQ << " (quad), " << worstD << " (disc)");
            CHECK(worstT < 1e-12);
            CHECK(worstQ < 1e-12);
            CHECK(worstD < 1e-12);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Shadow segments between two surfaces, through the scene.

namespace {

/// A floor and a light, how to pick a point on each, and a blocker that fits between them.
struct PairCase {
    std::string name;
    std::function<void(Scene&)> addShapes;
    std::function<SurfacePoint(Rng&)> sampleFloor;
    std::function<SurfacePoint(Rng&, const SurfacePoint& from)> sampleLight;
    Quad blocker; // degenerate (zero edges) when the case has none
};

/// A point of a planar shape from its surface parameters, as an area light sampler makes it.
template <class S>
SurfacePoint pointFromUv(const S& shape, const Vec2& uv) {
    return shape.surfaceAt(Ray{}, ShapeHit{0.0, uv});
}
Vec2 randomUv(Rng& rng) {
    return {rng.uniform(), rng.uniform()};
}

std::vector<PairCase> makePairCases(double scale, const Vec3& shift) {
    const double L = scale;
    Quad floor{shift + L * Vec3(-1, -1, 0), L * Vec3(2, 0, 0), L * Vec3(0, 2, 0)};
    Quad light{shift + L * Vec3(-0.5, -0.5, 1), L * Vec3(0, 1, 0), L * Vec3(1, 0, 0)}; // faces down
    Disc disc{shift + L * Vec3(0.2, -0.1, 0.8), glm::normalize(Vec3(0.2, 0.1, -1)), 0.4 * L};
    Triangle tri{shift + L * Vec3(-0.6, 0.1, 1.2), shift + L * Vec3(0.5, 0.4, 0.9),
                 shift + L * Vec3(0.0, -0.7, 1.0)};
    Sphere ball{shift + L * Vec3(0.1, 0.2, 1.0), 0.3 * L};
    // A wall standing on the floor's edge x = 1, facing the floor: pairs near the joint.
    Quad wall{shift + L * Vec3(1, -1, 0), L * Vec3(0, 0, 1), L * Vec3(0, 2, 0)};
    Quad blocker{shift + L * Vec3(-2, -2, 0.5), L * Vec3(4, 0, 0), L * Vec3(0, 4, 0)};
    Triangle floorTri{shift + L * Vec3(-1, -1, 0), shift + L * Vec3(1, -1, 0),
                      shift + L * Vec3(0, 1, 0)};

    auto onFloor = [floor](Rng& rng) { return pointFromUv(floor, randomUv(rng)); };
    std::vector<PairCase> cases;
    cases.push_back(
        {"quad light",
         [=](Scene& s) {
             s.add(floor, kNone);
             s.add(light, kNone);
         },
         onFloor, [=](Rng& rng, const SurfacePoint&) { return pointFromUv(light, randomUv(rng)); },
         blocker});
    cases.push_back({"disc light",
                     [=](Scene& s) {
                         s.add(floor, kNone);
                         s.add(disc, kNone);
                     },
                     onFloor,
                     [=](Rng& rng, const SurfacePoint&) {
                         return pointFromUv(disc, Vec2(std::sqrt(rng.uniform()), rng.uniform()));
                     },
                     blocker});
    cases.push_back({"triangle light on a triangle floor",
                     [=](Scene& s) {
                         s.add(floorTri, kNone);
                         s.add(tri, kNone);
                     },
                     [=](Rng& rng) {
                         double su = std::sqrt(rng.uniform()), v = rng.uniform();
                         return pointFromUv(floorTri, Vec2(su * (1 - v), su * v));
                     },
                     [=](Rng& rng, const SurfacePoint&) {
                         double su = std::sqrt(rng.uniform()), v = rng.uniform();
                         return pointFromUv(tri, Vec2(su * (1 - v), su * v));
                     },
                     blocker});
    cases.push_back({"sphere light",
                     [=](Scene& s) {
                         s.add(floor, kNone);
                         s.add(ball, kNone);
                     },
                     onFloor,
                     [=](Rng& rng, const SurfacePoint& from) {
                         // The point of the sphere seen from the floor point toward a random
                         // point of the sphere: on the side facing it.
                         Vec3 target = samplePoint(ball, rng);
                         Ray ray = spawnRayTo(from.p, from.pError, from.n, target);
                         ShapeHit h;
                         if (!ball.intersect(ray, kInfinity, h)) return SurfacePoint{};
                         return ball.surfaceAt(ray, h);
                     },
                     blocker});
    cases.push_back(
        {"wall meeting the floor",
         [=](Scene& s) {
             s.add(floor, kNone);
             s.add(wall, kNone);
         },
         onFloor, [=](Rng& rng, const SurfacePoint&) { return pointFromUv(wall, randomUv(rng)); },
         Quad{}});
    return cases;
}

} // namespace

TEST_CASE("spawnRayBetween two surface points hits neither end, and a blocker between them is seen",
          "[shapes]") {
    Rng rng(71, 5);
    for (double scale : kScales) {
        for (const Vec3& shift : kShifts) {
            for (const PairCase& pc : makePairCases(scale, shift)) {
                Scene open, blocked;
                pc.addShapes(open);
                pc.addShapes(blocked);
                bool hasBlocker = glm::length(pc.blocker.edge1) > 0.0;
                if (hasBlocker) blocked.add(pc.blocker, kNone);
                open.build();
                blocked.build();
                int pairs = 0, falseBlocks = 0, missedBlocks = 0;
                for (int i = 0; i < 2000; ++i) {
                    SurfacePoint a = pc.sampleFloor(rng);
                    SurfacePoint b = pc.sampleLight(rng, a);
                    if (glm::length(b.n) == 0.0) continue; // the sphere sampler found no point
                    ++pairs;
                    Ray ray = spawnRayBetween(a.p, a.pError, a.n, b.p, b.pError, b.n);
                    if (open.occluded(ray)) ++falseBlocks;
                    if (hasBlocker && !blocked.occluded(ray)) ++missedBlocks;
                }
                INFO(pc.name << ", scale " << scale << ", shift " << shift.x << ": " << pairs
                             << " pairs");
                CHECK(pairs >= 1900);
                CHECK(falseBlocks == 0);
                CHECK(missedBlocks == 0);
            }
        }
    }
}

TEST_CASE("squareFacing: centred, of the given side, front side along the normal", "[quad]") {
    for (const mc::Vec3& n : {mc::Vec3(0, 0, 1), mc::Vec3(0, 0, -1),
                              glm::normalize(mc::Vec3(0.3, -0.2, 1)), mc::Vec3(1, 0, 0)}) {
        const mc::Vec3 c(1, -2, 3);
        const mc::Quad q = mc::squareFacing(c, n, 4.0);
        CHECK(glm::length(q.normal() - n) < 1e-12);
        CHECK(glm::length(q.pointAt(0.5, 0.5) - c) < 1e-12);
        CHECK(glm::length(q.edge1) == Approx(4.0));
        CHECK(glm::length(q.edge2) == Approx(4.0));
        CHECK(std::fabs(glm::dot(q.edge1, q.edge2)) < 1e-12);
    }
}
