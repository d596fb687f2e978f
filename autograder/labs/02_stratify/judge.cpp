// Lab 2's tests: jittered stratified integration, and the 2D jittered point set.
//
// The exact mean and variance of the jittered estimator are computed here by quadrature, stratum
// by stratum, so the statistics hold for any correct way of drawing the jitter. The replay then
// recomputes a random subset of each run's replicates from the generator they were given (the
// contract fixes which number each stratum takes), so values not computed by the student's
// functions from that generator fail (docs/autograder.md, "What the grader verifies itself").

#include "core/estimator_checks.h"
#include "core/lab_registry.h"
#include "core/quadrature.h"
#include "mc/integrand.h"
#include "mc/rng.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace mc::grade {

namespace {

const double kI = kLectureIntegral;

double f(double x) {
    return lectureIntegrand(x);
}

// Var of the jittered estimate with n strata: (1/n²) Σᵢ Var f((i+U)/n).
double jitteredVariance(int n) {
    double total = 0.0;
    for (int i = 0; i < n; ++i) {
        double a = double(i) / n, b = double(i + 1) / n;
        double m1 = n * integrate1D(f, a, b, 4);
        double m2 = n * integrate1D([](double x) { return f(x) * f(x); }, a, b, 4);
        total += m2 - m1 * m1;
    }
    return total / (double(n) * n);
}

// Var of (1/n) Σ f((i+U)/n) with ONE U shared by all strata (a randomly shifted grid).
double sharedJitterVariance(int n) {
    auto g = [n](double u) {
        double s = 0.0;
        for (int i = 0; i < n; ++i)
            s += f((i + u) / n);
        return s / n;
    };
    double m1 = integrate1D(g, 0.0, 1.0, 16);
    double m2 = integrate1D([&](double u) { return g(u) * g(u); }, 0.0, 1.0, 16);
    return m2 - m1 * m1;
}

// The replay's tolerance for the 1D estimate, relative: a correct solution sums n <= 1e5 terms in
// [1/e, e] in any order, with rounding below n·2^-53 relative (1.1e-11 at n = 1e5) even in the
// worst case, and (i + u)/n computed any way changes f by a few ulps. A forged estimate is off by
// about its own spread, 1.16·n^-1.5 (1.2e-6 at n = 1e4), a thousand times the tolerance.
constexpr double kValueTolerance = 1e-9;
// The 2D set's tolerance, absolute, on each jitter read back from a point as x·nx − i: a point
// (i + u)/nx carries a rounding error of about nx·2^-53 there (2e-15 at nx = 16); the generator's
// numbers are 2^-32 = 2.3e-10 apart.
constexpr double kJitterTolerance = 1e-12;

// What integrateStratified(n, mc::Rng(seed, stream)) returns: stratum i takes the i-th number
// (or, visiting the strata from the last, stratum n - 1 - i does), as (i + u)/n or (i + 1 - u)/n;
// and what the catalogued mistakes of the mean return from the same numbers.
Recomputed stratifiedReplay(int n, std::uint64_t seed, std::uint64_t stream) {
    mc::Rng rng(seed, stream);
    std::vector<double> u(static_cast<std::size_t>(n));
    for (double& v : u)
        v = rng.uniform();
    auto average = [&](auto x, int from, int to) {
        double sum = 0.0;
        for (int i = from; i < to; ++i)
            sum += f(x(i));
        return sum / n;
    };
    Recomputed out;
    for (bool reverse : {false, true})
        for (bool flip : {false, true})
            out.conforming.push_back(average(
                [&](int i) {
                    const double t = u[std::size_t(reverse ? n - 1 - i : i)];
                    return (i + (flip ? 1.0 - t : t)) / n;
                },
                0, n));
    const double plain = out.conforming[0];
    auto add = [&](const char* description, double value) {
        if (std::isfinite(value)) out.mistakes.emplace_back(description, value);
    };
    add("divides the sum by n - 1 instead of n", plain * n / (n - 1.0));
    add("divides the sum by n + 1 instead of n", plain * n / (n + 1.0));
    add("strata offset by half a cell: x = (i + 0.5 + u) / n runs past 1",
        average([&](int i) { return (i + 0.5 + u[std::size_t(i)]) / n; }, 0, n));
    add("a stratum skipped: the loop misses the last stratum (i < n - 1) but divides by n",
        average([&](int i) { return (i + u[std::size_t(i)]) / n; }, 0, n - 1));
    add("a stratum skipped: the loop starts at i = 1 but divides by n",
        average([&](int i) { return (i + u[std::size_t(i - 1)]) / n; }, 1, n));
    add("one random number reused for every stratum",
        average([&](int i) { return (i + u[0]) / n; }, 0, n));
    add("the midpoint rule x = (i + 0.5) / n (or another fixed grid) in place of a random jitter",
        average([&](int i) { return (i + 0.5) / n; }, 0, n));
    return out;
}

bool replayStratified(TestResult& r, const std::vector<double>& estimates, int n,
                      std::uint64_t seed) {
    return checkRecomputed(
        r, estimates, [n, seed](std::size_t k) { return stratifiedReplay(n, seed, k); },
        kValueTolerance, "integrateStratified()", "(1/n) Σ f((i + uᵢ)/n), uᵢ its i-th number,");
}

// The replay of jittered2D sets (a run with nx, ny, seed; set k drew from mc::Rng(seed, k)): the
// jitters read back from the points, x·nx − i and y·ny − j, must be the 2·nx·ny numbers the
// generator gave (in any order: the contract leaves the order of cells and coordinates free), or
// all of them 1 − u. For a test whose other checks passed; fails it on a mismatch.
void replayJittered(TestResult& r, const std::vector<double>& pts, int nx, int ny,
                    std::uint64_t seed, std::size_t sets) {
    if (r.status != Status::Passed) return;
    const std::size_t perSet = std::size_t(nx) * std::size_t(ny);
    if (pts.size() != 2 * perSet * sets) return; // a wrong count fails its own check
    const std::vector<std::size_t> chosen = replayPicks(sets, 32);
    for (std::size_t k : chosen) {
        std::vector<double> jitter, drawn, flipped, xs, ys;
        for (std::size_t p = 0; p < perSet; ++p) {
            const double x = pts[2 * (k * perSet + p)] * nx, y = pts[2 * (k * perSet + p) + 1] * ny;
            xs.push_back(x - std::floor(x));
            ys.push_back(y - std::floor(y));
        }
        jitter = xs;
        jitter.insert(jitter.end(), ys.begin(), ys.end());
        mc::Rng rng(seed, k);
        for (std::size_t i = 0; i < 2 * perSet; ++i) {
            drawn.push_back(rng.uniform());
            flipped.push_back(1.0 - drawn.back());
        }
        std::sort(jitter.begin(), jitter.end());
        std::sort(drawn.begin(), drawn.end());
        std::sort(flipped.begin(), flipped.end());
        auto same = [&](const std::vector<double>& want) {
            for (std::size_t i = 0; i < want.size(); ++i)
                if (!(std::fabs(jitter[i] - want[i]) <= kJitterTolerance)) return false;
            return true;
        };
        if (same(drawn) || same(flipped)) continue;
        r.status = Status::Failed;
        r.summary = "the values handed over are not what jittered2D() computes from the "
                    "generator it was given: the jitters of set " +
                    std::to_string(k) + " (x·nx − i and y·ny − j of its points) are not the " +
                    std::to_string(2 * perSet) + " numbers its generator gives";
        r.details.push_back(
            "FAIL  replay: the grader recomputed " + std::to_string(chosen.size()) + " of " +
            std::to_string(sets) + " sets (chosen after the answers came in), to " +
            num(kJitterTolerance) + " per jitter; set " + std::to_string(k) + " does not match");
        const bool centres = std::all_of(jitter.begin(), jitter.end(), [](double c) {
            return std::fabs(c - 0.5) <= kJitterTolerance;
        });
        if (centres)
            r.diagnosis = "every point at the cell centre: no jitter";
        else if (std::equal(xs.begin(), xs.end(), ys.begin()))
            r.diagnosis = "the same random number used for x and y: points on the cell's diagonal";
        else
            r.diagnosis = "the jitters are not the generator's numbers: jittered2D() uses a random "
                          "source other than the rng argument, draws other than one number per "
                          "coordinate, or computes something else from them";
        return;
    }
    r.details.push_back("ok    replay: the jitters of " + std::to_string(chosen.size()) + " of " +
                        std::to_string(sets) + " sets recomputed from their generators match to " +
                        num(kJitterTolerance));
}

std::vector<std::string> args(const char* command, std::map<std::string, long long> kv) {
    std::vector<std::string> a{command};
    for (const auto& [k, v] : kv)
        a.push_back(k + "=" + std::to_string(v));
    return a;
}

// The seed of a test's k-th run, as the probe is given it.
long long runSeed(const TestContext& ctx, std::size_t k) {
    return (long long)(ctx.seed() % (1ULL << 62)) + (long long)k;
}

const std::vector<MeanMistake>& meanMistakes() {
    static const std::vector<MeanMistake> mistakes = {
        {"divides the sum by n - 1 instead of n", [](int n) { return kI * n / (n - 1.0); }},
        {"divides the sum by n + 1 instead of n", [](int n) { return kI * n / (n + 1.0); }},
        {"strata offset by half a cell: x = (i + 0.5 + u) / n runs past 1",
         [](int n) { return integrate1D(f, 0.5 / n, 1.0 + 0.5 / n, 64); }},
        {"a stratum skipped: the loop misses the last stratum (i < n - 1) but divides by n",
         [](int n) { return integrate1D(f, 0.0, 1.0 - 1.0 / n, 64); }},
        {"a stratum skipped: the loop starts at i = 1 but divides by n",
         [](int n) { return integrate1D(f, 1.0 / n, 1.0, 64); }},
    };
    return mistakes;
}

void unbiased(TestContext& ctx, TestResult& r) {
    // A deterministic rule has zero spread: judge its error against the jittered spread.
    checkUnbiased(ctx, r,
                  {"stratified", "integrateStratified", kI,
                   [](int n) { return jitteredVariance(n) * 1e-6; }, meanMistakes(),
                   "the mean of many jittered estimates is I = 1.77610 at every n",
                   "the jittered estimate is biased", replayStratified});
}

void jittered(TestContext& ctx, TestResult& r) {
    const std::vector<int> ns = ctx.spec().params.at("n").get<std::vector<int>>();
    const int reps = ctx.param("reps");
    Verdicts v;
    std::vector<std::vector<double>> runs;
    for (std::size_t k = 0; k < ns.size(); ++k) {
        const int n = ns[k];
        ctx.run(args("stratified", {{"n", n}, {"reps", reps}, {"seed", runSeed(ctx, k)}}));
        const std::vector<double>& e = ctx.values("estimates", std::size_t(reps));
        requireFinite(e, "estimates");
        runs.push_back(e);
        Summary s = summarize(e);
        const double expected = jitteredVariance(n);
        if (s.variance == 0.0) {
            v.check(false,
                    "n = " + std::to_string(n) + ": all " + std::to_string(reps) +
                        " estimates are equal: no jitter",
                    r.details);
            r.diagnosis = "the midpoint rule x = (i + 0.5) / n (or another fixed grid) in place of "
                          "a random jitter";
            continue;
        }
        Verdict t = judge(varianceLargeSampleTest(s, expected), ctx.alpha());
        v.check(t.pass,
                "n = " + std::to_string(n) + ", " + std::to_string(reps) + " runs: variance " +
                    num(s.variance) + " vs jittered " + num(expected) + " (ratio " +
                    num(s.variance / expected) + "), " + t.text,
                r.details);
        if (!t.pass && r.diagnosis.empty()) {
            double shared = sharedJitterVariance(n);
            if (std::fabs(s.variance / shared - 1.0) < 0.25)
                r.diagnosis =
                    "one random number reused for every stratum: x = (i + u) / n with the same u "
                    "(variance " +
                    num(shared) + " predicted)";
        }
    }
    r.status = v.passed ? Status::Passed : Status::Failed;
    r.summary = v.passed
                    ? "the spread of the estimates is that of one independent jitter per stratum"
                    : "the spread of the estimates is not that of jittered sampling";
    for (std::size_t k = 0; k < runs.size(); ++k)
        if (!replayStratified(r, runs[k], ns[k], std::uint64_t(runSeed(ctx, k)))) break;
}

void convergence(TestContext& ctx, TestResult& r) {
    const std::vector<int> ns = ctx.spec().params.at("n").get<std::vector<int>>();
    const int reps = ctx.param("reps");
    const double maxSlope = ctx.paramNumber("max_slope"), factor = ctx.paramNumber("rmse_factor");
    const int nCheck = ctx.param("rmse_at_n");
    std::vector<std::vector<double>> estimates;
    for (std::size_t k = 0; k < ns.size(); ++k) {
        ctx.run(args("stratified", {{"n", ns[k]}, {"reps", reps}, {"seed", runSeed(ctx, k)}}));
        estimates.push_back(ctx.values("estimates", std::size_t(reps)));
        requireFinite(estimates.back(), "estimates");
    }
    RmseSlope slope = fitRmseSlope(ns, estimates, kI);
    ctx.attachSvg(r, "rmse.svg", "RMSE of integrateStratified(n) against n",
                  rmsePlotSvg(ns, slope, std::sqrt(kLectureDerivativeEnergy / 12.0), -1.5,
                              "integrateStratified(n): RMSE against n"));
    Verdicts v;
    v.check(slope.fit.valid && slope.fit.slope <= maxSlope,
            "log-log slope of RMSE against n (" + std::to_string(ns.size()) + " values of n from " +
                std::to_string(ns.front()) + " to " + std::to_string(ns.back()) + ", " +
                std::to_string(reps) + " runs at each): " + atMostText(slope.fit.slope, maxSlope) +
                ", ± " + num(slope.fit.slopeSE) + "; jittered sampling gives -1.5" +
                (slope.fit.valid ? "" : "; the fit is invalid: " + slope.fit.reason),
            r.details);
    const double theory =
        std::sqrt(kLectureDerivativeEnergy / 12.0) * std::pow(double(nCheck), -1.5);
    for (std::size_t k = 0; k < ns.size(); ++k) {
        if (ns[k] != nCheck) continue;
        double ratio = slope.rmse[k] / theory;
        v.check(
            ratio <= factor && ratio >= 1.0 / factor,
            "RMSE at n = " + std::to_string(nCheck) + " over " + std::to_string(reps) +
                " runs: " + num(slope.rmse[k]) + " vs 1.1612 n^-1.5 = " + num(theory) + " (ratio " +
                (ratio > factor ? atMostText(ratio, factor) : atLeastText(ratio, 1.0 / factor)) +
                ": within " + num(factor) + "x either way)",
            r.details);
    }
    r.status = v.passed ? Status::Passed : Status::Failed;
    r.summary = "RMSE falls as n^" + num(slope.fit.slope) + " (jittered: n^-1.5)";
    for (std::size_t k = 0; k < ns.size(); ++k)
        if (!replayStratified(r, estimates[k], ns[k], std::uint64_t(runSeed(ctx, k)))) break;
    if (v.passed) return;
    // A name only on evidence: both mistakes below are unbiased, so a mean far from I (a bias,
    // which also makes the error fall as 1/n once it dominates) rules them out; the shared
    // jitter must also show its own variance at every n.
    std::size_t biased = ns.size();
    double biasZ = 0.0;
    bool sharedVariance = true;
    for (std::size_t k = 0; k < ns.size(); ++k) {
        const Summary sk = summarize(estimates[k]);
        const double z = sk.standardError > 0 ? std::fabs(sk.mean - kI) / sk.standardError
                                              : (sk.mean == kI ? 0.0 : HUGE_VAL);
        if (z > 6.0 && biased == ns.size()) {
            biased = k;
            biasZ = z;
        }
        sharedVariance =
            sharedVariance && std::fabs(sk.variance / sharedJitterVariance(ns[k]) - 1.0) < 0.25;
    }
    if (biased < ns.size()) {
        const Summary sb = summarize(estimates[biased]);
        r.details.push_back(
            "diagnosis: the error is a bias, not noise: at n = " + std::to_string(ns[biased]) +
            " the mean is " + num(sb.mean) + ", off I by " + num(sb.mean - kI) + " (" + num(biasZ) +
            " standard errors; " + num((sb.mean - kI) / kI * 100.0) +
            "% of I): see stratified_unbiased");
    } else if (std::fabs(slope.fit.slope + 1.0) < 0.15 && sharedVariance) {
        r.diagnosis = "error falling as 1/n: one random number reused for every stratum (a "
                      "randomly shifted grid)";
    } else if (std::fabs(slope.fit.slope + 0.5) < 0.15) {
        r.diagnosis = "error falling as n^-1/2: plain Monte Carlo, the strata are not used";
    }
}

// Which cell each point lies in, for an nx × ny grid; counts per cell.
std::vector<int> cellCounts(const std::vector<double>& pts, std::size_t count, int nx, int ny) {
    std::vector<int> counts(std::size_t(nx) * std::size_t(ny), 0);
    for (std::size_t i = 0; i < count; ++i) {
        double x = pts[2 * i], y = pts[2 * i + 1];
        int cx = int(std::floor(x * nx)), cy = int(std::floor(y * ny));
        if (cx >= 0 && cx < nx && cy >= 0 && cy < ny) ++counts[std::size_t(cy) * nx + cx];
    }
    return counts;
}

// Whether the points are x = (j + u)/nx, y = (i + v)/ny for every j < ny and i < nx, once each:
// the right denominators with the loop indices swapped.
bool swappedIndices(const std::vector<double>& pts, std::size_t count, int nx, int ny) {
    std::vector<int> seen(std::size_t(nx) * std::size_t(ny), 0);
    for (std::size_t k = 0; k < count; ++k) {
        double j = std::floor(pts[2 * k] * nx), i = std::floor(pts[2 * k + 1] * ny);
        if (!(j >= 0 && j < ny && i >= 0 && i < nx)) return false;
        if (++seen[std::size_t(i) * ny + std::size_t(j)] > 1) return false;
    }
    return count == seen.size();
}

void cells(TestContext& ctx, TestResult& r) {
    const std::vector<std::vector<int>> grids =
        ctx.spec().params.at("grids").get<std::vector<std::vector<int>>>();
    struct Set {
        int nx, ny;
        std::vector<double> points;
    };
    std::vector<Set> sets;
    Verdicts v;
    for (const std::vector<int>& g : grids) {
        const int nx = g.at(0), ny = g.at(1);
        const std::string name = std::to_string(nx) + " x " + std::to_string(ny);
        ctx.run(
            args("jittered2d", {{"nx", nx}, {"ny", ny}, {"reps", 1}, {"seed", runSeed(ctx, 0)}}));
        const std::size_t size = std::size_t(ctx.values("sizes", 1)[0]);
        const std::vector<double>& pts = ctx.values("points");
        requireFinite(pts, "points");
        sets.push_back({nx, ny, pts});
        const std::size_t expected = std::size_t(nx) * std::size_t(ny);
        if (size != expected) {
            v.check(false,
                    name + ": " + std::to_string(size) +
                        " points, expected nx*ny = " + std::to_string(expected),
                    r.details);
            continue;
        }
        std::size_t outside = 0;
        for (double c : pts)
            outside += !(c >= 0.0 && c < 1.0);
        std::vector<int> counts = cellCounts(pts, size, nx, ny);
        int empty = 0, crowded = 0;
        for (int c : counts)
            empty += c == 0, crowded += c > 1;
        bool ok = outside == 0 && empty == 0;
        v.check(ok,
                name + ": " + std::to_string(size) + " points, " + std::to_string(outside) +
                    " coordinates outside [0,1), " + std::to_string(empty) + " empty cells, " +
                    std::to_string(crowded) + " cells with more than one point",
                r.details);
        if (!ok && nx != ny && r.diagnosis.empty()) {
            std::vector<int> swapped = cellCounts(pts, size, ny, nx);
            bool fitsSwapped =
                std::all_of(swapped.begin(), swapped.end(), [](int c) { return c == 1; });
            if (fitsSwapped)
                r.diagnosis = "rows and columns swapped: the points fill an ny x nx grid (x "
                              "divided by ny, y by nx)";
            else if (swappedIndices(pts, size, nx, ny))
                r.diagnosis =
                    "rows and columns swapped: x = (j + u) / nx with j running over ny rows, and "
                    "y = (i + v) / ny with i over nx columns";
        }
    }
    r.status = v.passed ? Status::Passed : Status::Failed;
    r.summary =
        v.passed ? "exactly one point in every cell, for every grid" : "not one point per cell";
    for (const Set& set : sets)
        replayJittered(r, set.points, set.nx, set.ny, std::uint64_t(runSeed(ctx, 0)), 1);
}

void withinCells(TestContext& ctx, TestResult& r) {
    const int nx = ctx.param("nx"), ny = ctx.param("ny"), reps = ctx.param("reps"),
              bins = ctx.param("bins");
    ctx.run(
        args("jittered2d", {{"nx", nx}, {"ny", ny}, {"reps", reps}, {"seed", runSeed(ctx, 0)}}));
    const std::vector<double>& sizes = ctx.values("sizes", std::size_t(reps));
    const std::vector<double>& pts = ctx.values("points");
    requireFinite(pts, "points");
    const std::size_t perSet = std::size_t(nx) * std::size_t(ny);
    for (double s : sizes)
        if (std::size_t(s) != perSet)
            throw ProbeFailure(Status::Failed,
                               "a set had " + num(s) +
                                   " points, expected nx*ny = " + std::to_string(perSet));
    // Histogram of the position within its cell, (x·nx mod 1, y·ny mod 1), over all points.
    std::vector<double> observed(std::size_t(bins) * std::size_t(bins), 0.0);
    const std::size_t points = pts.size() / 2;
    for (std::size_t i = 0; i < points; ++i) {
        double fx = pts[2 * i] * nx - std::floor(pts[2 * i] * nx);
        double fy = pts[2 * i + 1] * ny - std::floor(pts[2 * i + 1] * ny);
        int bx = std::min(bins - 1, int(fx * bins)), by = std::min(bins - 1, int(fy * bins));
        observed[std::size_t(by) * bins + bx] += 1.0;
    }
    std::vector<double> expected(observed.size(), double(points) / observed.size());
    ChiSquareResult chi = chiSquareGoodnessOfFit(observed, expected);
    Verdict t = judge(chi, ctx.alpha());
    Verdicts v;
    v.check(t.pass,
            "positions within their cells, " + std::to_string(points) + " points in " +
                std::to_string(bins) + " x " + std::to_string(bins) + " bins: " + t.text,
            r.details);
    r.status = v.passed ? Status::Passed : Status::Failed;
    r.summary = v.passed ? "points are uniform within their cells"
                         : "points are not uniform within their cells";
    if (!v.passed) {
        double diagonal = 0.0;
        for (int b = 0; b < bins; ++b)
            diagonal += observed[std::size_t(b) * bins + b];
        double maxBin = *std::max_element(observed.begin(), observed.end());
        if (maxBin > 0.9 * points)
            r.diagnosis = "every point at the same place in its cell (the cell centre?): no jitter";
        else if (diagonal > 0.9 * points)
            r.diagnosis = "the same random number used for x and y: points on the cell's diagonal";
    }
    replayJittered(r, pts, nx, ny, std::uint64_t(runSeed(ctx, 0)), std::size_t(reps));
}

} // namespace

static std::vector<TestDefinition> lab02Tests() {
    return {
        {"stratified_unbiased", checksPerEntry("n"), unbiased},
        {"stratified_jittered", checksPerEntry("n"), jittered},
        {"stratified_convergence", fixedChecks(0), convergence},
        {"jittered2d_cells", fixedChecks(0), cells},
        {"jittered2d_uniform", fixedChecks(1), withinCells},
    };
}

MCLAB_REGISTER_LAB("02_stratify", lab02Tests);

} // namespace mc::grade
