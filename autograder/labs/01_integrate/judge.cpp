// Lab 1's tests: plain Monte Carlo integration of f(x) = exp(sin(3x²)) over [0, 1].
//
// Each test asks the probe for many independent estimates and compares them with what the
// mathematics says they must be: mean I (unbiased), variance σ²/N, RMSE ∝ N^-1/2, a standard
// error that matches the spread. The statistics do not depend on the order in which random
// numbers are drawn; the replay does, as the contract fixes it (sample i is the i-th number the
// generator gives): for a random subset of each run's replicates the grader recomputes the
// estimate itself from the same generator, so values that were not computed by integrate() from
// the generator it was given fail (docs/autograder.md, "What the grader verifies itself").

#include "core/estimator_checks.h"
#include "core/lab_registry.h"
#include "core/quadrature.h"
#include "mc/integrand.h"
#include "mc/rng.h"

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

// The replay's tolerances, relative. A correct solution sums n <= 1e5 terms in [1/e, e] in some
// order (plainly, pairwise, Kahan, backwards): its rounding error is below n·2^-53 relative even
// in the worst case (1.1e-11 at n = 1e5), and a student's own f(x) differs from
// mc::lectureIntegrand by a few ulps. The sample variance loses about a factor 10 more when
// computed as (Σf² − n·F²)/(n − 1), since E[f²]/σ² is about 10. The tolerances are 90x those
// worst cases; a forged value is off by about σ/√n (6e-3 at n = 1e4), a million times more.
constexpr double kValueTolerance = 1e-9;
constexpr double kErrorTolerance = 1e-8;

// f(uᵢ) for the n numbers of replicate `stream`'s generator, or f(1 − uᵢ).
std::vector<double> samples(int n, std::uint64_t seed, std::uint64_t stream, bool flipped) {
    mc::Rng rng(seed, stream);
    std::vector<double> f(static_cast<std::size_t>(n));
    for (double& v : f) {
        const double u = rng.uniform();
        v = lectureIntegrand(flipped ? 1.0 - u : u);
    }
    return f;
}

double sum(const std::vector<double>& f) {
    double s = 0.0;
    for (double v : f)
        s += v;
    return s;
}

// s²: the two-pass sample variance with divisor n - 1 (0 for n < 2).
double sampleVariance(const std::vector<double>& f) {
    if (f.size() < 2) return 0.0;
    const double mean = sum(f) / double(f.size());
    double m2 = 0.0;
    for (double v : f)
        m2 += (v - mean) * (v - mean);
    return m2 / double(f.size() - 1);
}

void addIfFinite(Recomputed& out, const char* description, double value) {
    if (std::isfinite(value)) out.mistakes.emplace_back(description, value);
}

// What integrate(n, mc::Rng(seed, stream)) returns: (1/n) Σ f(uᵢ) (or with 1 − uᵢ, as uniform),
// and what the catalogued mistakes of the mean return from the same numbers.
Recomputed integrateReplay(int n, std::uint64_t seed, std::uint64_t stream) {
    const std::vector<double> f = samples(n, seed, stream, false);
    const double total = sum(f);
    Recomputed out;
    out.conforming = {total / n, sum(samples(n, seed, stream, true)) / n};
    addIfFinite(out, "divides the sum by n - 1 instead of n", total / (n - 1.0));
    addIfFinite(out, "divides the sum by n + 1 instead of n", total / (n + 1.0));
    mc::Rng rng(seed, stream);
    double wide = 0.0, first = 0.0;
    for (int i = 0; i < n; ++i) {
        const double u = rng.uniform();
        wide += lectureIntegrand(2.0 * u);
        if (i == 0) first = lectureIntegrand(u);
    }
    addIfFinite(out, "samples x over the wrong interval: x = 2u covers [0, 2], not [0, 1]",
                wide / n);
    addIfFinite(out, "one random number reused for every sample", first);
    return out;
}

// What integrateWithError(n, mc::Rng(seed, stream)).standardError is: s/√n, and the catalogued
// mistakes of it.
Recomputed errorReplay(int n, std::uint64_t seed, std::uint64_t stream) {
    const double s2 = sampleVariance(samples(n, seed, stream, false));
    Recomputed out;
    out.conforming = {std::sqrt(s2 / n),
                      std::sqrt(sampleVariance(samples(n, seed, stream, true)) / n)};
    addIfFinite(out, "reports the sample standard deviation s, not s / sqrt(n)", std::sqrt(s2));
    addIfFinite(out, "reports the variance s^2 / n, not its square root", s2 / n);
    addIfFinite(out, "the sample variance divides by n, not n - 1",
                std::sqrt(s2 * (n - 1.0) / n / n));
    return out;
}

// The replay of a run of `probe integrate n=N reps=R seed=S`: replicate r is mc::Rng(S, r).
bool replayIntegrate(TestResult& r, const std::vector<double>& estimates, int n,
                     std::uint64_t seed) {
    return checkRecomputed(
        r, estimates, [n, seed](std::size_t k) { return integrateReplay(n, seed, k); },
        kValueTolerance, "integrate()", "(1/n) Σ f(uᵢ) of its first n numbers uᵢ");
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
                   "the mean of many independent estimates is not I = 1.77610 (biased)",
                   replayIntegrate});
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
        // Named only when the value is the grid's: a constant of another kind is described.
        const double grid = leftRiemannSum(n);
        if (std::fabs(s.mean - grid) <= 1e-9 * std::fabs(grid))
            r.diagnosis = "a deterministic grid (x = i/n) instead of random samples";
        else
            r.details.push_back("diagnosis: every estimate is " + exactText(s.mean) +
                                " (I = " + num(kI) + ", the grid x = i/n would give " + num(grid) +
                                "): the estimate does not use the random numbers");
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
    replayIntegrate(r, e, n, ctx.seed());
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
            "log-log slope of RMSE against n (" + std::to_string(ns.size()) + " values of n from " +
                std::to_string(ns.front()) + " to " + std::to_string(ns.back()) + ", " +
                std::to_string(reps) + " runs at each): " + num(slope.fit.slope) + " ± " +
                num(slope.fit.slopeSE) + " vs -0.5, " + t.text,
            r.details);
    r.status = v.passed ? Status::Passed : Status::Failed;
    r.summary = "RMSE falls as n^" + num(slope.fit.slope) + " (expected n^-0.5)";
    if (v.passed) {
        for (std::size_t k = 0; k < ns.size(); ++k)
            if (!replayIntegrate(r, estimates[k], ns[k], ctx.seed() + k)) break;
        return;
    }
    // One number reused for all n samples: every estimate is f(U), whose RMSE is sigma at any n.
    bool rmseIsSigma = true;
    for (double e : slope.rmse)
        rmseIsSigma = rmseIsSigma && std::fabs(e / std::sqrt(kSigma2) - 1.0) < 0.2;
    if (std::fabs(slope.fit.slope + 1.0) < 0.15)
        r.diagnosis =
            "error falling as 1/n: a deterministic grid x = i/n (a Riemann sum), not Monte Carlo";
    else if (rmseIsSigma)
        r.diagnosis = "the error stays sigma at every n: one random number reused for every sample";
    else if (std::fabs(slope.fit.slope) < 0.15) {
        // A constant bias only if the means are off I; an estimator that never varies and
        // returns I (to 1e-9) has no bias and no error to fall: describe it.
        bool constantAtI = true, biased = false;
        for (const std::vector<double>& e : estimates) {
            const Summary se = summarize(e);
            constantAtI = constantAtI && se.variance == 0.0 && std::fabs(se.mean - kI) <= 1e-9;
            biased = biased || std::fabs(se.mean - kI) > 6.0 * se.standardError + 1e-12;
        }
        if (constantAtI)
            r.details.push_back("diagnosis: every estimate at every n is I itself (variance 0): "
                                "the error does not fall because there is none to fall; the "
                                "estimate does not use the random numbers");
        else if (biased)
            r.diagnosis =
                "the error does not fall with n: a constant bias (see the unbiasedness test)";
    }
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
    const std::string counts = "n = " + std::to_string(n) + ", " + std::to_string(reps) + " runs: ";
    v.check(unbiased.pass, counts + "value: " + describeMean(sv, kI) + ", " + unbiased.text,
            r.details);

    std::vector<double> se2;
    for (double e : errors)
        se2.push_back(e * e);
    Summary s2 = summarize(se2);
    const double expected = kSigma2 / n;
    Verdict agree = judge(
        zTest(s2.mean, expected, s2.standardError > 0 ? s2.standardError : 1e-300), ctx.alpha());
    const double ratio = s2.mean / expected;
    v.check(agree.pass,
            counts + "mean of standardError^2: " + num(s2.mean) +
                " vs sigma^2/n = " + num(expected) + " (ratio " + num(ratio) +
                "); observed variance of the values " + num(sv.variance) + ", " + agree.text,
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
    // The value and its standard error come from the same n numbers, as integrate() uses them.
    const std::uint64_t seed = ctx.seed();
    if (checkRecomputed(
            r, values, [n, seed](std::size_t k) { return integrateReplay(n, seed, k); },
            kValueTolerance, "integrateWithError()", "(1/n) Σ f(uᵢ) of its first n numbers uᵢ"))
        checkRecomputed(
            r, errors, [n, seed](std::size_t k) { return errorReplay(n, seed, k); },
            kErrorTolerance, "integrateWithError()",
            "the standard error s/√n of the same n samples f(uᵢ)");
}

void usesGivenRng(TestContext& ctx, TestResult& r) {
    const int n = ctx.param("n");
    ctx.run({"repeat", "n=" + std::to_string(n), "seed=" + std::to_string(ctx.seed())});
    const std::vector<double>& same = ctx.values("same", 2);
    const std::vector<double>& other = ctx.values("other", 1);
    requireFinite(same, "estimates");
    requireFinite(other, "estimates");
    Verdicts v;
    const auto [first, second] = numPair(same[0], same[1]);
    v.check(same[0] == same[1],
            "two runs of integrate(" + std::to_string(n) + ") with the same seed: " + first +
                " and " + second,
            r.details);
    const auto [another, same0] = numPair(other[0], same[0]);
    v.check(other[0] != same[0],
            "a run with another seed: " + another + " (the seed's: " + same0 + ")", r.details);
    r.status = v.passed ? Status::Passed : Status::Failed;
    r.summary = v.passed ? "same seed, same estimate; another seed, another estimate"
                         : "the estimate does not follow the generator it is given";
    if (same[0] != same[1])
        r.diagnosis = "uses a random source other than the rng argument (rand(), "
                      "std::random_device, a static generator)";
    else if (other[0] == same[0])
        r.diagnosis = "ignores the random numbers: a deterministic grid, or a generator of its own "
                      "with a fixed seed";
    // All three, from mc::Rng(seed, 0) twice and mc::Rng(seed + 1, 0).
    const std::uint64_t seed = ctx.seed();
    checkRecomputed(
        r, {same[0], same[1], other[0]},
        [n, seed](std::size_t k) { return integrateReplay(n, k < 2 ? seed : seed + 1, 0); },
        kValueTolerance, "integrate()", "(1/n) Σ f(uᵢ) of its first n numbers uᵢ", 3);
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
    // CPU time as the kernel counted it for each probe process (measured here, never reported by
    // the child). Alternate student and reference runs, so that a busy machine slows both alike,
    // and compare the fastest round of each: interference only ever adds time. Each time includes
    // the process's start-up and the probe's own work, so the fastest run of the reference probe
    // with no replicates (reps=0: the same start-up, harness and sandbox) is subtracted from both:
    // a trusted baseline, not the student's, which student code could slow down on purpose.
    double bestStudent = 1e300, bestReference = 1e300, bestStartup = 1e300;
    std::vector<double> all, allRef;
    std::vector<std::vector<double>> roundEstimates;
    for (int k = 0; k < rounds; ++k) {
        ctx.run(probeArgs("integrate", n, reps, ctx.seed() + k));
        roundEstimates.push_back(ctx.values("estimates", std::size_t(reps)));
        requireFinite(roundEstimates.back(), "estimates");
        const double ts = ctx.lastCpuSeconds();
        ctx.runWith(reference, probeArgs("integrate", n, reps, ctx.seed() + 1000 + k));
        std::vector<double> er = ctx.values("estimates", std::size_t(reps));
        const double tr = ctx.lastCpuSeconds();
        ctx.runWith(reference, probeArgs("integrate", n, 0, ctx.seed()));
        if (!std::isfinite(ts) || !std::isfinite(tr) || !std::isfinite(ctx.lastCpuSeconds())) {
            // A sandbox without a cgroup: the kernel keeps no CPU total for the run.
            r.summary = "skipped: this machine cannot measure a sandboxed probe's CPU time (no "
                        "cgroup; mclab-grade --sandbox-status)";
            r.status = Status::Passed;
            r.maxScore = 0.0;
            return;
        }
        bestStartup = std::min(bestStartup, ctx.lastCpuSeconds());
        bestStudent = std::min(bestStudent, ts);
        bestReference = std::min(bestReference, tr);
        all.insert(all.end(), roundEstimates.back().begin(), roundEstimates.back().end());
        allRef.insert(allRef.end(), er.begin(), er.end());
    }
    r.details.push_back("      CPU time of the fastest round: your probe " + num(bestStudent) +
                        " s, the reference's " + num(bestReference) + " s, the reference probe " +
                        "with no replicates (start-up) " + num(bestStartup) + " s");
    // A floor of 1% of the reference's time: below it the measurement says nothing more.
    const double netReference = std::max(bestReference - bestStartup, 1e-6);
    bestStudent = std::max(bestStudent - bestStartup, 0.01 * netReference);
    bestReference = netReference;
    const double speed =
        bestReference / std::max(bestStudent, 1e-9); // > 1: the student's is faster
    const double varStudent = summarize(all).variance, varReference = summarize(allRef).variance;
    const double ratio = varStudent > 0 ? speed * varReference / varStudent : 0.0;
    Verdicts v;
    v.check(ratio >= minRatio,
            "efficiency 1/(variance x time) relative to the reference: " +
                atLeastText(ratio, minRatio) + ", over " + std::to_string(rounds) + " rounds of " +
                std::to_string(reps) + " runs at n = " + std::to_string(n) +
                "; CPU time per estimate (measured by the grader, start-up subtracted), fastest "
                "round " +
                num(bestStudent / reps) + " s vs " + num(bestReference / reps) + " s; variance " +
                num(varStudent) + " vs " + num(varReference),
            r.details);
    r.status = v.passed ? Status::Passed : Status::Failed;
    r.summary = "efficiency " + num(ratio) + " x the reference's";
    // A name only on evidence: "noisy" needs a variance measured above the reference's, "slow"
    // a time measured above it; an estimator that never varies is neither (the tests of the
    // mean say what it is).
    if (!v.passed) {
        if (varStudent == 0.0)
            r.details.push_back("      every estimate of every round is the same (variance 0): "
                                "efficiency is not defined for an estimator that does not vary");
        else if (speed < minRatio)
            r.diagnosis = "correct but slow: look for work repeated inside the loop";
        else if (varStudent > varReference)
            r.diagnosis = "the estimate varies " + num(varStudent / varReference) +
                          "x as much as the reference's";
    }
    for (int k = 0; k < rounds; ++k)
        if (!replayIntegrate(r, roundEstimates[std::size_t(k)], n, ctx.seed() + k)) break;
}

} // namespace

static std::vector<TestDefinition> lab01Tests() {
    return {
        {"integrate_unbiased", checksPerEntry("n"), unbiased},
        {"integrate_variance", fixedChecks(1), variance},
        {"integrate_convergence", fixedChecks(1), convergence},
        {"standard_error", fixedChecks(2), standardError},
        {"uses_given_rng", fixedChecks(0), usesGivenRng},
        {"efficiency", fixedChecks(0), efficiency, true},
    };
}

MCLAB_REGISTER_LAB("01_integrate", lab01Tests);

} // namespace mc::grade
