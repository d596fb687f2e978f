// The judge's exact answers for lab 4 are checked against independent computations: brute-force
// quadrature over each light, and closed forms for simple configurations.
#include "labs/04_area_light/irradiance.h"
#include "labs/04_area_light/mistakes.h"
#include "mclab_catch.h"

using namespace mc;
using namespace mc::grade::lab4cases;

TEST_CASE("Lambert's formula agrees with quadrature over the light at every unoccluded case",
          "[lab4]") {
    for (const ProbeCase& c : allCases()) {
        if (!c.exactKnown || !c.blockers.empty()) continue;
        INFO(c.name);
        Vec3 exact = exactRadiance(c), quadrature = integrateOverLights(c);
        for (int k = 0; k < 3; ++k)
            CHECK(exact[k] == Approx(quadrature[k]).epsilon(2e-4).margin(1e-12));
    }
}

TEST_CASE("Every case's lights face the point, except the cases made to see none", "[lab4]") {
    for (const ProbeCase& c : allCases()) {
        INFO(c.name);
        bool dark = c.name.rfind("behind_", 0) == 0 || c.name == "umbra" ||
                    c.name == "in_light_plane" || c.name == "edge_on";
        CHECK((exactRadiance(c).x > 0.0) == !dark);
        // Each light on its own lights the point too (none is accidentally back-facing).
        if (dark || !c.blockers.empty()) continue;
        for (const LightSpec& l : c.lights) {
            ProbeCase one = c;
            one.lights = {l};
            CHECK(exactRadiance(one).x > 0.0);
        }
    }
}

TEST_CASE("A small far square light gives E = L·A·cos θ·cos θ′/r²", "[lab4]") {
    // A 1e-3 square 10 above x: the solid-angle approximation is exact to ~1e-8.
    LightSpec l{ShapeKind::Quad, {-5e-4, -5e-4, 10}, {0, 1e-3, 0}, {1e-3, 0, 0}, 0, {1, 1, 1}};
    std::vector<Vec3> poly = lightPolygon(l);
    double e = polygonIrradiance(poly, Vec3(0), Vec3(0, 0, 1));
    CHECK(e == Approx(1e-6 / 100.0).epsilon(1e-6));
}

TEST_CASE("An infinite-looking light over the hemisphere gives E = π", "[lab4]") {
    LightSpec l{ShapeKind::Quad, {-1e4, -1e4, 1}, {0, 2e4, 0}, {2e4, 0, 0}, 0, {1, 1, 1}};
    CHECK(polygonIrradiance(lightPolygon(l), Vec3(0), Vec3(0, 0, 1)) == Approx(kPi).epsilon(1e-3));
}

TEST_CASE("A disc light on axis gives E = π sin²θmax", "[lab4]") {
    LightSpec l{ShapeKind::Disc, {0, 0, 2}, {0, 0, -1}, {}, 0.5, {1, 1, 1}};
    double sin2 = 0.25 / (0.25 + 4.0);
    CHECK(polygonIrradiance(lightPolygon(l), Vec3(0), Vec3(0, 0, 1)) ==
          Approx(kPi * sin2).epsilon(1e-9));
}

TEST_CASE("A light behind x's horizon gives nothing; half below it gives about half", "[lab4]") {
    LightSpec l{ShapeKind::Quad, {-0.5, -0.5, 1}, {0, 1, 0}, {1, 0, 0}, 0, {1, 1, 1}};
    std::vector<Vec3> poly = lightPolygon(l);
    CHECK(polygonIrradiance(poly, Vec3(0), Vec3(0, 0, -1)) == 0.0);
    // Tangent plane x = 0 cuts the light in half; by symmetry each half gives the same.
    double half = polygonIrradiance(poly, Vec3(0), Vec3(1, 0, 0));
    double otherHalf = polygonIrradiance(poly, Vec3(0), Vec3(-1, 0, 0));
    CHECK(half > 0.0);
    CHECK(half == Approx(otherHalf).epsilon(1e-12));
}

TEST_CASE("Occluders: an umbra is 0, a penumbra lies strictly between 0 and the full light",
          "[lab4]") {
    const ProbeCase& umbra = allCases()[std::size_t(caseIndex("umbra"))];
    CHECK(exactRadiance(umbra).x == 0.0);
    const ProbeCase& penumbra = allCases()[std::size_t(caseIndex("penumbra"))];
    ProbeCase open = penumbra;
    open.blockers.clear();
    double full = exactRadiance(open).x, partial = exactRadiance(penumbra).x;
    CHECK(partial > 0.05 * full);
    CHECK(partial < 0.95 * full);
    // The blocker hides the light's part x > -0.05: by quadrature over the visible strip only.
    ProbeCase strip = open;
    LightSpec& l = strip.lights[0];
    // The light spans x in [-0.5, 0.5] (edge c along +x); the visible strip is [-0.5, -0.05].
    l.c = Vec3(0.45, 0, 0);
    CHECK(partial == Approx(integrateOverLights(strip).x).epsilon(1e-6));
    // A blocker behind the light hides nothing.
    const ProbeCase& ceiling = allCases()[std::size_t(caseIndex("light_under_ceiling"))];
    ProbeCase noCeiling = ceiling;
    noCeiling.blockers.clear();
    CHECK(exactRadiance(ceiling).x == exactRadiance(noCeiling).x);
}

TEST_CASE("The exact jittered variance falls with stratification and matches k = 1's by n",
          "[lab4]") {
    const ProbeCase& c = allCases()[std::size_t(caseIndex("quad_overhead"))];
    double v1 = jitteredVariance(c, 1, 0), v4 = jitteredVariance(c, 4, 0);
    CHECK(v1 > 0.0);
    // Jittered sampling of a smooth integrand beats 16 independent samples (v1 / 16) clearly.
    CHECK(v4 < 0.5 * v1 / 16.0);
}
