// Lab 7's exact answers and ranges against independent computations: the furnace's sum, the
// direct light of each planar light by brute-force quadrature over its surface (independent of
// Lambert's formula), and the ranges every conforming estimator must keep.
#include "core/quadrature.h"
#include "labs/07_path_tracing/exact.h"
#include "labs/07_path_tracing/mistake_means.h"
#include "mc/scene_file.h"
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

namespace {

// The furnace's face that direction d from x (inside the cube) leaves through: the point y,
// the face's inward normal.
void exitFace(const Vec3& x, const Vec3& d, Vec3& y, Vec3& normal) {
    double t = kInfinity;
    int axis = 0;
    for (int k = 0; k < 3; ++k) {
        if (d[k] == 0.0) continue;
        const double tk = ((d[k] > 0.0 ? kFurnaceHalfSide : -kFurnaceHalfSide) - x[k]) / d[k];
        if (tk < t) t = tk, axis = k;
    }
    y = x + t * d;
    normal = Vec3(0.0);
    normal[axis] = d[axis] > 0.0 ? -1.0 : 1.0;
}

// ∫ g(ω) cos θ/π dω over x's hemisphere by the midpoint rule in (sin²θ, φ), in which the
// cosine-weighted measure is uniform: written apart from exact.cpp's quadrature over the faces.
double cosineHemisphere(const Vec3& n, int steps, const std::function<double(const Vec3&)>& g) {
    const Frame frame(n);
    double sum = 0.0;
    for (int i = 0; i < steps; ++i)
        for (int j = 0; j < 2 * steps; ++j) {
            const double u = (i + 0.5) / steps, phi = kTwoPi * (j + 0.5) / (2 * steps);
            const double sinT = std::sqrt(u), cosT = std::sqrt(1.0 - u);
            sum += g(frame.toWorld({sinT * std::cos(phi), sinT * std::sin(phi), cosT}));
        }
    return sum / (2.0 * steps * steps);
}

} // namespace

TEST_CASE("lab 7 light parametrizations: each light's own density integrates to 1", "[lab7]") {
    // p_ω integrated over the directions toward the light is the probability of hitting it: 1.
    for (const PathCase& c : directCases()) {
        const Scene scene = buildScene(c);
        for (const Light& light : scene.lights) {
            const Vec3 total = integrateOverLight(
                scene, light, kFloorPoint, [](const Vec3&, double pdf) { return Vec3(pdf); });
            if (!seesFront(scene, light, kFloorPoint)) {
                CHECK(total.x == 0.0);
                continue;
            }
            CHECK(total.x == Approx(1.0).epsilon(1e-10));
        }
    }
}

TEST_CASE("lab 7 MIS means: each heuristic's two sides sum to the exact direct light", "[lab7]") {
    // w_light + w_bsdf = 1 for the power and the balance heuristic, one light chosen by power or
    // every light sampled: the weighted integrals over each light's own parametrization must
    // give Lambert's formula (or exactDirect's quadrature over the glossy floor's quad).
    using W = Weight;
    for (const PathCase& c : directCases()) {
        const Vec3 exact = exactDirect(c);
        for (const bool every : {false, true})
            for (const W w : {W::Power, W::Balance}) {
                const Vec3 got = misDirect(c, {w, w, every});
                for (int k = 0; k < 3; ++k)
                    CHECK(got[k] == Approx(exact[k]).epsilon(1e-8));
            }
        const Vec3 twice = misDirect(c, {W::One, W::One, false}),
                   halves = misDirect(c, {W::Half, W::Half, true});
        for (int k = 0; k < 3; ++k) {
            CHECK(twice[k] == Approx(2.0 * exact[k]).epsilon(1e-8));
            CHECK(halves[k] == Approx(exact[k]).epsilon(1e-8));
        }
    }
}

TEST_CASE("lab 7 MIS means: the light side's power-heuristic weight over the quad, written apart",
          "[lab7]") {
    // The BSDF side unweighted adds ∫ w_light·f·Lₑ·cos θ dω to the exact value: here by area
    // quadrature over the quad with the contract's densities written out (the light chosen by
    // power: one light, pmf 1; p_light = r²/(A cos θ′), p_bsdf = cos θ/π on the diffuse floor).
    const PathCase c = directCase(SceneKind::QuadLight);
    const Scene scene = buildScene(c);
    const Quad& q = scene.quads[scene.lights.front().shapeIndex];
    const double area = q.area();
    const Vec3 nl = q.normal();
    const double weighted = integrate1D(
        [&](double s) {
            return integrate1D(
                [&](double t) {
                    const Vec3 d = q.pointAt(s, t) - kFloorPoint;
                    const double r2 = glm::dot(d, d), r = std::sqrt(r2);
                    const double cosI = glm::dot(kFloorNormal, d) / r, cosL = -glm::dot(nl, d) / r;
                    if (!(cosI > 0.0) || !(cosL > 0.0)) return 0.0;
                    const double pL = r2 / (area * cosL), pB = cosI / kPi;
                    return pL * pL / (pL * pL + pB * pB) * cosI * cosL / r2 * area;
                },
                0.0, 1.0, 40);
        },
        0.0, 1.0, 40);
    const Vec3 want = exactDirect(c) +
                      scene.lights.front().radiance * floorMaterial(c).diffuse * (weighted / kPi);
    const Vec3 got = misDirect(c, {Weight::Power, Weight::One, false});
    for (int k = 0; k < 3; ++k)
        CHECK(got[k] == Approx(want[k]).epsilon(1e-9));
}

TEST_CASE("lab 7 furnace weights: against a quadrature over the hemisphere written apart",
          "[lab7]") {
    // x at a face's centre, off centre, near an edge and near a corner (face z = −1, normal +z).
    const Vec3 n{0.0, 0.0, 1.0};
    const double area = 4.0 * 1.02 * 1.02;
    for (const Vec3& x : {Vec3(0.0, 0.0, -1.0), Vec3(0.3, -0.5, -1.0), Vec3(0.95, 0.1, -1.0),
                          Vec3(-0.9, 0.9, -1.0)})
        for (const bool every : {false, true})
            for (const Weight w : {Weight::Power, Weight::Balance}) {
                const auto [light, bsdf] = furnaceWeights(x, n, {w, w, every});
                CHECK(light + bsdf == Approx(1.0).epsilon(1e-12));
                const double want = cosineHemisphere(n, 600, [&](const Vec3& d) {
                    Vec3 y, ny;
                    exitFace(x, d, y, ny);
                    const Vec3 toY = y - x;
                    const double r2 = glm::dot(toY, toY);
                    const double cosL = -glm::dot(ny, toY) / std::sqrt(r2);
                    const double pL = (every ? 1.0 : 1.0 / 6.0) * r2 / (area * cosL),
                                 pB = glm::dot(n, d) / kPi;
                    return misWeight(w, pL, pB);
                });
                CHECK(light == Approx(want).margin(2e-3));
            }
    // A face of the cube's other five gives the same weights at the corresponding point.
    const auto a = furnaceWeights({0.95, 0.1, -1.0}, n, {});
    const auto b = furnaceWeights({1.0, 0.95, 0.1}, {-1.0, 0.0, 0.0}, {});
    CHECK(a.first == Approx(b.first).epsilon(1e-12));
}

TEST_CASE("lab 7 furnace chain: mass kept, its camera law, its stationary law, its resolution",
          "[lab7]") {
    PathCase c = furnaceCases()[2];
    const auto one = [](const Vec3&, const Vec3&) { return 1.0; };
    // A smooth function of the point, different on every face.
    const auto g = [](const Vec3& x, const Vec3&) { return x.x * x.x + 0.3 * x.y + 0.1 * x.z; };
    for (const bool central : {false, true}) {
        c.central = central;
        for (double m : furnaceVertexMeans(c, 6, one))
            CHECK(m == Approx(1.0).epsilon(1e-12));
        // Vertex 11: the chain has forgotten where it began; the uniform law by area (the
        // bounce's kernel is symmetric) gives (2·1 + 4·1/3)/6 for x², 0 for the rest.
        CHECK(furnaceVertexMeans(c, 12, g).back() == Approx(5.0 / 9.0).epsilon(1e-3));
        // 4 × 4 cells a face against 8 × 8: within 3e-3 of g's spread (about 1.5) at every
        // vertex.
        const std::vector<double> coarse = furnaceVertexMeans(c, 6, g, 4),
                                  fine = furnaceVertexMeans(c, 6, g, 8);
        for (std::size_t j = 0; j < coarse.size(); ++j)
            CHECK(coarse[j] == Approx(fine[j]).margin(3e-3));
    }
    // Vertex 0 of the central case: uniform on the central halves of the faces.
    c.central = true;
    CHECK(furnaceVertexMeans(c, 1, g).front() ==
          Approx((2.0 * 1.0 + 4.0 * (1.0 / 12.0)) / 6.0).epsilon(1e-12));
    // Vertex 0 of the others: the camera's directions uniform on the sphere from its origin.
    c.central = false;
    const Vec3 origin{0.1, -0.2, 0.15};
    double sum = 0.0;
    const int steps = 800;
    for (int i = 0; i < steps; ++i)
        for (int j = 0; j < 2 * steps; ++j) {
            const double z = 1.0 - 2.0 * (i + 0.5) / steps, phi = kTwoPi * (j + 0.5) / (2 * steps);
            const double r = std::sqrt(1.0 - z * z);
            Vec3 y, ny;
            exitFace(origin, {r * std::cos(phi), r * std::sin(phi), z}, y, ny);
            sum += g(y, ny);
        }
    CHECK(furnaceVertexMeans(c, 1, g).front() == Approx(sum / (2.0 * steps * steps)).epsilon(1e-4));
}

TEST_CASE("lab 7 furnace means: weights that sum to 1 and roulette that divides are exact",
          "[lab7]") {
    using W = Weight;
    for (const PathCase& c : furnaceCases()) {
        const Vec3 exact = exactFurnace(c);
        for (const bool every : {false, true})
            for (const W w : {W::Power, W::Balance}) {
                CHECK(misFurnace(c, {w, w, every}).x == Approx(exact.x).epsilon(1e-12));
                // Roulette that never starts loses nothing.
                CHECK(rouletteUndividedFurnace(c, Strategy::Mis, c.maxDepth, {w, w, every}).x ==
                      Approx(exact.x).epsilon(1e-12));
            }
        for (const Strategy s : {Strategy::Bsdf, Strategy::Nee})
            CHECK(rouletteUndividedFurnace(c, s, c.maxDepth, {}).x ==
                  Approx(exact.x).epsilon(1e-15));
        // q = min(1, a^k) = 1 in the white furnace: nothing is lost there either.
        if (c.albedo == 1.0)
            CHECK(rouletteUndividedFurnace(c, Strategy::Bsdf, 0, {}).x ==
                  Approx(exact.x).epsilon(1e-15));
    }
}

TEST_CASE("lab 7 roulette without 1/q: the furnace sums by hand", "[lab7]") {
    // a = 0.9, maxDepth 6, from vertex 3: Σ_{k≤3} a^k, then a^k times the survivals a^4, a^5, …
    // a^k: 1 + .9 + .81 + .729 + .9^4·.9^4 + .9^5·.9^(4+5) + .9^6·.9^(4+5+6).
    const PathCase c = furnaceCases()[4];
    REQUIRE(c.albedo == 0.9);
    REQUIRE(c.maxDepth == 6);
    const double a = 0.9;
    const double bsdf =
        1.0 + a + a * a + std::pow(a, 3) + std::pow(a, 8) + std::pow(a, 14) + std::pow(a, 21);
    CHECK(rouletteUndividedFurnace(c, Strategy::Bsdf, 3, {}).x ==
          Approx(bsdf * kFurnaceRadiance.x).epsilon(1e-14));
    // NEE: Lₑ + a^{j+1}·S_j for j < 6, the light sample at x_j needing only to reach it.
    const double nee = 1.0 + a + a * a + std::pow(a, 3) + std::pow(a, 4) +
                       std::pow(a, 5) * std::pow(a, 4) + std::pow(a, 6) * std::pow(a, 9);
    CHECK(rouletteUndividedFurnace(c, Strategy::Nee, 3, {}).x ==
          Approx(nee * kFurnaceRadiance.x).epsilon(1e-14));
    // MIS: between the two, closer to BSDF sampling's where the light side's share is small.
    const double mis = rouletteUndividedFurnace(c, Strategy::Mis, 3, {}).x;
    CHECK(mis > bsdf * kFurnaceRadiance.x);
    CHECK(mis < nee * kFurnaceRadiance.x);
}

TEST_CASE("lab 7 furnace means: the chain's resolution", "[lab7]") {
    // The catalogued mistakes' furnace means at 4 × 4 cells a face (the judge's) against 8 × 8:
    // within 5e-4. The discretization converges at first order in the cell size (4, 8 and 12
    // cells: differences 4.5e-3 and 1.6e-3 in the white furnace's 14.29, a ratio of 3), so 4 × 4's
    // own error is about twice that difference, under the 2e-3 the judge allows its predictions
    // besides 6 standard errors.
    using W = Weight;
    const std::vector<MisRule> rules{{W::Power, W::One, false},
                                     {W::Balance, W::One, true},
                                     {W::Balance, W::Power, false},
                                     {W::Power, W::Balance, true}};
    for (const PathCase& c : furnaceCases()) {
        for (const MisRule& rule : rules)
            CHECK(misFurnace(c, rule).x == Approx(misFurnace(c, rule, 8).x).epsilon(5e-4));
        CHECK(rouletteUndividedFurnace(c, Strategy::Mis, 3, {}).x ==
              Approx(rouletteUndividedFurnace(c, Strategy::Mis, 3, {}, 8).x).epsilon(5e-4));
    }
}

TEST_CASE("lab 7 Veach's plates: what naming constant MIS weights relies on", "[lab7]") {
    // The efficiency test names constant weights 1/2 when MIS's values follow the law of
    // ½·(NEE + BSDF sampling) on each plate: true at maxDepth 1 of a camera hit that emits
    // nothing, where each call is one light sample and one BSDF sample.
    const Scene scene = loadScene(std::string(MCLAB_SOURCE_DIR) + "/scenes/lab7_veach.json");
    CHECK(scene.render.maxDepth == 1);
    std::size_t plates = 0;
    for (const Primitive& p : scene.primitives) {
        if (p.material == kNone || scene.materials[std::size_t(p.material)].name.rfind("plate_", 0))
            continue;
        ++plates;
        CHECK(p.light == kNone);
    }
    CHECK(plates == kVeachPlates);
}
