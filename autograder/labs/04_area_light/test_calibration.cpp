// Whether lab 4's tests of the mean keep their stated false-failure rate on a correct estimator.
//
// A t-test's rate is its α only while the mean it tests is close to normal. Lab 4's estimator is
// bounded wherever x is far from the lights (every case but near_light), but its law is skewed
// where a light is partly hidden or below the horizon. These tests simulate the contract's
// estimator from its definition (k × k jittered points by area on each light, the Lambert weight,
// a segment test against each blocker), report the shape of one call's law, and run the judge's
// own check on 10⁴ simulated runs at a raised α, where a rate far above α would show the test is
// invalid for that law.
#include "cases.h"
#include "irradiance.h"
#include "mc/frame.h"
#include "mc/rng.h"
#include "mclab_catch.h"
#include "stats/stats.h"

#include <cmath>
#include <cstdio>

using namespace mc;
using namespace mc::grade;
using namespace mc::grade::lab4cases;

namespace {

const ProbeCase& named(const std::string& name) {
    return allCases()[std::size_t(caseIndex(name))];
}

// Shirley and Chiu's concentric map of [0,1)² onto the unit disc.
Vec3 concentricDisc(double u, double v) {
    const double a = 2 * u - 1, b = 2 * v - 1;
    if (a == 0 && b == 0) return Vec3(0.0);
    double r, phi;
    if (std::fabs(a) > std::fabs(b)) {
        r = a;
        phi = kPi / 4 * (b / a);
    } else {
        r = b;
        phi = kPi / 2 - kPi / 4 * (a / b);
    }
    return {r * std::cos(phi), r * std::sin(phi), 0.0};
}

// A point of `light` at square coordinates (u, v), uniform by area, and the light's area.
Vec3 pointOn(const LightSpec& l, double u, double v, double& area) {
    switch (l.kind) {
    case ShapeKind::Quad:
        area = glm::length(glm::cross(l.b, l.c));
        return l.a + u * l.b + v * l.c;
    case ShapeKind::Triangle: {
        area = 0.5 * glm::length(glm::cross(l.b - l.a, l.c - l.a));
        const double s = std::sqrt(u);
        return (1 - s) * l.a + s * (1 - v) * l.b + s * v * l.c;
    }
    default: {
        area = kPi * l.radius * l.radius;
        const Vec3 d = concentricDisc(u, v);
        const Frame f(l.b);
        return l.a + l.radius * (d.x * f.s + d.y * f.t);
    }
    }
}

Vec3 frontNormal(const LightSpec& l) {
    if (l.kind == ShapeKind::Quad) return glm::normalize(glm::cross(l.b, l.c));
    if (l.kind == ShapeKind::Triangle) return glm::normalize(glm::cross(l.b - l.a, l.c - l.a));
    return l.b;
}

bool blocked(const ProbeCase& c, const Vec3& y) {
    const Ray ray{c.x, y - c.x, 1.0};
    for (const Quad& q : c.blockers) {
        ShapeHit hit;
        if (q.intersect(ray, 1.0 - 1e-9, hit)) return true;
    }
    return false;
}

// One call of the contract's estimator with k² points on each light, channel `channel`.
double simulatedCall(const ProbeCase& c, int k, int channel, Rng& rng) {
    double total = 0.0;
    for (const LightSpec& l : c.lights) {
        const Vec3 nl = frontNormal(l);
        double sum = 0.0, area = 0.0;
        for (int i = 0; i < k; ++i)
            for (int j = 0; j < k; ++j) {
                const double u = (i + rng.uniform()) / k, v = (j + rng.uniform()) / k;
                const Vec3 y = pointOn(l, u, v, area);
                const Vec3 d = y - c.x;
                const double r2 = glm::dot(d, d), r = std::sqrt(r2);
                const double cosX = glm::dot(c.n, d) / r, cosL = -glm::dot(nl, d) / r;
                if (cosX <= 0 || cosL <= 0 || blocked(c, y)) continue;
                sum += cosX * cosL / r2;
            }
        total += l.radiance[channel] * area * sum / (double(k) * k);
    }
    return c.albedo[channel] * kInvPi * total;
}

Summary simulatedRun(const ProbeCase& c, int k, int channel, int reps, Rng& rng) {
    RunningSummary acc;
    for (int r = 0; r < reps; ++r)
        acc.add(simulatedCall(c, k, channel, rng));
    return acc.summary();
}

// The first channel whose exact answer is not 0 (the tests check exact zeros exactly).
int litChannel(const ProbeCase& c) {
    const Vec3 e = exactRadiance(c);
    for (int k = 0; k < 3; ++k)
        if (e[k] > 0) return k;
    return -1;
}

// One representative of each law the t-tests see: the scaled cases (tiny_, huge_) have the law
// of the case they scale, and the disc_axis_ cases one law between them.
const char* const kLaws[] = {"quad_overhead",        "quad_offset_tilted", "quad_below_horizon",
                             "quad_coloured",        "triangle_overhead",  "triangle_tilted",
                             "disc_overhead",        "disc_tilted",        "two_lights",
                             "three_lights",         "penumbra",           "light_under_ceiling",
                             "huge_and_tiny_lights", "disc_axis_+x_1e-12"};

} // namespace

TEST_CASE("the simulated estimator's mean is the judge's exact answer", "[lab4]") {
    // 2·10⁵ calls: the mean within 5 standard errors (false failure ≈ 6e-7 per case).
    for (const char* name : kLaws) {
        const ProbeCase& c = named(name);
        const int channel = litChannel(c);
        REQUIRE(channel >= 0);
        Rng rng(4242, 1);
        const Summary s = simulatedRun(c, 2, channel, 200000, rng);
        INFO(name << ": mean " << s.mean << " ± " << s.standardError << " vs "
                  << exactRadiance(c)[channel]);
        CHECK(std::fabs(s.mean - exactRadiance(c)[channel]) <= 5 * s.standardError);
    }
}

TEST_CASE("the simulation sees a wrong estimator: the area pdf forgotten is off by the area",
          "[lab4]") {
    // A call divided by the light's area (0.5) is twice too large at quad_overhead: the judge's
    // t-test on 10⁴ simulated calls rejects it far below a full run's α.
    const ProbeCase& c = named("quad_overhead");
    Rng rng(4243, 1);
    Summary s = simulatedRun(c, 2, 0, 10000, rng);
    s.mean *= 2.0;
    s.standardError *= 2.0;
    CHECK(tTest(s, exactRadiance(c)[0]).p < 1e-9);
}

// 300 simulated runs of 10⁴ calls at the two laws farthest from normal (penumbra: skewness −1.3,
// a blocker hiding part of the light; quad_below_horizon: the largest weight over the mean): at
// most 12 may fail at α = 0.01; P(Bin(300, 0.01) ≥ 13) ≈ 5e-6 for each case.
TEST_CASE("lab 4's t-test of the mean is calibrated (300 runs at alpha = 0.01)", "[lab4]") {
    for (const char* name : {"penumbra", "quad_below_horizon"}) {
        const ProbeCase& c = named(name);
        const int channel = litChannel(c);
        const double mu = exactRadiance(c)[channel];
        Rng rng(20261223, 4);
        int failed = 0;
        for (int run = 0; run < 300; ++run)
            failed += tTest(simulatedRun(c, 2, channel, 10000, rng), mu).p < 0.01;
        INFO(name << ": " << failed << " of 300 runs failed at alpha = 0.01");
        CHECK(failed <= 12);
    }
}

// The full audit (hidden: mcgrade_judge_tests "[.calibration]"): the law of one call (skewness,
// excess kurtosis, largest weight over the mean) and 10⁴ simulated runs of the judge's t-test at
// α = 0.01 for every law the tests see.
TEST_CASE("lab 4 t-test calibration, 10^4 runs", "[.calibration]") {
    for (const char* name : kLaws) {
        const ProbeCase& c = named(name);
        const int channel = litChannel(c);
        const double mu = exactRadiance(c)[channel];
        Rng rng(5550124, 9);
        // The law of one call from 10⁶ calls.
        double m2 = 0, m3 = 0, m4 = 0, largest = 0;
        const int calls = 1000000;
        for (int i = 0; i < calls; ++i) {
            const double e = simulatedCall(c, 2, channel, rng) - mu;
            m2 += e * e;
            m3 += e * e * e;
            m4 += e * e * e * e;
            largest = std::fmax(largest, e + mu);
        }
        m2 /= calls;
        m3 /= calls;
        m4 /= calls;
        const int runs = 10000;
        int failed = 0;
        for (int run = 0; run < runs; ++run)
            failed += tTest(simulatedRun(c, 2, channel, 10000, rng), mu).p < 0.01;
        std::printf("%-22s skewness %6.2f  excess kurtosis %7.2f  max/mean %6.1f  "
                    "%d of %d runs fail at alpha = 0.01\n",
                    name, m3 / std::pow(m2, 1.5), m4 / (m2 * m2) - 3, largest / mu, failed, runs);
        // Bin(10⁴, 0.01) exceeds 130 with probability below 2e-3.
        CHECK(failed <= 130);
    }
}

// Why near_light is judged on finiteness and sign alone (hidden, with the audit above): x 1e-6
// below the light sees nearly all of its irradiance from within about 1e-5 of its foot point, a
// part of the light that area sampling almost never draws (weights there reach 1e12). A run's
// mean is then far below the exact one, and the t-test fails a correct estimator.
TEST_CASE("lab 4 near_light: the t-test is invalid there", "[.calibration]") {
    const ProbeCase& c = named("near_light");
    const double mu = exactRadiance(c)[0];
    Rng rng(5550125, 9);
    RunningSummary calls;
    for (int i = 0; i < 1000000; ++i)
        calls.add(simulatedCall(c, 2, 0, rng));
    int failed = 0;
    const int runs = 1000;
    for (int run = 0; run < runs; ++run)
        failed += tTest(simulatedRun(c, 2, 0, 10000, rng), mu).p < 0.01;
    std::printf("near_light: the mean of 10^6 calls is %.3g of the exact value; %d of %d runs "
                "fail the t-test at alpha = 0.01\n",
                calls.summary().mean / mu, failed, runs);
    CHECK(failed > 30); // a rate three times α or more: the t-test is not valid there
}
