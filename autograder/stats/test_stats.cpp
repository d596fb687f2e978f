// Tests of the autograder's statistics: reference p-values, calibration under the null, power
// against wrong input, chi-square pooling, and degenerate input.
//
// Every random test uses a fixed seed, so a run is reproducible; the false-failure probabilities
// stated below are the chance that a seed is unlucky, i.e. that a correct implementation fails.
#include "mc/rng.h"
#include "mclab_catch.h"
#include "stats.h"

#include <boost/math/distributions/binomial.hpp>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

using namespace mc::grade;
using Catch::Matchers::WithinRel;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

double normal(mc::Rng& rng) {
    // Box–Muller; 1 − u lies in (0, 1], so the log is finite.
    double r = std::sqrt(-2 * std::log(1 - rng.uniform()));
    return r * std::cos(2 * kPi * rng.uniform());
}

double exponential(mc::Rng& rng) {
    return -std::log(1 - rng.uniform());
}

Summary normalSample(mc::Rng& rng, std::size_t n, double mean, double sd) {
    RunningSummary acc;
    for (std::size_t i = 0; i < n; ++i)
        acc.add(mean + sd * normal(rng));
    return acc.summary();
}

/// Runs `reps` independent null-hypothesis tests and checks that the number rejected at α lies
/// inside the central 1 − 1e-6 range of Binomial(reps, rate). For an exactly calibrated test
/// (rate = α) this meta-test falsely fails with probability ≤ 1e-6; for reps = 2000, α = 0.05 the
/// range is about 100 ± 48, so an asymptotic test off by ±0.02 in its true size still passes.
void checkCalibration(const std::function<HypothesisTest(mc::Rng&)>& oneTest, double alpha = 0.05,
                      double rate = 0.05, int reps = 2000, std::uint64_t seed = 1) {
    mc::Rng rng(seed, 7);
    int rejected = 0;
    for (int i = 0; i < reps; ++i) {
        HypothesisTest r = oneTest(rng);
        REQUIRE(r.valid);
        if (r.p < alpha) ++rejected;
    }
    boost::math::binomial dist(reps, rate);
    double lo = quantile(dist, 5e-7);
    double hi = quantile(complement(dist, 5e-7));
    INFO("rejected " << rejected << " of " << reps << ", allowed [" << lo << ", " << hi << "]");
    CHECK(rejected >= lo);
    CHECK(rejected <= hi);
}

/// An invalid result must fail with p = 0, a reason, and no NaN anywhere.
void checkInvalid(const HypothesisTest& r) {
    INFO(r.test << ": " << r.reason);
    CHECK_FALSE(r.valid);
    CHECK(r.p == 0);
    CHECK_FALSE(r.reason.empty());
    CHECK(std::isfinite(r.statistic));
    Verdict v = judge(r, 0.05);
    CHECK_FALSE(v.pass);
    CHECK(v.text.rfind("invalid: ", 0) == 0);
}

// Critical values, from R: qnorm(0.975), qt(0.975, 10), qchisq(0.95, 10), qf(0.95, 5, 10).
constexpr double kZ975 = 1.959963984540054;
constexpr double kT975dof10 = 2.228138851986274;
constexpr double kChi2_95dof10 = 18.30703805327515;
constexpr double kF95dof5_10 = 3.325834530413011;

} // namespace

// ---------------------------------------------------------------------------------------------

TEST_CASE("p-values match reference values", "[stats]") {
    SECTION("normal") {
        CHECK_THAT(zTest(kZ975, 0, 1).p, WithinRel(0.05, 1e-4));
        CHECK_THAT(zTest(1.96, 0, 1).p, WithinRel(0.04999579029644087, 1e-6));
        CHECK_THAT(zTest(0, -kZ975, 1, Tail::Greater).p, WithinRel(0.025, 1e-4));
        CHECK_THAT(zTest(0, -kZ975, 1, Tail::Less).p, WithinRel(0.975, 1e-4));
        // Far tails come from complement(), not 1 − cdf: erfc values from the C library.
        CHECK_THAT(zTest(10, 0, 1).p, WithinRel(1.5239706048321186e-23, 1e-6));
        CHECK_THAT(zTest(-30, 0, 1).p, WithinRel(9.813427854297528e-198, 1e-6));
        // A wrong statistic gives a clearly different p.
        CHECK(zTest(2.5, 0, 1).p < 0.02);
    }
    SECTION("Student's t") {
        Summary s;
        s.n = 11; // 10 dof
        s.variance = 11;
        s.mean = kT975dof10; // t = mean·√(n / s²) = mean
        CHECK_THAT(tTest(s, 0).p, WithinRel(0.05, 1e-4));
        s.mean = 2.228; // the rounded textbook value
        CHECK_THAT(tTest(s, 0).p, WithinRel(0.05, 1e-3));
        // t with 1 dof is Cauchy: P(|T| > 1) = 1/2 exactly.
        Summary cauchy{2, 0, 1, 2, 1, 0};
        CHECK_THAT(tTest(cauchy, 0).p, WithinRel(0.5, 1e-10));
        CHECK_THAT(tTest(cauchy, 0, Tail::Greater).p, WithinRel(0.25, 1e-10));
        s.mean = 3.0;
        CHECK(tTest(s, 0).p < 0.02);
    }
    SECTION("chi-square variance test") {
        Summary s;
        s.n = 11;
        s.variance = kChi2_95dof10 / 10; // X = (n − 1)s²/σ² with σ² = 1
        HypothesisTest r = varianceChiSquareTest(s, 1, Tail::Greater);
        CHECK_THAT(r.statistic, WithinRel(kChi2_95dof10, 1e-12));
        CHECK_THAT(r.p, WithinRel(0.05, 1e-4));
        CHECK_THAT(varianceChiSquareTest(s, 1, Tail::Less).p, WithinRel(0.95, 1e-4));
        CHECK_THAT(varianceChiSquareTest(s, 1).p, WithinRel(0.10, 1e-4));
        // χ²(2) has Q(x) = exp(−x/2): check the far upper tail at x = 1400 (p ≈ 1e-304).
        Summary two{3, 0, 0, 700, 0, 0};
        CHECK_THAT(varianceChiSquareTest(two, 1, Tail::Greater).p,
                   WithinRel(std::exp(-700.0), 1e-6));
        s.variance = 2.5;
        CHECK(varianceChiSquareTest(s, 1, Tail::Greater).p < 0.01);
    }
    SECTION("F variance ratio") {
        Summary a, b;
        a.n = 6;
        b.n = 11;
        a.variance = kF95dof5_10;
        b.variance = 1;
        CHECK_THAT(varianceRatioTest(a, b, Tail::Greater).p, WithinRel(0.05, 1e-4));
        CHECK_THAT(varianceRatioTest(a, b).p, WithinRel(0.10, 1e-4));
        // Swapping the samples: F(10, 5) at 1/F, lower tail.
        CHECK_THAT(varianceRatioTest(b, a, Tail::Less).p, WithinRel(0.05, 1e-4));
        a.variance = 5;
        CHECK(varianceRatioTest(a, b, Tail::Greater).p < 0.02);
    }
    SECTION("chi-square goodness of fit") {
        // Two cells of 50 expected: χ² = 2·d²/50 with 1 dof, whose p is the two-sided normal p of
        // d/5. A deviation d = 5·1.96 is not an integer, but counts need not be.
        double d = 5 * kZ975;
        ChiSquareResult r = chiSquareGoodnessOfFit({50 + d, 50 - d}, {50, 50});
        CHECK(r.dof == 1);
        CHECK_THAT(r.p, WithinRel(0.05, 1e-4));
        // χ²(10) at 18.307: eleven cells of 100 expected, one deviation spread over two cells.
        double dev = std::sqrt(kChi2_95dof10 * 100 / 2);
        std::vector<double> expected(11, 100.0), observed(11, 100.0);
        observed[0] += dev;
        observed[1] -= dev;
        r = chiSquareGoodnessOfFit(observed, expected);
        CHECK(r.dof == 10);
        CHECK_THAT(r.statistic, WithinRel(kChi2_95dof10, 1e-12));
        CHECK_THAT(r.p, WithinRel(0.05, 1e-4));
        observed[0] += 10;
        observed[1] -= 10;
        CHECK(chiSquareGoodnessOfFit(observed, expected).p < 0.01);
    }
    SECTION("binomial, exact") {
        // Fair coin, 8 of 10: P(X ≤ 2) + P(X ≥ 8) = 112/1024; one-sided 56/1024.
        CHECK_THAT(binomialTest(8, 10, 0.5).p, WithinRel(112.0 / 1024, 1e-10));
        CHECK_THAT(binomialTest(8, 10, 0.5, Tail::Greater).p, WithinRel(56.0 / 1024, 1e-10));
        CHECK_THAT(binomialTest(2, 10, 0.5, Tail::Less).p, WithinRel(56.0 / 1024, 1e-10));
        // Asymmetric, as R's binom.test: (6, 10, 0.3) → 0.0755965123; (1, 20, 0.25) → 0.0381770418.
        CHECK_THAT(binomialTest(6, 10, 0.3).p, WithinRel(0.0755965123, 1e-8));
        CHECK_THAT(binomialTest(6, 10, 0.3, Tail::Greater).p, WithinRel(0.0473489874, 1e-8));
        CHECK_THAT(binomialTest(1, 20, 0.25).p, WithinRel(0.038177041808921786, 1e-8));
        CHECK(binomialTest(5, 10, 0.5).p == 1);
        CHECK(binomialTest(10, 10, 0.5).p < 0.01);
        // Rates 0 and 1 are certain outcomes.
        CHECK(binomialTest(0, 10, 0).p == 1);
        CHECK(binomialTest(1, 10, 0).p == 0);
        CHECK(binomialTest(10, 10, 1).p == 1);
        CHECK(binomialTest(9, 10, 1, Tail::Greater).p == 1);
        CHECK(binomialTest(9, 10, 1, Tail::Less).p == 0);
        // Large n: 5300 of 10000 at 0.5 is z = 6, p ≈ 2e-9; must not be 0 or 1.
        double p = binomialTest(5300, 10000, 0.5).p;
        CHECK(p > 1e-10);
        CHECK(p < 1e-8);
    }
}

TEST_CASE("Sidak correction and its inverse", "[stats]") {
    // 1 − (1 − 1e-4)^(1/100), to 40 digits: 1.0000495032837454612e-6.
    CHECK_THAT(sidakPerTestAlpha(1e-4, 100), WithinRel(1.0000495032837454612e-6, 1e-12));
    CHECK(sidakPerTestAlpha(0.05, 1) == Approx(0.05).epsilon(1e-15));
    for (std::size_t k : {1u, 7u, 1000u, 1000000u}) {
        double a = sidakPerTestAlpha(1e-4, k);
        CHECK_THAT(sidakFamilyAlpha(a, k), WithinRel(1e-4, 1e-9));
        CHECK(a <= 1e-4 / static_cast<double>(k) * (1 + 1e-4)); // just above Bonferroni
        CHECK(a >= 1e-4 / static_cast<double>(k));
    }
    CHECK_THROWS_AS(sidakPerTestAlpha(0, 10), std::invalid_argument);
    CHECK_THROWS_AS(sidakPerTestAlpha(1, 10), std::invalid_argument);
    CHECK_THROWS_AS(sidakPerTestAlpha(0.01, 0), std::invalid_argument);
    CHECK_THROWS_AS(sidakFamilyAlpha(kNaN, 3), std::invalid_argument);
    CHECK_THROWS_AS(judge(zTest(0, 0, 1), 0), std::invalid_argument);
}

TEST_CASE("verdict text", "[stats]") {
    Verdict fail = judge(zTest(5.3, 0, 1), 5e-6);
    CHECK_FALSE(fail.pass);
    CHECK(fail.text == "z = 5.3 (p = 1.2e-7 < α = 5.0e-6)");
    Verdict pass = judge(zTest(0.5, 0, 1), 0.01);
    CHECK(pass.pass);
    CHECK(pass.text == "z = 0.5 (p = 0.62 ≥ α = 0.01)");
    CHECK(formatNumber(123456789.0) == "1.23e8");
    CHECK(formatNumber(-2.5e-300) == "-2.50e-300");
    CHECK(formatNumber(0) == "0");
    CHECK(formatNumber(kNaN) == "NaN");
}

// ---------------------------------------------------------------------------------------------

TEST_CASE("summary of a known sample", "[stats]") {
    // {2, 4, 4, 4, 5, 5, 7, 9}: mean 5, Σ(x − 5)² = 32, Σ(x − 5)⁴ = 356.
    std::vector<double> base{2, 4, 4, 4, 5, 5, 7, 9};
    Summary s = summarize(base);
    CHECK(s.n == 8);
    CHECK(s.nonFinite == 0);
    CHECK_THAT(s.mean, WithinRel(5.0, 1e-15));
    CHECK_THAT(s.variance, WithinRel(32.0 / 7, 1e-14));
    CHECK_THAT(s.standardError, WithinRel(std::sqrt(32.0 / 7 / 8), 1e-14));
    CHECK_THAT(s.fourthMoment, WithinRel(356.0 / 8, 1e-14));

    SECTION("large offset and extreme scales") {
        for (double scale : {1e-6, 1.0, 1e6}) {
            for (double offset : {0.0, 1e9}) {
                // 1e9 + 2e-6 is not representable finely enough to carry the spread.
                if (offset > 0 && scale < 1) continue;
                std::vector<double> v;
                for (double x : base)
                    v.push_back(offset + scale * x);
                Summary t = summarize(v);
                INFO("scale " << scale << ", offset " << offset);
                CHECK_THAT(t.mean, WithinRel(offset + 5 * scale, 1e-14));
                double tol = 1e-9;
                CHECK_THAT(t.variance, WithinRel(32.0 / 7 * scale * scale, tol));
                CHECK_THAT(t.fourthMoment, WithinRel(356.0 / 8 * std::pow(scale, 4), 10 * tol));
            }
        }
    }
    SECTION("merging parts equals the whole") {
        RunningSummary left, right, whole;
        mc::Rng rng(3);
        for (int i = 0; i < 1000; ++i) {
            double x = 10 + exponential(rng);
            whole.add(x);
            (i < 300 ? left : right).add(x);
        }
        left.add(kNaN);
        RunningSummary empty;
        left.merge(empty);
        empty.merge(left);
        empty.merge(right);
        Summary a = empty.summary(), b = whole.summary();
        CHECK(a.n == b.n);
        CHECK(a.nonFinite == 1);
        CHECK_THAT(a.mean, WithinRel(b.mean, 1e-13));
        CHECK_THAT(a.variance, WithinRel(b.variance, 1e-12));
        CHECK_THAT(a.fourthMoment, WithinRel(b.fourthMoment, 1e-11));
        // Exponential(1) has variance 1; s² of 1000 values has sd 0.09, so ±0.5 is 5.6 sd.
        CHECK_THAT(b.variance, WithinRel(1.0, 0.5));
    }
    SECTION("non-finite values are counted, not folded in") {
        Summary t = summarize({1, kNaN, 3, kInf, -kInf});
        CHECK(t.n == 2);
        CHECK(t.nonFinite == 3);
        CHECK(t.mean == 2);
        CHECK(t.variance == 2);
        checkInvalid(tTest(t, 2));
    }
    SECTION("a t-test does not depend on the scale of the values") {
        mc::Rng rng(11);
        std::vector<double> v;
        for (int i = 0; i < 50; ++i)
            v.push_back(0.2 + normal(rng));
        double p1 = tTest(summarize(v), 0).p;
        for (double scale : {1e-6, 1e6}) {
            std::vector<double> w;
            for (double x : v)
                w.push_back(scale * x);
            CHECK_THAT(tTest(summarize(w), 0).p, WithinRel(p1, 1e-9));
        }
    }
}

TEST_CASE("line fit", "[stats]") {
    SECTION("exact data recovers the line") {
        std::vector<double> x{0, 1, 2, 3, 4}, y;
        for (double xi : x)
            y.push_back(3 - 2 * xi);
        LineFit f = fitLine(x, y);
        REQUIRE(f.valid);
        CHECK_THAT(f.slope, WithinRel(-2.0, 1e-14));
        CHECK_THAT(f.intercept, WithinRel(3.0, 1e-14));
        CHECK(f.slopeSE == Approx(0).margin(1e-14));
        CHECK(f.dof == 3);
        // No noise to judge a slope against.
        checkInvalid(slopeTest(f, -2));
    }
    SECTION("standard errors match a hand computation") {
        // x̄ = 2, Sxx = 10, ȳ = 5, Sxy = 20.1 → b = 2.01, a = 0.98; residuals 0.02, −0.09, 0.2,
        // −0.21, 0.08 → RSS = 0.099, s² = 0.033; SE(b) = √(0.033/10), SE(a) = √(0.033·(1/5 +
        // 4/10)).
        std::vector<double> x{0, 1, 2, 3, 4}, y{1.0, 2.9, 5.2, 6.8, 9.1};
        LineFit f = fitLine(x, y);
        REQUIRE(f.valid);
        CHECK_FALSE(f.noiseKnown);
        CHECK_THAT(f.slope, WithinRel(2.01, 1e-13));
        CHECK_THAT(f.intercept, WithinRel(0.98, 1e-13));
        CHECK_THAT(f.residualChiSquare, WithinRel(0.099, 1e-12));
        CHECK_THAT(f.slopeSE, WithinRel(std::sqrt(0.0033), 1e-12));
        CHECK_THAT(f.interceptSE, WithinRel(std::sqrt(0.0198), 1e-12));
        // t = 0.01/√0.0033 = 0.174 with 3 dof: no evidence against slope 2; strong against 1.5.
        HypothesisTest r = slopeTest(f, 2.0);
        CHECK_THAT(r.statistic, WithinRel(0.01 / std::sqrt(0.0033), 1e-10));
        CHECK(r.dof == 3);
        CHECK(judge(r, 0.05).pass);
        CHECK_FALSE(judge(slopeTest(f, 1.5), 0.01).pass);

        // Known sd 0.1 for every point: SE(b) = 0.1/√Sxx, independent of the residuals; z test.
        LineFit k = fitLine(x, y, std::vector<double>(5, 0.1));
        REQUIRE(k.valid);
        CHECK(k.noiseKnown);
        CHECK_THAT(k.slope, WithinRel(2.01, 1e-13));
        CHECK_THAT(k.slopeSE, WithinRel(0.1 / std::sqrt(10.0), 1e-12));
        CHECK_THAT(k.residualChiSquare, WithinRel(9.9, 1e-12));
        CHECK_THAT(slopeTest(k, 2.0).statistic, WithinRel(0.01 / (0.1 / std::sqrt(10.0)), 1e-10));
    }
    SECTION("a weight of 2 is a duplicated point") {
        std::vector<double> x{0, 1, 2, 3, 4}, y{1.0, 2.9, 5.2, 6.8, 9.1};
        std::vector<double> sd{1, 1, 1, 1, 1 / std::sqrt(2.0)};
        LineFit w = fitLine(x, y, sd);
        LineFit d = fitLine({0, 1, 2, 3, 4, 4}, {1.0, 2.9, 5.2, 6.8, 9.1, 9.1});
        CHECK_THAT(w.slope, WithinRel(d.slope, 1e-13));
        CHECK_THAT(w.intercept, WithinRel(d.intercept, 1e-13));
        CHECK_THAT(w.residualChiSquare, WithinRel(d.residualChiSquare, 1e-12));
    }
}

// ---------------------------------------------------------------------------------------------
// Calibration: under the null, each test rejects at α = 0.05 as often as it should. 13 meta-tests,
// each falsely failing with probability ≤ 1e-6 if the test is exactly calibrated.

TEST_CASE("calibration under the null", "[stats]") {
    SECTION("z-test") {
        checkCalibration([](mc::Rng& rng) {
            Summary s = normalSample(rng, 16, 3, 2);
            return zTest(s.mean, 3, 2 / 4.0); // known standard error σ/√n
        });
    }
    SECTION("t-test, small normal sample") {
        checkCalibration([](mc::Rng& rng) { return tTest(normalSample(rng, 10, -1, 0.5), -1); });
    }
    SECTION("t-test, one-sided") {
        checkCalibration(
            [](mc::Rng& rng) { return tTest(normalSample(rng, 10, 1, 1), 1, Tail::Less); }, 0.05,
            0.05, 2000, 2);
    }
    SECTION("Welch t-test, unequal sizes and variances") {
        checkCalibration([](mc::Rng& rng) {
            return welchTTest(normalSample(rng, 8, 0, 1), normalSample(rng, 20, 0, 3));
        });
    }
    SECTION("chi-square variance test, two-sided and one-sided") {
        checkCalibration(
            [](mc::Rng& rng) { return varianceChiSquareTest(normalSample(rng, 10, 5, 2), 4); });
        checkCalibration(
            [](mc::Rng& rng) {
                return varianceChiSquareTest(normalSample(rng, 10, 5, 2), 4, Tail::Greater);
            },
            0.05, 0.05, 2000, 3);
    }
    SECTION("large-sample variance test on non-normal values") {
        // Uniform values (light tails, μ₄ = 1/80, σ² = 1/12) and exponential ones (heavy, μ₄ = 9).
        checkCalibration([](mc::Rng& rng) {
            RunningSummary acc;
            for (int i = 0; i < 500; ++i)
                acc.add(rng.uniform());
            return varianceLargeSampleTest(acc.summary(), 1.0 / 12);
        });
        checkCalibration(
            [](mc::Rng& rng) {
                RunningSummary acc;
                for (int i = 0; i < 2000; ++i)
                    acc.add(exponential(rng));
                return varianceLargeSampleTest(acc.summary(), 1.0);
            },
            0.05, 0.05, 2000, 4);
    }
    SECTION("F test") {
        checkCalibration([](mc::Rng& rng) {
            return varianceRatioTest(normalSample(rng, 8, 0, 3), normalSample(rng, 13, 1, 3),
                                     Tail::Greater);
        });
    }
    SECTION("chi-square goodness of fit with pooled cells") {
        // 12 cells with probabilities ∝ 1, 2, ..., 12 of N = 300 draws: the first cells expect
        // under 5 and get pooled.
        checkCalibration([](mc::Rng& rng) {
            std::vector<double> expected, observed(12, 0.0);
            for (int i = 1; i <= 12; ++i)
                expected.push_back(300.0 * i / 78);
            for (int s = 0; s < 300; ++s) {
                double u = rng.uniform() * 78;
                int cell = 0;
                for (double cum = 1; cum <= u; cum += cell + 1)
                    ++cell;
                observed[cell] += 1;
            }
            ChiSquareResult r = chiSquareGoodnessOfFit(observed, expected);
            REQUIRE(r.pooledCells > 0);
            return static_cast<HypothesisTest>(r);
        });
    }
    SECTION("slope test, estimated and known noise") {
        std::vector<double> x{1, 2, 3, 4, 5, 6, 7, 8};
        checkCalibration([&](mc::Rng& rng) {
            std::vector<double> y;
            for (double xi : x)
                y.push_back(2 - 0.5 * xi + 0.3 * normal(rng));
            return slopeTest(fitLine(x, y), -0.5);
        });
        checkCalibration(
            [&](mc::Rng& rng) {
                std::vector<double> y, sd;
                for (double xi : x) {
                    sd.push_back(0.1 * xi);
                    y.push_back(2 - 0.5 * xi + sd.back() * normal(rng));
                }
                return slopeTest(fitLine(x, y, sd), -0.5);
            },
            0.05, 0.05, 2000, 5);
    }
    SECTION("binomial test, at its exact size") {
        // A discrete test rejects with probability Σ P(k) over the k with p(k) < α, a bit under α.
        const std::uint64_t n = 200;
        const double rate = 0.3;
        boost::math::binomial dist(static_cast<double>(n), rate);
        double size = 0;
        for (std::uint64_t k = 0; k <= n; ++k)
            if (binomialTest(k, n, rate).p < 0.05) size += pdf(dist, static_cast<double>(k));
        CHECK(size < 0.05);
        CHECK(size > 0.03);
        checkCalibration(
            [&](mc::Rng& rng) {
                std::uint64_t k = 0;
                for (std::uint64_t i = 0; i < n; ++i)
                    k += rng.uniform() < rate;
                return binomialTest(k, n, rate);
            },
            0.05, size);
    }
}

TEST_CASE("the chi-square variance test needs normal values", "[stats]") {
    // The documented weakness: on exponential values (excess kurtosis 6) the χ² variance test
    // rejects a correct variance far more often than α (about 0.3 at α = 0.05 for n = 100); the
    // rate falls below 0.15 with probability ~1e-40 (binomial, 500 repetitions).
    mc::Rng rng(21);
    int rejected = 0;
    for (int i = 0; i < 500; ++i) {
        RunningSummary acc;
        for (int j = 0; j < 100; ++j)
            acc.add(exponential(rng));
        rejected += varianceChiSquareTest(acc.summary(), 1.0).p < 0.05;
    }
    CHECK(rejected > 75);
}

// ---------------------------------------------------------------------------------------------
// Power: each test rejects clearly wrong input at α = 1e-6, and passes the right input (each
// control falsely fails with probability 1e-6; each rejection is missed with probability < 1e-9
// by the effect sizes quoted).

TEST_CASE("power against wrong input at alpha 1e-6", "[stats]") {
    const double alpha = 1e-6;
    mc::Rng rng(99);
    SECTION("shifted mean: z, t and Welch") {
        // A shift of σ/2 with n = 1000: z and t ≈ 15.8 (Welch ≈ 11.2) against a critical 4.9.
        Summary good = normalSample(rng, 1000, 1, 1), bad = normalSample(rng, 1000, 1.5, 1);
        CHECK(judge(zTest(good.mean, 1, 1 / std::sqrt(1000.0)), alpha).pass);
        CHECK_FALSE(judge(zTest(bad.mean, 1, 1 / std::sqrt(1000.0)), alpha).pass);
        CHECK(judge(tTest(good, 1), alpha).pass);
        CHECK_FALSE(judge(tTest(bad, 1), alpha).pass);
        CHECK_FALSE(judge(tTest(bad, 1, Tail::Greater), alpha).pass);
        CHECK(judge(tTest(bad, 1, Tail::Less), alpha).pass); // the wrong direction
        CHECK(judge(welchTTest(good, normalSample(rng, 1000, 1, 2)), alpha).pass);
        CHECK_FALSE(judge(welchTTest(good, bad), alpha).pass);
    }
    SECTION("doubled variance: chi-square, large-sample and F") {
        // n = 2000, σ² doubled: χ² z ≈ 31, large-sample z = √(n/2) ≈ 32, F ≈ 2 with z ≈ 16.
        Summary good = normalSample(rng, 2000, 0, 1),
                bad = normalSample(rng, 2000, 0, std::sqrt(2.0));
        CHECK(judge(varianceChiSquareTest(good, 1), alpha).pass);
        CHECK_FALSE(judge(varianceChiSquareTest(bad, 1), alpha).pass);
        CHECK_FALSE(judge(varianceChiSquareTest(bad, 1, Tail::Greater), alpha).pass);
        CHECK(judge(varianceChiSquareTest(bad, 1, Tail::Less), alpha).pass);
        CHECK(judge(varianceLargeSampleTest(good, 1), alpha).pass);
        CHECK_FALSE(judge(varianceLargeSampleTest(bad, 1), alpha).pass);
        CHECK_FALSE(judge(varianceLargeSampleTest(good, 2, Tail::Less), alpha).pass);
        CHECK(judge(varianceRatioTest(good, normalSample(rng, 2000, 5, 1)), alpha).pass);
        CHECK_FALSE(judge(varianceRatioTest(bad, good), alpha).pass);
        CHECK_FALSE(judge(varianceRatioTest(good, bad, Tail::Less), alpha).pass);
    }
    SECTION("wrong density in the chi-square") {
        // Samples of pdf 2x on [0, 1) (x = √u) in 20 cells, judged against the right expected
        // counts and against a uniform density: the latter has χ² ≈ 6700 with 19 dof.
        const int cells = 20, n = 20000;
        std::vector<double> observed(cells, 0.0), right, uniform(cells, double(n) / cells);
        for (int i = 0; i < n; ++i)
            observed[std::min(cells - 1, int(std::sqrt(rng.uniform()) * cells))] += 1;
        for (int c = 0; c < cells; ++c)
            right.push_back(n * (double((c + 1) * (c + 1)) - c * c) / (cells * cells));
        CHECK(judge(chiSquareGoodnessOfFit(observed, right), alpha).pass);
        ChiSquareResult wrong = chiSquareGoodnessOfFit(observed, uniform);
        CHECK_FALSE(judge(wrong, alpha).pass);
        // The diagnosis points at an end cell, where the densities differ most.
        CHECK((wrong.worstCell == 0 || wrong.worstCell == cells - 1));
    }
    SECTION("slope -1 against -0.5") {
        // log error against log N for N = 2^4 ... 2^13 with noise sd 0.05: SE(b) ≈ 0.008, so
        // t ≈ 63 for the wrong slope.
        std::vector<double> x, y, sd;
        for (int k = 4; k <= 13; ++k) {
            x.push_back(k * std::log(2.0));
            y.push_back(0.3 - x.back() + 0.05 * normal(rng));
            sd.push_back(0.05);
        }
        CHECK(judge(slopeTest(fitLine(x, y), -1), alpha).pass);
        CHECK_FALSE(judge(slopeTest(fitLine(x, y), -0.5), alpha).pass);
        CHECK(judge(slopeTest(fitLine(x, y, sd), -1), alpha).pass);
        CHECK_FALSE(judge(slopeTest(fitLine(x, y, sd), -0.5), alpha).pass);
    }
    SECTION("acceptance rate 0.6 against 0.5") {
        // 10000 trials: z ≈ 20.
        std::uint64_t k = 0;
        for (int i = 0; i < 10000; ++i)
            k += rng.uniform() < 0.6;
        CHECK(judge(binomialTest(k, 10000, 0.6), alpha).pass);
        CHECK_FALSE(judge(binomialTest(k, 10000, 0.5), alpha).pass);
        CHECK_FALSE(judge(binomialTest(k, 10000, 0.5, Tail::Greater), alpha).pass);
    }
}

// ---------------------------------------------------------------------------------------------

TEST_CASE("chi-square pooling and impossible cells", "[stats]") {
    SECTION("cells under 5 are pooled") {
        // Sorted: 0.5 + 1 + 2 + 3 = 6.5 forms one term; 10, 20, 30, 33.5 stay: 5 terms, 4 dof.
        std::vector<double> expected{30, 0.5, 10, 2, 33.5, 1, 20, 3};
        ChiSquareResult r = chiSquareGoodnessOfFit(expected, expected);
        CHECK(r.valid);
        CHECK(r.cellsAfterPooling == 5);
        CHECK(r.pooledCells == 4);
        CHECK(r.dof == 4);
        CHECK(r.statistic == 0);
        CHECK(r.p == 1);
        // Without pooling all 8 cells are terms.
        ChiSquareOptions noPooling;
        noPooling.minExpected = 0.1;
        CHECK(chiSquareGoodnessOfFit(expected, expected, noPooling).dof == 7);
    }
    SECTION("a last pool short of the minimum joins the term before it") {
        // Sorted 2, 4, 4, 4, 4: pools 2 + 4 = 6 and 4 + 4 = 8; the leftover 4 joins the latter.
        ChiSquareResult r = chiSquareGoodnessOfFit({2, 4, 4, 4, 4}, {2, 4, 4, 4, 4});
        CHECK(r.cellsAfterPooling == 2);
        CHECK(r.dof == 1);
        CHECK(r.pooledCells == 5);
        // Too few expected counts for two terms: invalid.
        checkInvalid(chiSquareGoodnessOfFit({1, 3, 3, 3}, {1, 3, 3, 3}));
    }
    SECTION("the worst residual names the cell") {
        std::vector<double> expected(10, 100.0), observed(10, 100.0);
        observed[6] = 160;
        observed[2] = 40;
        observed[4] = 130;
        ChiSquareResult r = chiSquareGoodnessOfFit(observed, expected);
        CHECK((r.worstCell == 6 || r.worstCell == 2));
        CHECK(std::fabs(r.worstResidual) == Approx(6.0));
        CHECK(r.worstCellMembers == 1);
    }
    SECTION("samples in a cell expected empty fail at once") {
        std::vector<double> expected{250, 250, 250, 0, 250}, observed{249, 250, 246, 5, 250};
        ChiSquareResult r = chiSquareGoodnessOfFit(observed, expected);
        CHECK(r.valid);
        CHECK(r.p == 0);
        CHECK(r.worstCell == 3);
        CHECK(r.label.find("cell 3") != std::string::npos);
        CHECK_FALSE(judge(r, 1e-12).pass);
        // An empty cell with no samples is left out of the statistic and the dof.
        observed = {250, 250, 250, 0, 250};
        r = chiSquareGoodnessOfFit(observed, expected);
        CHECK(r.emptyCells == 1);
        CHECK(r.dof == 3);
        CHECK(r.p == 1);
        // Nori's tolerance: up to 1e-5·N stray samples (here N = 1e6, 10 samples) pass.
        std::vector<double> big{250000, 250000, 250000, 0, 250000};
        std::vector<double> bigObserved{250000, 250000, 249990, 10, 250000};
        CHECK(chiSquareGoodnessOfFit(bigObserved, big).p > 0.5);
        bigObserved[3] = 11;
        CHECK(chiSquareGoodnessOfFit(bigObserved, big).p == 0);
    }
}

// ---------------------------------------------------------------------------------------------

TEST_CASE("degenerate input fails with p = 0 and a reason, never NaN", "[stats]") {
    Summary empty = summarize({});
    Summary one = summarize({3});
    Summary constant = summarize({2, 2, 2, 2, 2});
    Summary withNaN = summarize({1, 2, kNaN, 4});
    Summary withInf = summarize({1, 2, kInf, 4});
    Summary fine = summarize({1, 2, 3, 4, 6});
    CHECK(empty.n == 0);
    CHECK(empty.mean == 0);
    CHECK(one.variance == 0);

    for (const Summary* s : {&empty, &one, &constant, &withNaN, &withInf}) {
        checkInvalid(tTest(*s, 2));
        checkInvalid(varianceChiSquareTest(*s, 1));
        checkInvalid(varianceLargeSampleTest(*s, 1));
        checkInvalid(varianceRatioTest(*s, fine));
        checkInvalid(varianceRatioTest(fine, *s));
    }
    for (const Summary* s : {&empty, &one, &withNaN, &withInf}) {
        checkInvalid(welchTTest(*s, fine));
        checkInvalid(welchTTest(fine, *s));
    }
    checkInvalid(welchTTest(constant, constant));
    CHECK(welchTTest(constant, fine).valid); // one constant sample is fine: dof from the other
    CHECK(tTest(constant, 2, Tail::TwoSided, 1e-5).p == 1); // Nori's floor: constant = reference
    checkInvalid(tTest(fine, kNaN));
    checkInvalid(tTest(fine, 2, Tail::TwoSided, -1));
    checkInvalid(varianceChiSquareTest(fine, 0));
    checkInvalid(varianceChiSquareTest(fine, kInf));
    checkInvalid(varianceLargeSampleTest(summarize({1, 2, 3}), 1)); // n < 4

    checkInvalid(zTest(kNaN, 0, 1));
    checkInvalid(zTest(0, kInf, 1));
    checkInvalid(zTest(0, 0, 0));
    checkInvalid(zTest(0, 0, -1));
    checkInvalid(zTest(0, 0, kInf));
    // Valid but extreme: the statistic overflows and is clamped; p is the limit 0.
    HypothesisTest huge = zTest(1e300, -1e300, 1e-10);
    CHECK(huge.valid);
    CHECK(huge.p == 0);
    CHECK(std::isfinite(huge.statistic));

    checkInvalid(chiSquareGoodnessOfFit({}, {}));
    checkInvalid(chiSquareGoodnessOfFit({1, 2}, {1, 2, 3}));
    checkInvalid(chiSquareGoodnessOfFit({10, kNaN}, {10, 10}));
    checkInvalid(chiSquareGoodnessOfFit({10, 10}, {10, kInf}));
    checkInvalid(chiSquareGoodnessOfFit({10, -1}, {10, 10}));
    checkInvalid(chiSquareGoodnessOfFit({0, 0}, {10, 10}));
    // Samples where nothing is expected at all: an impossible cell, a failure rather than invalid.
    CHECK(chiSquareGoodnessOfFit({10, 10}, {0, 0}).p == 0);

    auto checkInvalidFit = [](const LineFit& f) {
        CHECK_FALSE(f.valid);
        CHECK_FALSE(f.reason.empty());
        checkInvalid(slopeTest(f, 1));
    };
    checkInvalidFit(fitLine({1, 2}, {1, 2}));       // n = 2 leaves no dof for the noise
    checkInvalidFit(fitLine({1, 2, 3}, {1, 2}));    // sizes differ
    checkInvalidFit(fitLine({2, 2, 2}, {1, 2, 3})); // all x equal
    checkInvalidFit(fitLine({1, 2, kNaN}, {1, 2, 3}));
    checkInvalidFit(fitLine({1, 2, 3}, {1, kInf, 3}));
    checkInvalidFit(fitLine({1, 2, 3}, {1, 2, 3}, {1, 0, 1}));
    checkInvalidFit(fitLine({1, 2, 3}, {1, 2, 3}, {1, kNaN, 1}));
    checkInvalidFit(fitLine({1, 2, 3}, {1, 2, 3}, {1, 1e-200, 1}));
    checkInvalidFit(fitLine({1, 2, 3}, {1, 2, 3}, {1, 1}));
    CHECK(fitLine({1, 2}, {1, 3}, {1, 1}).valid); // known noise: two points suffice
    checkInvalid(slopeTest(fitLine({1, 2, 3}, {1, 2.1, 3}), kNaN));

    checkInvalid(binomialTest(0, 0, 0.5));
    checkInvalid(binomialTest(11, 10, 0.5));
    checkInvalid(binomialTest(5, 10, kNaN));
    checkInvalid(binomialTest(5, 10, 1.5));
    checkInvalid(binomialTest(5, 10, -0.1));
}

TEST_CASE("t-test against an interval: a mean within the allowance passes, beyond it is tested",
          "[stats]") {
    Summary s;
    s.n = 10000;
    s.variance = 1e-6; // standard error 1e-5
    s.standardError = 1e-5;
    const double exact = 1.0, allowance = 4e-4;
    // Within the allowance but 30 standard errors from the exact value: tTest alone rejects,
    // which put "p < α" on a passing line; against the interval the verdict is a pass.
    s.mean = exact + 3e-4;
    REQUIRE_FALSE(judge(tTest(s, exact), 1e-6).pass);
    const HypothesisTest in = tTestWithin(s, exact, allowance);
    CHECK(in.valid);
    CHECK(in.statistic == 0.0);
    CHECK(in.p == 1.0);
    const Verdict pass = judge(in, 1e-6);
    CHECK(pass.pass);
    CHECK(pass.text.find("< α") == std::string::npos);
    CHECK(pass.text.find("beyond 1 ± 4.00e-4") != std::string::npos);
    // Beyond the allowance by 10 standard errors, on either side: rejected, and it says so.
    for (double sign : {1.0, -1.0}) {
        s.mean = exact + sign * (allowance + 1e-4);
        const HypothesisTest out = tTestWithin(s, exact, allowance);
        CHECK(out.statistic == Approx(sign * 10.0).epsilon(1e-9));
        const Verdict fail = judge(out, 1e-6);
        CHECK_FALSE(fail.pass);
        CHECK(fail.text.find("< α") != std::string::npos);
    }
    // No allowance: the plain t-test.
    s.mean = exact + 2e-5;
    CHECK(tTestWithin(s, exact, 0.0).statistic == Approx(tTest(s, exact).statistic));
    // Bad allowances and bad samples are invalid, never a pass.
    CHECK_FALSE(tTestWithin(s, exact, -1.0).valid);
    CHECK_FALSE(tTestWithin(s, exact, kNaN).valid);
    CHECK_FALSE(tTestWithin(s, kInf, 1.0).valid);
    Summary bad = s;
    bad.nonFinite = 3;
    CHECK_FALSE(tTestWithin(bad, exact, allowance).valid);
}

TEST_CASE("empirical Bernstein bound: valid for a rare-hit law, and has power", "[stats]") {
    // Bernoulli(0.005) hits of weight 40: the kind of estimator a t-test misjudges. The bound is
    // conservative, so at α = 0.05 the failures of 2000 correct runs stay far below 2000·0.05 =
    // 100 (none, with this fixed seed); a bound whose rate exceeded α would fail here.
    mc::Rng rng(91, 7);
    const double weight = 40.0, rate = 0.005, mean = weight * rate;
    auto run = [&](double hitRate) {
        std::vector<double> v(5000);
        for (double& x : v)
            x = rng.uniform() < hitRate ? weight : 0.0;
        return v;
    };
    int failures = 0;
    for (int k = 0; k < 2000; ++k) {
        const std::vector<double> v = run(rate);
        const HypothesisTest h = empiricalBernsteinTest(summarize(v), mean, weight, 0.0, weight);
        REQUIRE(h.valid);
        failures += h.p < 0.05;
    }
    CHECK(failures <= 100);
    // Four times the hits (100 expected against 25) are rejected at α = 1e-3 in most runs: the
    // bound pays for its validity with power, so the labs give it many samples. (97 of 100
    // with this fixed seed.)
    int rejected = 0;
    for (int k = 0; k < 100; ++k) {
        const std::vector<double> v = run(4 * rate);
        rejected += empiricalBernsteinTest(summarize(v), mean, weight, 0.0, weight).p < 1e-3;
    }
    CHECK(rejected >= 80);
}

TEST_CASE("empirical Bernstein bound: one-sided, and invalid outside its range", "[stats]") {
    std::vector<double> v(1000, 0.0);
    for (std::size_t i = 0; i < v.size(); i += 2)
        v[i] = 1.0; // mean 0.5, s² ≈ 0.25
    const Summary s = summarize(v);
    CHECK(empiricalBernsteinTest(s, 0.3, 1.0, 0.0, 1.0, Tail::Less).p == 1.0);
    CHECK(empiricalBernsteinTest(s, 0.3, 1.0, 0.0, 1.0, Tail::Greater).p < 1e-6);
    CHECK(empiricalBernsteinTest(s, 0.5, 1.0, 0.0, 1.0).p == 1.0);
    const HypothesisTest outside = empiricalBernsteinTest(s, 0.5, 0.5, 0.0, 1.0);
    CHECK_FALSE(outside.valid);
    CHECK(outside.reason.find("outside [0, 0.5]") != std::string::npos);
    CHECK_FALSE(empiricalBernsteinTest(s, 0.5, 1.0, -0.1, 1.0).valid);
}
