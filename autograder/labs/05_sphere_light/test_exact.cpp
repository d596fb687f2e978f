// Lab 5's exact answers against independent computations: brute-force quadrature over the
// sphere's surface, the closed form, and the variance ordering the variance test relies on.
#include "core/quadrature.h"
#include "exact.h"
#include "mc/frame.h"
#include "mc/hemisphere.h"
#include "mc/rng.h"
#include "mclab_catch.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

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

// ---------------------------------------------------------------------------------------------
// The naive estimator's mean test (exact law of one sample, Chernoff bound)

namespace {

// The naive estimator by its definition, independent of the tracer: `samples` directions
// uniform over x's hemisphere, each counting 2·ρ·Lₑ·(n·ω) in `channel` for the nearest sphere
// the ray meets (analytic intersection), times `scale` (1 for the correct estimator). The mean
// of `reps` estimates.
double simulatedNaiveMean(const ProbeCase& c, int samples, int reps, Rng& rng, double scale,
                          int channel = 0) {
    const Frame frame(c.n);
    double sum = 0.0;
    for (long i = 0; i < long(samples) * reps; ++i) {
        const double u1 = rng.uniform(), u2 = rng.uniform();
        const Vec3 dir = frame.toWorld(squareToUniformHemisphere({u1, u2}));
        double nearest = HUGE_VAL, weight = 0.0;
        for (const SphereLightSpec& l : c.lights) {
            const Vec3 v = l.centre - c.x;
            const double b = glm::dot(dir, v), disc = b * b - (glm::dot(v, v) - sqr(l.radius));
            if (b > 0.0 && disc >= 0.0 && b - std::sqrt(disc) < nearest) {
                nearest = b - std::sqrt(disc);
                weight = 2.0 * c.albedo[channel] * l.radiance[channel] * scale;
            }
        }
        sum += weight * glm::dot(dir, c.n);
    }
    return sum / (double(samples) * reps);
}

double naiveMean(const ProbeCase& c, int channel = 0) {
    const double h = 1e-6 / naiveMaxWeight(c, channel);
    return (naiveMgfMinusOne(c, channel, h) - naiveMgfMinusOne(c, channel, -h)) / (2 * h);
}

} // namespace

TEST_CASE("the naive law's moment generating function has the exact mean and hit probability") {
    for (const char* name :
         {"overhead", "offset_tilted", "grid_2_3", "grid_3_2", "below_horizon", "on_horizon"}) {
        const ProbeCase& c = named(name);
        INFO(name);
        REQUIRE(naiveLawKnown(c));
        const double mean = exactRadiance(c)[0];
        CHECK(naiveMean(c) == Approx(mean).epsilon(1e-4));
        // e^{sW} − 1 → −1 where the light is hit as s → −∞: the hit probability, (1 − cos θmax)
        // for a light wholly above the horizon.
        const SphereLightSpec& l = c.lights[0];
        if (whollyAbove(c.x, c.n, l.centre, l.radius))
            CHECK(-naiveMgfMinusOne(c, 0, -1e9) ==
                  Approx(1.0 - double(exactCosThetaMax(l.radius, glm::length(l.centre - c.x))))
                      .epsilon(1e-9));
    }
    CHECK_FALSE(naiveLawKnown(named("umbra")));
}

TEST_CASE("the naive law of two lights whose cones are disjoint is the sum of each one's") {
    const ProbeCase& c = named("two_lights");
    REQUIRE(naiveLawKnown(c));
    for (int channel = 0; channel < 3; ++channel) {
        INFO("channel " << channel);
        CHECK(naiveMean(c, channel) == Approx(exactRadiance(c)[channel]).epsilon(1e-4));
    }
    // The hit probability is the sum of the two cones' solid angles over 2π (both lie wholly
    // above the horizon).
    double hit = 0.0;
    for (const SphereLightSpec& l : c.lights)
        hit += 1.0 - double(exactCosThetaMax(l.radius, glm::length(l.centre - c.x)));
    CHECK(-naiveMgfMinusOne(c, 0, -1e9) == Approx(hit).epsilon(1e-9));
    CHECK(naiveMaxWeight(c, 2) == Approx(2.0 * c.albedo[2] * 9.0));

    // Cones that overlap (one light behind the other, as seen from x): a direction may meet
    // both, the sum would count it twice, so the law is not taken as known.
    ProbeCase overlapping = c;
    overlapping.lights[1].centre = c.x + 2.0 * (c.lights[0].centre - c.x);
    CHECK_FALSE(naiveLawKnown(overlapping));
}

TEST_CASE(
    "the naive mean test rejects a biased estimator, at the light that broke the t-test too") {
    // grid_2_3 (R/d = 0.1, mostly below the horizon): about 64 hits in 40000 samples, of widely
    // varying weight, so only a large bias shows (a mean 1/4 of the exact one).
    const ProbeCase& c = named("grid_2_3");
    Rng rng(7139, 1);
    int rejected = 0;
    for (int run = 0; run < 20; ++run) {
        const double low = simulatedNaiveMean(c, 4, 10000, rng, 0.25);
        rejected += naiveMeanTest(c, 0, low, 10000, 4).p < 1e-3;
    }
    CHECK(rejected >= 15);
    // Estimates that are all 0 (the light never hit) are rejected outright.
    CHECK(naiveMeanTest(c, 0, 0.0, 10000, 4).p < 1e-12);
    // At a light hit often (overhead, R/d = 0.25: about 1280 hits), a 25% bias is plain.
    const ProbeCase& o = named("overhead");
    CHECK(naiveMeanTest(o, 0, 0.75 * exactRadiance(o)[0], 10000, 4).p < 1e-8);
    CHECK(naiveMeanTest(o, 0, exactRadiance(o)[0], 10000, 4).p == 1.0);
}

// Calibration: the check alone, on the correct estimator, many times at α = 0.01. A valid test
// fails at most 1% of the runs. False-failure probability of this test case: the count bound
// 12 of 300 has P(Bin(300, 0.01) ≥ 13) ≈ 5e-6 for each of the two cases.
TEST_CASE("the naive mean test is calibrated at grid_2_3 and two_lights (300 runs each at "
          "alpha = 0.01)") {
    for (const auto& [name, channel] :
         {std::pair<const char*, int>{"grid_2_3", 0}, {"two_lights", 2}}) {
        const ProbeCase& c = named(name);
        Rng rng(20261219, 7);
        int failed = 0;
        for (int run = 0; run < 300; ++run)
            failed += naiveMeanTest(c, channel, simulatedNaiveMean(c, 4, 10000, rng, 1.0, channel),
                                    10000, 4)
                          .p < 0.01;
        INFO(name << ": " << failed << " of 300 runs failed at alpha = 0.01");
        CHECK(failed <= 12);
        // And it has power there: a third off the mean is rejected at a full run's α.
        if (std::string(name) == "two_lights")
            for (double scale : {2.0 / 3.0, 4.0 / 3.0})
                CHECK(naiveMeanTest(c, channel, scale * exactRadiance(c)[channel], 10000, 4).p <
                      2.5e-7);
    }
}

// The full calibration, 10^4 runs, with the t-test's rate beside it (hidden: run it with
// mcgrade_judge_tests "[.calibration]"; it prints both counts).
TEST_CASE("naive mean test calibration, 10^4 runs", "[.calibration]") {
    for (const char* name : {"grid_2_3", "grid_2_2", "grid_3_3", "two_lights"}) {
        const ProbeCase& c = named(name);
        const double mu = exactRadiance(c)[0];
        Rng rng(5550123, 3);
        const int runs = 10000, reps = 10000, samples = 4;
        int chernoff = 0, t = 0;
        for (int run = 0; run < runs; ++run) {
            // The t-test needs the spread of the estimates: simulate them one by one.
            Summary s;
            double sum = 0, sum2 = 0;
            for (int r = 0; r < reps; ++r) {
                const double e = simulatedNaiveMean(c, samples, 1, rng, 1.0);
                sum += e;
                sum2 += e * e;
            }
            s.n = reps;
            s.mean = sum / reps;
            s.variance = std::max(0.0, (sum2 - reps * s.mean * s.mean) / (reps - 1));
            s.standardError = std::sqrt(s.variance / reps);
            chernoff += naiveMeanTest(c, 0, s.mean, reps, samples).p < 0.01;
            t += s.variance > 0 ? tTest(s, mu).p < 0.01 : 1;
        }
        std::printf(
            "%s: %d of %d runs fail the Chernoff test at alpha = 0.01; %d fail the t-test\n", name,
            chernoff, runs, t);
        CHECK(chernoff <= 130);
    }
}
