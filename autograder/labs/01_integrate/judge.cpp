// Lab 1's tests: plain Monte Carlo integration of f(x) = exp(sin(3x²)) over [0, 1].
//
// Each test asks the probe for many independent estimates and compares them with what the
// mathematics says they must be: mean I (unbiased), variance σ²/N, RMSE ∝ N^-1/2, a standard
// error that matches the spread. Nothing depends on the order in which random numbers are drawn.

#include "core/estimator_checks.h"
#include "core/quadrature.h"
#include "labs/judges.h"
#include "mc/integrand.h"

#include <algorithm>
#include <cmath>

namespace mc::grade {

namespace {

const double kI = kLectureIntegral;
const double kSigma2 = kLectureVariance;

// (1/n) Σ f(i/n): the left Riemann sum a deterministic grid computes.
double leftRiemannSum(int n) {
    double sum = 0.0;
    for (int i = 0; i < n; ++i)
        sum += lectureIntegrand(double(i) / n);
    return sum / n;
}

const std::vector<MeanMistake>& meanMistakes() {
    static const double halfIntegralTo2 = 0.5 * integrate1D(lectureIntegrand, 0.0, 2.0, 256);
    static const std::vector<MeanMistake> mistakes = {
        {"divides the sum by n - 1 instead of n", [](int n) { return kI * n / (n - 1.0); }},
        {"divides the sum by n + 1 instead of n", [](int n) { return kI * n / (n + 1.0); }},
        {"samples x over the wrong interval: x = 2u covers [0, 2], not [0, 1]",
         [](int) { return halfIntegralTo2; }},
        {"a deterministic grid (x = i/n) instead of random samples", leftRiemannSum},
    };
    return mistakes;
}

void unbiased(TestContext& ctx, TestResult& r) {
    checkUnbiased(ctx, r,
                  {"integrate", "integrate", kI, nullptr, meanMistakes(),
                   "the mean of many independent estimates is I = 1.77610 at every n",
                   "the mean of many independent estimates is not I = 1.77610 (biased)"});
}

void variance(TestContext& ctx, TestResult& r) {
    const int n = ctx.param("n"), reps = ctx.param("reps");
    ctx.run(probeArgs("integrate", n, reps, ctx.seed()));
    const std::vector<double>& e = ctx.values("estimates", std::size_t(reps));
    requireFinite(e, "estimates");
    Summary s = summarize(e);
    const double expected = kSigma2 / n;
    const double ratio = s.variance / expected;
    Verdicts v;
    if (s.variance == 0.0) {
        v.check(false,
                "all " + std::to_string(reps) +
                    " estimates are equal: the estimate does not depend on the random numbers",
                r.details);
        r.diagnosis = "a deterministic grid (x = i/n) instead of random samples";
    } else {
        Verdict t = judge(varianceLargeSampleTest(s, expected), ctx.alpha());
        v.check(t.pass,
                "variance of " + std::to_string(reps) + " estimates at n = " + std::to_string(n) +
                    ": " + num(s.variance) + " vs sigma^2/n = " + num(expected) + " (ratio " +
                    num(ratio) + "), " + t.text,
                r.details);
        if (!t.pass) {
            if (std::fabs(ratio - n) < 0.2 * n)
                r.diagnosis =
                    "one random number reused for every sample (variance sigma^2, not sigma^2/n)";
            else if (ratio > 1.0)
                r.diagnosis = "the estimate varies " + num(ratio) +
                              "x more than sigma^2/n: as if it used about n/" + num(ratio) +
                              " independent samples (samples correlated, reused, or fewer than n)";
            else
                r.diagnosis = "the estimate varies less than sigma^2/n allows: the samples are not "
                              "independent uniforms";
        }
    }
    r.status = v.passed ? Status::Passed : Status::Failed;
    r.summary =
        "variance of integrate(" + std::to_string(n) + ") is " + num(ratio) + " x sigma^2/n";
}

void convergence(TestContext& ctx, TestResult& r) {
    const std::vector<int> ns = ctx.spec().params.at("n").get<std::vector<int>>();
    const int reps = ctx.param("reps");
    std::vector<std::vector<double>> estimates;
    for (std::size_t k = 0; k < ns.size(); ++k) {
        ctx.run(probeArgs("integrate", ns[k], reps, ctx.seed() + k));
        estimates.push_back(ctx.values("estimates", std::size_t(reps)));
        requireFinite(estimates.back(), "estimates");
    }
    RmseSlope slope = fitRmseSlope(ns, estimates, kI);
    ctx.attachSvg(r, "rmse.svg", "RMSE of integrate(n) against n",
                  rmsePlotSvg(ns, slope, std::sqrt(kSigma2), -0.5, "integrate(n): RMSE against n"));
    for (std::size_t k = 0; k < ns.size(); ++k)
        r.details.push_back("      n = " + std::to_string(ns[k]) + ": RMSE " + num(slope.rmse[k]) +
                            " (sigma/sqrt(n) = " + num(std::sqrt(kSigma2 / ns[k])) + ")");
    Verdict t = judge(slopeTest(slope.fit, -0.5), ctx.alpha());
    Verdicts v;
    v.check(t.pass,
            "log-log slope of RMSE against n: " + num(slope.fit.slope) + " ± " +
                num(slope.fit.slopeSE) + " vs -0.5, " + t.text,
            r.details);
    r.status = v.passed ? Status::Passed : Status::Failed;
    r.summary = "RMSE falls as n^" + num(slope.fit.slope) + " (expected n^-0.5)";
    if (v.passed) return;
    // One number reused for all n samples: every estimate is f(U), whose RMSE is sigma at any n.
    bool rmseIsSigma = true;
    for (double e : slope.rmse)
        rmseIsSigma = rmseIsSigma && std::fabs(e / std::sqrt(kSigma2) - 1.0) < 0.2;
    if (std::fabs(slope.fit.slope + 1.0) < 0.15)
        r.diagnosis =
            "error falling as 1/n: a deterministic grid x = i/n (a Riemann sum), not Monte Carlo";
    else if (rmseIsSigma)
        r.diagnosis = "the error stays sigma at every n: one random number reused for every sample";
    else if (std::fabs(slope.fit.slope) < 0.15)
        r.diagnosis = "the error does not fall with n: a constant bias (see the unbiasedness test)";
}

void standardError(TestContext& ctx, TestResult& r) {
    const int n = ctx.param("n"), reps = ctx.param("reps");
    ctx.run(probeArgs("with_error", n, reps, ctx.seed()));
    const std::vector<double>& values = ctx.values("values", std::size_t(reps));
    const std::vector<double>& errors = ctx.values("errors", std::size_t(reps));
    requireFinite(values, "integrateWithError values");
    requireFinite(errors, "standard errors", "with n >= 2 the sample variance is finite");
    Verdicts v;
    Summary sv = summarize(values);
    Verdict unbiased = judge(tTest(sv, kI), ctx.alpha());
    v.check(unbiased.pass, "value: " + describeMean(sv, kI) + ", " + unbiased.text, r.details);

    std::vector<double> se2;
    for (double e : errors)
        se2.push_back(e * e);
    Summary s2 = summarize(se2);
    const double expected = kSigma2 / n;
    Verdict agree = judge(
        zTest(s2.mean, expected, s2.standardError > 0 ? s2.standardError : 1e-300), ctx.alpha());
    const double ratio = s2.mean / expected;
    v.check(agree.pass,
            "mean of standardError^2: " + num(s2.mean) + " vs sigma^2/n = " + num(expected) +
                " (ratio " + num(ratio) + "); observed variance of the values " + num(sv.variance) +
                ", " + agree.text,
            r.details);
    r.status = v.passed ? Status::Passed : Status::Failed;
    r.summary =
        "reported standard error^2 is " + num(ratio) + " x the true variance of the estimate";
    if (!agree.pass) {
        if (std::fabs(ratio - n) < 0.2 * n)
            r.diagnosis = "reports the sample standard deviation s, not s / sqrt(n)";
        else if (std::fabs(ratio - expected) < 0.3 * expected)
            r.diagnosis = "reports the variance s^2 / n, not its square root";
        else if (s2.mean == 0.0)
            r.diagnosis = "the standard error is always 0";
        else if (std::fabs(ratio - (n - 1.0) / n) < 3.0 * s2.standardError / expected)
            r.diagnosis = "the sample variance divides by n, not n - 1: s^2 is then biased low by "
                          "a factor (n - 1) / n";
    }
}

void usesGivenRng(TestContext& ctx, TestResult& r) {
    const int n = ctx.param("n");
    ctx.run({"repeat", "n=" + std::to_string(n), "seed=" + std::to_string(ctx.seed())});
    const std::vector<double>& same = ctx.values("same", 2);
    const std::vector<double>& other = ctx.values("other", 1);
    requireFinite(same, "estimates");
    requireFinite(other, "estimates");
    Verdicts v;
    v.check(same[0] == same[1],
            "two runs with the same seed: " + num(same[0]) + " and " + num(same[1]), r.details);
    v.check(other[0] != same[0], "a run with another seed: " + num(other[0]), r.details);
    r.status = v.passed ? Status::Passed : Status::Failed;
    r.summary = v.passed ? "same seed, same estimate; another seed, another estimate"
                         : "the estimate does not follow the generator it is given";
    if (same[0] != same[1])
        r.diagnosis = "uses a random source other than the rng argument (rand(), "
                      "std::random_device, a static generator)";
    else if (other[0] == same[0])
        r.diagnosis = "ignores the random numbers: a deterministic grid, or a generator of its own "
                      "with a fixed seed";
}

void efficiency(TestContext& ctx, TestResult& r) {
    const int n = ctx.param("n"), reps = ctx.param("reps"), rounds = ctx.param("rounds");
    const double minRatio = ctx.paramNumber("min_ratio");
    const std::string reference = ctx.referenceProbe();
    r.summary =
        "skipped: the reference solution is not part of this release (instructors grade it)";
    if (reference.empty()) {
        r.status = Status::Passed;
        r.maxScore = 0.0;
        return;
    }
    // Alternate student and reference runs, so that a busy machine slows both alike, and compare
    // the fastest round of each (CPU time): interference only ever adds time.
    double bestStudent = 1e300, bestReference = 1e300;
    std::vector<double> all, allRef;
    for (int k = 0; k < rounds; ++k) {
        ctx.run(probeArgs("integrate", n, reps, ctx.seed() + k));
        std::vector<double> e = ctx.values("estimates", std::size_t(reps));
        requireFinite(e, "estimates");
        double ts = ctx.values("seconds", 1)[0];
        ctx.runWith(reference, probeArgs("integrate", n, reps, ctx.seed() + 1000 + k));
        std::vector<double> er = ctx.values("estimates", std::size_t(reps));
        double tr = ctx.values("seconds", 1)[0];
        bestStudent = std::min(bestStudent, ts);
        bestReference = std::min(bestReference, tr);
        all.insert(all.end(), e.begin(), e.end());
        allRef.insert(allRef.end(), er.begin(), er.end());
    }
    const double speed =
        bestReference / std::max(bestStudent, 1e-9); // > 1: the student's is faster
    const double varStudent = summarize(all).variance, varReference = summarize(allRef).variance;
    const double ratio = varStudent > 0 ? speed * varReference / varStudent : 0.0;
    Verdicts v;
    v.check(ratio >= minRatio,
            "efficiency 1/(variance x time) relative to the reference: " + num(ratio) +
                " (needs >= " + num(minRatio) + "); CPU time per estimate, fastest round " +
                num(bestStudent / reps) + " s vs " + num(bestReference / reps) + " s; variance " +
                num(varStudent) + " vs " + num(varReference),
            r.details);
    r.status = v.passed ? Status::Passed : Status::Failed;
    r.summary = "efficiency " + num(ratio) + " x the reference's";
    if (!v.passed)
        r.diagnosis = speed < minRatio
                          ? "correct but slow: look for work repeated inside the loop"
                          : "correct but noisy: the estimate varies more than it should";
}

} // namespace

std::vector<TestDefinition> lab01Tests() {
    return {
        {"integrate_unbiased", checksPerEntry("n"), unbiased},
        {"integrate_variance", fixedChecks(1), variance},
        {"integrate_convergence", fixedChecks(1), convergence},
        {"standard_error", fixedChecks(2), standardError},
        {"uses_given_rng", fixedChecks(0), usesGivenRng},
        {"efficiency", fixedChecks(0), efficiency},
    };
}

} // namespace mc::grade
