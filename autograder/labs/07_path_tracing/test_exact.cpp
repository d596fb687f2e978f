// Lab 7's exact answers and ranges against independent computations: the furnace's sum, the
// direct light of each planar light by brute-force quadrature over its surface (independent of
// Lambert's formula), and the ranges every conforming estimator must keep.
#include "core/quadrature.h"
#include "labs/07_path_tracing/exact.h"
#include "mclab_catch.h"

#include <algorithm>
#include <cmath>
#include <functional>

using namespace mc;
using namespace mc::grade;
using namespace mc::grade::lab7;

namespace {

// Lₑ·∫ f(ωi)·cos θ·cos θ′/r² dA over a parallelogram light (corner c, edges e1, e2), front side
// only, by 2D Gauss-Legendre quadrature in the edge coordinates, `pieces` per edge.
Vec3 directByArea(const Vec3& x, const Vec3& n, const Vec3& c, const Vec3& e1, const Vec3& e2,
                  const Vec3& radiance, const std::function<Vec3(const Vec3&)>& f,
                  int pieces = 32) {
    const Vec3 cross = glm::cross(e1, e2);
    const double area = glm::length(cross);
    const Vec3 nl = cross / area;
    Vec3 sum(0.0);
    for (int k = 0; k < 3; ++k)
        sum[k] = integrate1D(
            [&](double s) {
                return integrate1D(
                    [&](double t) {
                        const Vec3 d = c + s * e1 + t * e2 - x;
                        const double r2 = glm::dot(d, d), r = std::sqrt(r2);
                        const double cosI = glm::dot(n, d) / r, cosL = -glm::dot(nl, d) / r;
                        return cosI > 0.0 && cosL > 0.0 ? f(d / r)[k] * cosI * cosL / r2 * area
                                                        : 0.0;
                    },
                    0.0, 1.0, pieces);
            },
            0.0, 1.0, pieces);
    return radiance * sum;
}

std::function<Vec3(const Vec3&)> lambert(const Vec3& albedo) {
    return [albedo](const Vec3&) { return albedo * kInvPi; };
}

PathCase directCase(SceneKind kind) {
    for (const PathCase& c : directCases())
        if (c.scene == kind) return c;
    FAIL("no direct case of that kind");
    return {};
}

} // namespace

TEST_CASE("lab 7 furnace: the truncated sum of the albedo's powers", "[lab7]") {
    PathCase c{"", SceneKind::Furnace, 0.5, 0, false};
    CHECK(exactFurnace(c).x == kFurnaceRadiance.x);
    c.maxDepth = 3;
    CHECK(exactFurnace(c).y == Approx(kFurnaceRadiance.y * 1.875).epsilon(1e-15));
    c.albedo = 1.0;
    c.maxDepth = 8;
    CHECK(exactFurnace(c).z == Approx(9.0 * kFurnaceRadiance.z).epsilon(1e-15));
}

TEST_CASE("lab 7 direct light: Lambert's formula against quadrature over the light", "[lab7]") {
    // The quad light of the floor cases, and the same light over the floor seen from its back.
    for (SceneKind kind : {SceneKind::QuadLight, SceneKind::BackFloor}) {
        const PathCase c = directCase(kind);
        const Scene scene = buildScene(c);
        const Quad& q = scene.quads[scene.lights.front().shapeIndex];
        const Vec3 want =
            directByArea(kFloorPoint, kFloorNormal, q.corner, q.edge1, q.edge2,
                         scene.lights.front().radiance, lambert(floorMaterial(c).diffuse));
        const Vec3 got = exactDirect(c);
        for (int k = 0; k < 3; ++k)
            CHECK(got[k] == Approx(want[k]).epsilon(1e-10));
    }
    // The triangle light, by its own map: p0 + s·e1 + t·e2 with t ≤ 1 − s.
    const PathCase c = directCase(SceneKind::TriangleLight);
    const Scene scene = buildScene(c);
    const Triangle& t = scene.triangles[scene.lights.front().shapeIndex];
    const Vec3 e1 = t.p1 - t.p0, e2 = t.p2 - t.p0, cross = glm::cross(e1, e2);
    const double twiceArea = glm::length(cross);
    const Vec3 nl = cross / twiceArea;
    const double e = integrate1D(
        [&](double s) {
            return integrate1D(
                [&](double u) {
                    const double tt = u * (1.0 - s); // t in [0, 1 − s]
                    const Vec3 d = t.p0 + s * e1 + tt * e2 - kFloorPoint;
                    const double r2 = glm::dot(d, d), r = std::sqrt(r2);
                    const double cosI = glm::dot(kFloorNormal, d) / r, cosL = -glm::dot(nl, d) / r;
                    return cosI > 0.0 && cosL > 0.0 ? cosI * cosL / r2 * twiceArea * (1.0 - s)
                                                    : 0.0;
                },
                0.0, 1.0, 32);
        },
        0.0, 1.0, 32);
    const Vec3 want = scene.lights.front().radiance * floorMaterial(c).diffuse * (e * kInvPi);
    const Vec3 got = exactDirect(c);
    for (int k = 0; k < 3; ++k)
        CHECK(got[k] == Approx(want[k]).epsilon(1e-10));
}

TEST_CASE("lab 7 glossy floor: the quadrature against a finer one written apart", "[lab7]") {
    // The normalized Phong BRDF written out here, integrated with 2.5 times the nodes per edge.
    const PathCase c = directCase(SceneKind::GlossyQuad);
    const Scene scene = buildScene(c);
    const Quad& q = scene.quads[scene.lights.front().shapeIndex];
    const Material m = floorMaterial(c);
    Rng unused;
    const Vec3 wo = -cameraRay(c, unused).d;
    const Vec3 mirror = 2.0 * wo.y * kFloorNormal - wo;
    const auto phong = [&](const Vec3& wi) {
        const double cosAlpha = std::max(0.0, glm::dot(wi, mirror));
        return m.diffuse * kInvPi +
               m.specular * ((m.exponent + 2.0) / (2.0 * kPi) * std::pow(cosAlpha, m.exponent));
    };
    const Vec3 want = directByArea(kFloorPoint, kFloorNormal, q.corner, q.edge1, q.edge2,
                                   scene.lights.front().radiance, phong, 60);
    const Vec3 got = exactDirect(c);
    for (int k = 0; k < 3; ++k)
        CHECK(got[k] == Approx(want[k]).epsilon(1e-9));
    // The lobe matters here: it brings more than twice the diffuse part's light.
    const Vec3 diffuse = directByArea(kFloorPoint, kFloorNormal, q.corner, q.edge1, q.edge2,
                                      scene.lights.front().radiance, lambert(m.diffuse));
    for (int k = 0; k < 3; ++k)
        CHECK(got[k] > 2.0 * diffuse[k]);
}

TEST_CASE("lab 7 ranges: finite and above every case's exact mean", "[lab7]") {
    // A conforming estimator's values lie in [0, range], so its mean does too.
    for (Strategy s : {Strategy::Bsdf, Strategy::Nee, Strategy::Mis}) {
        for (const PathCase& c : directCases()) {
            const Vec3 range = estimateRange(c, s), exact = exactDirect(c);
            for (int k = 0; k < 3; ++k) {
                CHECK(std::isfinite(range[k]));
                CHECK(range[k] >= exact[k]);
            }
        }
        for (const PathCase& c : furnaceCases()) {
            const Vec3 range = estimateRange(c, s), exact = exactFurnace(c);
            const bool unbounded = s == Strategy::Nee && c.maxDepth > 1;
            for (int k = 0; k < 3; ++k) {
                CHECK(std::isfinite(range[k]) == !unbounded);
                CHECK(range[k] >= exact[k]);
            }
        }
    }
    for (const LightProbe& p : lightProbes())
        CHECK(lightSampleRange(p) >= exactLightMean(p));
}
