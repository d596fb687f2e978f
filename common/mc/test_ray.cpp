#include "mc/ray.h"
#include "mc/rng.h"
#include "mclab_catch.h"

#include <vector>

using namespace mc;

namespace {

const double kNan = std::numeric_limits<double>::quiet_NaN();

Vec3 randomUnit(Rng& rng) {
    double z = 1.0 - 2.0 * rng.uniform();
    double r = safeSqrt(1.0 - z * z);
    double phi = kTwoPi * rng.uniform();
    return {r * std::cos(phi), r * std::sin(phi), z};
}

/// Scales and offsets from the origin every spawn test runs at.
const std::vector<double> kScales = {1e-6, 1.0, 1e6};
const std::vector<Vec3> kTranslations = {Vec3(0.0), Vec3(1e5, -0.7e5, 0.3e5)};

/// The signed distance of `q` from the plane through `p` with unit normal `n`, positive on the
/// side of `w`.
double sideDistance(const Vec3& q, const Vec3& p, const Vec3& n, const Vec3& w) {
    double s = glm::dot(w, n) < 0.0 ? -1.0 : 1.0;
    return s * glm::dot(q - p, n);
}

/// Whether each coordinate of `q` moved from `p` strictly in the direction of the offset
/// (the sign of n_i on the side of w), and not at all where n_i = 0.
bool movedAwayPerAxis(const Vec3& q, const Vec3& p, const Vec3& n, const Vec3& w) {
    double s = glm::dot(w, n) < 0.0 ? -1.0 : 1.0;
    for (int i = 0; i < 3; ++i) {
        double dir = s * n[i];
        if (dir > 0.0 && !(q[i] > p[i])) return false;
        if (dir < 0.0 && !(q[i] < p[i])) return false;
        if (dir == 0.0 && q[i] != p[i]) return false;
    }
    return true;
}

} // namespace

TEST_CASE("isTraceable rejects NaN, Inf and zero directions and bad tMax", "[ray]") {
    const double inf = kInfinity;
    CHECK(isTraceable(Ray{Vec3(0.0), Vec3(0, 0, 1), kInfinity}));
    CHECK(isTraceable(Ray{Vec3(1e300), Vec3(1e-300, 0, 0), 1e-300}));
    CHECK_FALSE(isTraceable(Ray{Vec3(kNan, 0, 0), Vec3(0, 0, 1), 1.0}));
    CHECK_FALSE(isTraceable(Ray{Vec3(0, inf, 0), Vec3(0, 0, 1), 1.0}));
    CHECK_FALSE(isTraceable(Ray{Vec3(0.0), Vec3(0, 0, kNan), 1.0}));
    CHECK_FALSE(isTraceable(Ray{Vec3(0.0), Vec3(-inf, 0, 0), 1.0}));
    CHECK_FALSE(isTraceable(Ray{Vec3(0.0), Vec3(0.0), 1.0}));
    CHECK_FALSE(isTraceable(Ray{Vec3(0.0), Vec3(-0.0, 0.0, -0.0), 1.0}));
    CHECK_FALSE(isTraceable(Ray{Vec3(0.0), Vec3(0, 0, 1), 0.0}));
    CHECK_FALSE(isTraceable(Ray{Vec3(0.0), Vec3(0, 0, 1), -1.0}));
    CHECK_FALSE(isTraceable(Ray{Vec3(0.0), Vec3(0, 0, 1), kNan}));
}

TEST_CASE("Ray::at is o + t·d with t in units of |d|", "[ray]") {
    Ray r{Vec3(1, 2, 3), Vec3(0, 0, 2)};
    CHECK(r.tMax == kInfinity);
    CHECK(r.at(1.5) == Vec3(1, 2, 6));
}

TEST_CASE("offsetRayOrigin clears the error box on the side of w at every scale", "[ray]") {
    Rng rng(11, 3);
    for (double scale : kScales) {
        for (const Vec3& shift : kTranslations) {
            for (int i = 0; i < 2000; ++i) {
                Vec3 p = shift + scale * randomUnit(rng);
                Vec3 n = randomUnit(rng);
                Vec3 w = randomUnit(rng);
                Vec3 pError = gamma(6) * (absVec(p) + Vec3(scale));
                Vec3 o = offsetRayOrigin(p, pError, n, w);
                // The error box's half-width along n; the offset must reach past it.
                double halfWidth = glm::dot(absVec(n), pError);
                double moved = sideDistance(o, p, n, w);
                INFO("scale " << scale << " shift " << shift.x << " i " << i);
                REQUIRE(moved >= halfWidth * (1.0 - 1e-12));
                REQUIRE(movedAwayPerAxis(o, p, n, w));
                // ...and not absurdly further: a few ulps beyond the box.
                REQUIRE(moved <= 2.0 * halfWidth + 4.0 * gamma(1) * (glm::length(p) + scale));
            }
        }
    }
}

TEST_CASE("offsetRayOrigin with a zero error bound still leaves the surface by an ulp", "[ray]") {
    for (double z : {1e-6, 1.0, 1e6, -1e6}) {
        Vec3 p(0.25, -0.5, z);
        Vec3 up = offsetRayOrigin(p, Vec3(0.0), Vec3(0, 0, 1), Vec3(0.3, 0.1, 1));
        Vec3 down = offsetRayOrigin(p, Vec3(0.0), Vec3(0, 0, 1), Vec3(0.3, 0.1, -1));
        CHECK(up.z == nextUp(z));
        CHECK(down.z == nextDown(z));
        CHECK(up.x == p.x);
        CHECK(up.y == p.y);
    }
}

TEST_CASE("offsetRayOrigin on an axis plane: the origin is strictly on the side of w", "[ray]") {
    // Points on the exact plane z = h, with the error bound a shape would report for them.
    Rng rng(12, 3);
    for (double scale : kScales) {
        for (double h : {0.0, 1e5, -1e5}) {
            for (int i = 0; i < 1000; ++i) {
                Vec3 p(scale * (rng.uniform() - 0.5), scale * (rng.uniform() - 0.5), h);
                Vec3 pError = gamma(4) * absVec(p);
                Vec3 w = randomUnit(rng);
                Vec3 o = offsetRayOrigin(p, pError, Vec3(0, 0, 1), w);
                if (w.z >= 0.0)
                    REQUIRE(o.z > h);
                else
                    REQUIRE(o.z < h);
                REQUIRE(o.x == p.x);
                REQUIRE(o.y == p.y);
            }
        }
    }
}

TEST_CASE("spawnRay leaves from the offset origin along w, unbounded", "[ray]") {
    Vec3 p(1, 2, 3), pError(1e-12), n(0, 1, 0), w(0.5, -1, 0);
    Ray r = spawnRay(p, pError, n, w);
    CHECK(r.o == offsetRayOrigin(p, pError, n, w));
    CHECK(r.o.y < p.y); // w points below the surface
    CHECK(r.d == w);
    CHECK(r.tMax == kInfinity);
}

TEST_CASE("spawnRayTo ends at the target, short by the shadow epsilon", "[ray]") {
    Rng rng(13, 3);
    for (double scale : kScales) {
        for (int i = 0; i < 500; ++i) {
            Vec3 p = scale * randomUnit(rng), n = randomUnit(rng);
            Vec3 q = p + scale * (0.1 + rng.uniform()) * randomUnit(rng);
            Vec3 pError = gamma(5) * absVec(p);
            Ray r = spawnRayTo(p, pError, n, q);
            REQUIRE(r.tMax == 1.0 - kShadowEpsilon);
            REQUIRE(r.o == offsetRayOrigin(p, pError, n, q - p));
            REQUIRE(glm::length(r.at(1.0) - q) <= 8.0 * gamma(1) * 3.0 * scale);
        }
    }
}

TEST_CASE("spawnRayBetween offsets both ends toward each other", "[ray]") {
    Rng rng(14, 3);
    for (double scale : kScales) {
        for (const Vec3& shift : kTranslations) {
            for (int i = 0; i < 1000; ++i) {
                Vec3 p0 = shift + scale * randomUnit(rng), n0 = randomUnit(rng);
                Vec3 p1 = shift + scale * randomUnit(rng), n1 = randomUnit(rng);
                Vec3 e0 = gamma(5) * absVec(p0), e1 = gamma(5) * absVec(p1);
                Ray r = spawnRayBetween(p0, e0, n0, p1, e1, n1);
                REQUIRE(r.tMax == 1.0 - kShadowEpsilon);
                REQUIRE(r.o == offsetRayOrigin(p0, e0, n0, p1 - p0));
                // The far end is p1 pushed off its surface toward the origin.
                Vec3 end = r.at(1.0);
                Vec3 q = offsetRayOrigin(p1, e1, n1, r.o - p1);
                double tol = 8.0 * gamma(1) * (glm::length(shift) + 3.0 * scale);
                REQUIRE(glm::length(end - q) <= tol);
                REQUIRE(sideDistance(q, p1, n1, r.o - p1) >=
                        glm::dot(absVec(n1), e1) * (1 - 1e-12));
            }
        }
    }
}
