// Whether lab 7's tests of the mean keep their stated false-failure rate where the estimator is
// at its most heavy-tailed: BSDF sampling of direct light, whose value is ρ·Lₑ when the
// cosine-distributed direction meets the light and 0 otherwise. That two-point law is exact
// (at maxDepth 1 from a diffuse floor, β = ρ and nothing else varies), so a run's hit count is
// Binomial(n, p) with p = E/π, the light's irradiance per radiance over π. The judge's own check
// (the empirical Bernstein bound on [0, estimateRange], judgeCase in judge.cpp) runs on 10⁴
// simulated runs at a raised α: a rate above α would show the check is invalid for that law.
#include "labs/07_path_tracing/exact.h"
#include "mclab_catch.h"
#include "stats/stats.h"

#include <cmath>
#include <cstdio>
#include <random>

using namespace mc;
using namespace mc::grade;
using namespace mc::grade::lab7;

namespace {

// The calls a direct_bsdf case makes (lab.json's "reps" of direct_bsdf).
constexpr std::size_t kCalls = 40000;

// One light in front of a diffuse floor: BSDF sampling's value is ρ·Lₑ (channel R) or 0.
struct TwoPointCase {
    std::string name;
    double value = 0.0, hitProbability = 0.0, exact = 0.0, range = 0.0;
};

std::vector<TwoPointCase> twoPointCases() {
    std::vector<TwoPointCase> out;
    for (const PathCase& c : directCases()) {
        if (c.scene != SceneKind::QuadLight && c.scene != SceneKind::DiscLight &&
            c.scene != SceneKind::TriangleLight && c.scene != SceneKind::SphereLight)
            continue;
        const Material m = floorMaterial(c);
        if (m.isGlossy()) continue;
        const Scene scene = buildScene(c);
        TwoPointCase t;
        t.name = c.name;
        t.value = m.diffuse.x * scene.lights.front().radiance.x;
        t.exact = exactDirect(c).x;
        t.hitProbability = t.exact / t.value;
        t.range = estimateRange(c, Strategy::Bsdf).x;
        out.push_back(t);
    }
    return out;
}

// The judge's check on one simulated run whose hit count is `hits` of kCalls.
bool passes(const TwoPointCase& t, std::uint64_t hits, double alpha) {
    const double n = double(kCalls), h = double(hits), c = t.value;
    Summary s;
    s.n = kCalls;
    s.mean = c * h / n;
    s.variance = c * c * h * (n - h) / (n * (n - 1.0));
    s.standardError = std::sqrt(s.variance / n);
    s.fourthMoment = (h * std::pow(c - s.mean, 4) + (n - h) * std::pow(s.mean, 4)) / n;
    const double lo = hits < kCalls ? 0.0 : c, hi = hits > 0 ? c : 0.0;
    return judge(empiricalBernsteinTest(s, t.exact, t.range, lo, hi), alpha).pass;
}

// Failures of the check in `runs` simulated runs of a correct estimator (the hit probability
// scaled by `hitFactor` for a wrong one), seeded for repeatability.
int failures(const TwoPointCase& t, int runs, double alpha, double hitFactor, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::binomial_distribution<std::uint64_t> hits(kCalls, t.hitProbability * hitFactor);
    int failed = 0;
    for (int i = 0; i < runs; ++i)
        failed += !passes(t, hits(rng), alpha);
    return failed;
}

} // namespace

TEST_CASE("lab 7 calibration: the two-point law of BSDF sampling is what the judge assumes",
          "[lab7]") {
    const std::vector<TwoPointCase> cases = twoPointCases();
    REQUIRE(cases.size() == 4);
    for (const TwoPointCase& t : cases) {
        CAPTURE(t.name, t.hitProbability, t.value, t.range);
        CHECK(t.hitProbability > 0.0);
        CHECK(t.hitProbability < 1.0);
        CHECK(t.value <= t.range); // a hit's value lies in the range the judge allows
    }
}

// At α = 0.01, 1000 runs: a check whose real rate were α would fail more than 20 times with
// probability P(Bin(1000, 0.01) ≥ 21) ≈ 1.6e-3; the Bernstein bound's real rate is far below α.
TEST_CASE("lab 7 calibration: the mean's check keeps its rate on the two-point law, and fails "
          "a mean 30% low",
          "[lab7]") {
    for (const TwoPointCase& t : twoPointCases()) {
        CAPTURE(t.name, t.hitProbability);
        CHECK(failures(t, 1000, 0.01, 1.0, 7) <= 20);
        // Power: the hit probability 30% low, at the full run's α (about 7e-7), in most runs.
        CHECK(failures(t, 100, 7.3e-7, 0.7, 8) >= 90);
    }
}

TEST_CASE("lab 7 calibration: 10^4 runs at alpha = 0.01 and 0.001", "[.calibration]") {
    for (const TwoPointCase& t : twoPointCases()) {
        const int at01 = failures(t, 10000, 0.01, 1.0, 11),
                  at001 = failures(t, 10000, 0.001, 1.0, 12);
        std::printf("%-24s p = %.4g (%.0f hits in %zu calls), range/value %.3g: failures %d / 10^4 "
                    "at alpha 0.01, %d / 10^4 at 0.001; mean 30%% low rejected at alpha 7.3e-7 in "
                    "%d of 100 runs\n",
                    t.name.c_str(), t.hitProbability, t.hitProbability * double(kCalls), kCalls,
                    t.range / t.value, at01, at001, failures(t, 100, 7.3e-7, 0.7, 8));
        CHECK(at01 <= 120);
    }
}
