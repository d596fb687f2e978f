// Lab 5's exact answers against independent computations: brute-force quadrature over the
// sphere's surface, the closed form, and the variance ordering the variance test relies on.
#include "core/quadrature.h"
#include "exact.h"
#include "mc/frame.h"
#include "mc/rng.h"
#include "mclab_catch.h"

#include <cmath>

using namespace mc;
using namespace mc::grade;
using namespace mc::grade::lab5cases;

namespace {

// ∫ over the sphere's front half of max(0, cos θ)·cos θ′/r² dA, by 2D quadrature over the
// sphere's polar angles about +z: independent of the cone parameterisation.
double irradianceBySurface(const Vec3& x, const Vec3& n, const Vec3& c, double R) {
    auto inner = [&](double theta) {
        return integrate1D(
            [&](double phi) {
                const Vec3 ny(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                              std::cos(theta));
                const Vec3 d = c + R * ny - x;
                const double r2 = glm::dot(d, d), r = std::sqrt(r2);
                const double cosT = glm::dot(n, d) / r, cosL = -glm::dot(ny, d) / r;
                if (cosT <= 0 || cosL <= 0) return 0.0;
                return cosT * cosL / r2 * R * R * std::sin(theta);
            },
            0.0, kTwoPi, 64);
    };
    return integrate1D(inner, 0.0, kPi, 64);
}

const ProbeCase& named(const std::string& name) {
    return allCases()[std::size_t(caseIndex(name))];
}

} // namespace

TEST_CASE("cone quadrature equals the closed form wholly above the horizon", "[lab5]") {
    for (const char* name : {"overhead", "offset_tilted", "large_near", "small_far", "tiny_1e-6"}) {
        const ProbeCase& c = named(name);
        const SphereLightSpec& l = c.lights[0];
        REQUIRE(whollyAbove(c.x, c.n, l.centre, l.radius));
        const double closed = closedFormIrradiance(c.x, c.n, l.centre, l.radius);
        CHECK(coneIrradiance(c.x, c.n, l.centre, l.radius) == Approx(closed).epsilon(1e-9));
    }
}

TEST_CASE("cone quadrature equals surface quadrature where the horizon cuts the sphere", "[lab5]") {
    for (const char* name : {"below_horizon", "mostly_below", "on_horizon", "offset_tilted"}) {
        const ProbeCase& c = named(name);
        const SphereLightSpec& l = c.lights[0];
        const double cone = coneIrradiance(c.x, c.n, l.centre, l.radius);
        // The surface integrand has a kink along the horizon: 64 × 64 panels give ~1e-5.
        CHECK(cone == Approx(irradianceBySurface(c.x, c.n, l.centre, l.radius)).epsilon(1e-4));
        CHECK(cone > 0.0);
    }
}

TEST_CASE("grid cases partly below the horizon are between 0 and the closed form", "[lab5]") {
    for (const ProbeCase& c : allCases()) {
        if (c.name.rfind("grid_", 0) != 0) continue;
        const SphereLightSpec& l = c.lights[0];
        const double e = coneIrradiance(c.x, c.n, l.centre, l.radius);
        const double s = l.radius / glm::length(l.centre - c.x);
        INFO(c.name);
        CHECK(std::isfinite(e));
        CHECK(e > 0.0);
        CHECK(e <= kPi * s * s * (1 + 1e-9));
    }
}

TEST_CASE("exact cos θmax in long double agrees with the textbook form at ordinary sizes",
          "[lab5]") {
    for (double s : {0.001, 0.1, 0.5, 0.9}) {
        const double ref = std::sqrt(1.0 - s * s);
        CHECK(double(exactCosThetaMax(s * 3.0, 3.0)) == Approx(ref).epsilon(1e-12));
    }
    // Tiny: 1 − cos θmax = s²/2 + s⁴/8 + ...
    const long double c = exactCosThetaMax(1e-6, 1.0);
    // long double keeps 1 − c to 2^-64 absolute: 1e-7 relative here, ample for the judge.
    CHECK(double((1.0L - c) / 5e-13L) == Approx(1.0).epsilon(1e-6));
}

TEST_CASE("exact sample variances: ordered naive > area > cone, and match sampling", "[lab5]") {
    // A large sphere close by reverses naive and area: 1/r² makes area sampling's variance
    // 35x the naive one's at large_near (R/d = 0.82), so the variance test uses the others.
    const SampleVariances large = sampleVariances(named("large_near"), 0);
    CHECK(large.area > 10 * large.naive);
    CHECK(large.naive > 10 * large.cone);
    for (const char* name : {"overhead", "offset_tilted"}) {
        const ProbeCase& c = named(name);
        const SampleVariances v = sampleVariances(c, 0);
        INFO(name << ": naive " << v.naive << ", area " << v.area << ", cone " << v.cone);
        CHECK(v.naive > 1.25 * v.area);
        CHECK(v.area > 1.25 * v.cone);
        CHECK(v.cone > 0.0);

        // Monte Carlo check of the area variance with points uniform on the sphere.
        const SphereLightSpec& l = c.lights[0];
        const double k = c.albedo.x * kInvPi * l.radiance.x;
        Rng rng(5, 1);
        double sum = 0, sum2 = 0;
        const int n = 400000;
        for (int i = 0; i < n; ++i) {
            const double z = 1 - 2 * rng.uniform(), phi = kTwoPi * rng.uniform();
            const double st = std::sqrt(std::fmax(0.0, 1 - z * z));
            const Vec3 ny(st * std::cos(phi), st * std::sin(phi), z);
            const Vec3 d = l.centre + l.radius * ny - c.x;
            const double r2 = glm::dot(d, d);
            const double cosT = glm::dot(c.n, d), cosL = -glm::dot(ny, d);
            double f = 0;
            if (cosT > 0 && cosL > 0) f = k * cosT * cosL / (r2 * r2) * 4 * kPi * sqr(l.radius);
            sum += f;
            sum2 += f * f;
        }
        const double mean = sum / n, var = sum2 / n - mean * mean;
        CHECK(mean == Approx(exactRadiance(c).x).epsilon(0.01));
        CHECK(var == Approx(v.area).epsilon(0.05));
    }
}

TEST_CASE("the area-without-solid-angle prediction matches its integrand", "[lab5]") {
    const ProbeCase& c = named("offset_tilted");
    const SphereLightSpec& l = c.lights[0];
    // Same integral over the surface with cos θ′/r² replaced by 1.
    auto inner = [&](double theta) {
        return integrate1D(
            [&](double phi) {
                const Vec3 ny(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                              std::cos(theta));
                const Vec3 d = l.centre + l.radius * ny - c.x;
                const double r = glm::length(d);
                if (glm::dot(c.n, d) <= 0 || glm::dot(ny, d) >= 0) return 0.0;
                return glm::dot(c.n, d) / r * sqr(l.radius) * std::sin(theta);
            },
            0.0, kTwoPi, 64);
    };
    const double e = integrate1D(inner, 0.0, kPi, 64);
    CHECK(areaWithoutSolidAngle(c).x ==
          Approx(c.albedo.x * kInvPi * l.radiance.x * e).epsilon(1e-3));
}
