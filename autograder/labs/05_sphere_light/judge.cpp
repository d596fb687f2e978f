// Lab 5's tests: the three sphere-light estimators at probe points whose answer is known (the
// closed form π·Lₑ·sin²θmax·cos θc, quadrature where the horizon cuts the sphere, exactly 0
// inside the light), their variances against the exact ones, the cone helpers, images, and a
// stress grid.

#include "core/estimator_checks.h"
#include "core/lab_registry.h"
#include "exact.h"
#include "image/image_test.h"

#include <algorithm>
#include <cmath>

namespace mc::grade {

using namespace lab5cases;

namespace {

const char* kChannel[3] = {"R", "G", "B"};
const std::vector<std::string> kAllStrategies = {"naive", "area", "cone"};

std::string fn(const std::string& tag) {
    return tag == "naive"  ? "sphereLightNaive"
           : tag == "area" ? "sphereLightArea"
                           : "sphereLightCone";
}

struct CaseRun {
    const ProbeCase* c = nullptr;
    std::string strategy;
    Vec3 exact;
    Summary channel[3];
    double minimum = 0.0, maximum = 0.0;
    std::string nonFinite;
    int samples = 0, reps = 0;
};

// "overhead, sphereLightCone (4 samples a call, 10000 runs): ", the head of a check line.
std::string runHead(const CaseRun& run) {
    return run.c->name + ", " + fn(run.strategy) + " (" + std::to_string(run.samples) +
           " samples a call, " + std::to_string(run.reps) + " runs): ";
}

CaseRun runCase(TestContext& ctx, const std::string& name, const std::string& strategy, int samples,
                int reps, std::uint64_t seed) {
    CaseRun run;
    const int index = caseIndex(name);
    run.c = &allCases()[std::size_t(index)];
    run.strategy = strategy;
    run.samples = samples;
    run.reps = reps;
    run.exact = exactRadiance(*run.c);
    const std::vector<std::string> args{"direct",
                                        "case=" + std::to_string(index),
                                        "strategy=" + strategy,
                                        "samples=" + std::to_string(samples),
                                        "reps=" + std::to_string(reps),
                                        "seed=" + std::to_string(seed % (1ULL << 62))};
    ctx.run(args);
    const std::vector<double>& e = ctx.values("estimates", 3 * std::size_t(reps));
    // The contract leaves the draw order free: a fresh process must give the same answers for
    // a few of the same replicates (docs/autograder.md, "What the grader verifies itself").
    ctx.replayInFreshChild(args, {{"estimates", 3}}, std::size_t(reps));
    run.nonFinite = describeNonFinite(e, fn(strategy) + " estimates");
    std::vector<double> channel[3];
    for (std::size_t i = 0; i < e.size(); ++i)
        channel[i % 3].push_back(e[i]);
    for (int k = 0; k < 3; ++k)
        run.channel[k] = summarize(channel[k]);
    run.minimum = *std::min_element(e.begin(), e.end());
    run.maximum = *std::max_element(e.begin(), e.end());
    return run;
}

Vec3 means(const CaseRun& run) {
    return {run.channel[0].mean, run.channel[1].mean, run.channel[2].mean};
}
std::string rgb(const Vec3& v) {
    return "(" + num(v.x) + ", " + num(v.y) + ", " + num(v.z) + ")";
}

double oneMinusCosMax(const SphereLightSpec& l, const Vec3& x) {
    return double(exactOneMinusCosThetaMax(l.radius, glm::length(l.centre - x)));
}

// How far a correct mean may sit from the exact one beyond the t-test: the exact answer's
// quadrature error (1e-6 relative), and the most a double cos θmax can hold of 1 − cos θmax
// (2 ulps of 1 over 1 − cos θmax: 4e-4 relative at R/d = 1e-6), which the contract's double
// argument imposes on every implementation.
double tolerance(const ProbeCase& c, double exact) {
    double worst = 0.0;
    for (const SphereLightSpec& l : c.lights)
        worst = std::fmax(worst, 2.0 * 0x1p-53 / oneMinusCosMax(l, c.x));
    return (1e-6 + worst) * std::fabs(exact);
}

bool tTested(const ProbeCase& c, const std::string& strategy) {
    if (c.known != Known::Exact) return false;
    if (strategy == "naive") return c.naiveTestable;
    if (strategy == "area") return c.areaTestable;
    return true;
}

std::vector<std::string> strategiesOf(const TestSpec& t) {
    return t.params.contains("strategies")
               ? t.params.at("strategies").get<std::vector<std::string>>()
               : kAllStrategies;
}
int channelsOf(const TestSpec& t) {
    return t.params.contains("channels") ? t.params.at("channels").get<int>() : 3;
}

// The checks of one run. Returns nothing; records into v.
void checkRun(TestContext& ctx, TestResult& r, const CaseRun& run, int channels, Verdicts& v) {
    const ProbeCase& c = *run.c;
    const std::string where = runHead(run);
    if (!run.nonFinite.empty()) {
        v.check(false, where + run.nonFinite, r.details);
        return;
    }
    if (c.known == Known::Zero) {
        v.check(run.minimum >= 0.0 && run.maximum <= 1e-12,
                where + "estimates in [" + num(run.minimum) + ", " + num(run.maximum) +
                    "], expected exactly 0",
                r.details);
        return;
    }
    if (c.known == Known::Bounded) {
        const Summary& s = run.channel[0];
        const double bound = run.exact.x + 6.0 * s.standardError + 1e-12;
        v.check(run.minimum >= 0.0 && s.mean <= bound,
                where + "finite, smallest " + atLeastText(run.minimum, 0.0) + ", mean " +
                    atMostText(s.mean, bound) + ": the limit from outside the light, " +
                    num(run.exact.x) + ", plus 6 standard errors",
                r.details);
        return;
    }
    if (!tTested(c, run.strategy)) {
        v.check(run.minimum >= 0.0,
                where + "finite, smallest " + atLeastText(run.minimum, 0.0) + "; mean " +
                    rgb(means(run)) + " (not t-tested here: " +
                    (run.strategy == "naive"
                         ? "a uniform direction hits a light this small too rarely)"
                         : "area sampling's 1/r² weights are too heavy-tailed this close to a "
                           "large sphere)"),
                r.details);
        return;
    }
    for (int k = 0; k < channels; ++k) {
        const Summary& s = run.channel[k];
        const std::string label = where + kChannel[k] + " ";
        const double exact = run.exact[k];
        if (!(s.variance > 0.0)) {
            v.check(std::fabs(s.mean - exact) <= tolerance(c, exact),
                    label + "every estimate the same, " + describeMean(s, exact), r.details);
            continue;
        }
        // The naive estimator of a small light is a rare hit times a large weight: the mean of
        // 10^4 runs is far from normal, and the t-test's real false-failure rate there is far
        // above α. Where the law of one sample is known exactly (one light, nothing in the way),
        // a Chernoff bound from that law is the test instead: valid at α whatever its shape.
        // The exact answer is known to ± allowance only (the precision a double cos θmax allows):
        // the tests judge the distance beyond it, so that a mean within it passes with p = 1 and
        // the verdict is always the test's (a mean the test rejects never passes).
        const bool exactLaw = run.strategy == "naive" && naiveLawKnown(c);
        const double allowance = tolerance(c, exact);
        const double beyond = std::fmax(std::fabs(s.mean - exact) - allowance, 0.0);
        Verdict t =
            judge(exactLaw ? naiveMeanTest(c, k, exact + std::copysign(beyond, s.mean - exact), s.n,
                                           ctx.param("samples"))
                           : tTestWithin(s, exact, allowance),
                  ctx.alpha());
        v.check(t.pass,
                label + describeMean(s, exact) + " (± " + num(allowance, 2) +
                    " for the precision of a double cos θmax), " + t.text,
                r.details);
    }
}

// Whether the observed means fit `predicted` in every channel (6 standard errors, or 1e-3).
bool fits(const CaseRun& run, const Vec3& predicted) {
    for (int k = 0; k < 3; ++k) {
        const Summary& s = run.channel[k];
        double tol = 6.0 * s.standardError + 1e-3 * std::fabs(predicted[k]) + 1e-300;
        if (!(std::fabs(s.mean - predicted[k]) <= tol)) return false;
    }
    return true;
}

// Whether squareToCone is right as far as a name needs: its mean direction over 20000 u at
// cos θmax = 0.6 against the cone's (0, 0, (1 + cos θmax)/2), 8 standard errors. "" when it is;
// else what is off, in numbers. (Run only after a test failed: no false-failure cost.)
std::string coneEvidence(TestContext& ctx) {
    const std::size_t n = 20000, index = 2;
    const double cm = coneCosines()[index];
    try {
        ctx.run({"cone", "cos=" + std::to_string(index), "n=" + std::to_string(n),
                 "seed=" + std::to_string(ctx.seed() % (1ULL << 62))});
        const std::vector<double>& d = ctx.values("directions", 3 * n);
        const double want[3] = {0.0, 0.0, 0.5 * (1.0 + cm)};
        bool ok = true;
        std::string got;
        for (int c = 0; c < 3; ++c) {
            std::vector<double> comp;
            for (std::size_t i = 0; i < n; ++i)
                comp.push_back(d[3 * i + std::size_t(c)]);
            const Summary sc = summarize(comp);
            got += (c ? ", " : "") + num(sc.mean);
            ok = ok && std::fabs(sc.mean - want[c]) <= 8.0 * sc.standardError + 1e-12;
        }
        return ok ? ""
                  : "squareToCone's mean direction at cos θmax = " + num(cm) + " is (" + got +
                        "), the cone's is (0, 0, " + num(want[2]) + "): see cone_distribution";
    } catch (const ProbeFailure&) {
        return "squareToCone could not be evaluated";
    }
}

// The catalogued mistake that explains the failed runs, or "". `coneWrong`: what is off in
// squareToCone ("" when it is right); the cone estimator's mistakes are named only when it is.
std::string diagnose(const std::vector<CaseRun>& runs, const std::string& coneWrong = "") {
    for (const CaseRun& r : runs)
        if (r.nonFinite.empty() && r.minimum < 0.0)
            return "negative estimates: a cosine is not clamped at 0 (a direction below x's "
                   "horizon, or a point on the sphere's far half, must contribute nothing)";
    for (const CaseRun& r : runs) {
        if (r.c->known != Known::Zero || r.c->name != "inside") continue;
        if (!r.nonFinite.empty() && r.strategy == "cone")
            return "no fallback when x is inside the light: cos θmax of d < R is √(negative); "
                   "for d ≤ R use sphereLightArea's sampling";
        if (r.maximum > 1e-12)
            return "light from inside the sphere: back-facing samples counted (area sampling "
                   "counts the far half, cos θ′ ≤ 0, which must contribute nothing)";
    }
    // Per strategy, the usable runs: lights wholly above the horizon, nothing in the way.
    for (const std::string& strategy : kAllStrategies) {
        std::vector<const CaseRun*> usable;
        bool anyWrong = false;
        for (const CaseRun& r : runs) {
            if (r.strategy != strategy || !r.nonFinite.empty() || !tTested(*r.c, strategy) ||
                !r.c->blockers.empty() || r.c->quadLight)
                continue;
            bool above = true;
            for (const SphereLightSpec& l : r.c->lights)
                above = above && whollyAbove(r.c->x, r.c->n, l.centre, l.radius);
            if (!above) continue;
            usable.push_back(&r);
            anyWrong = anyWrong || !fits(r, r.exact);
        }
        if (usable.empty() || !anyWrong) continue;
        auto allFit = [&](const std::function<Vec3(const ProbeCase&)>& predict) {
            for (const CaseRun* r : usable)
                if (!fits(*r, predict(*r->c))) return false;
            return true;
        };
        auto perLight = [](const ProbeCase& c, const std::function<double(double)>& factor) {
            Vec3 sum(0.0);
            for (const SphereLightSpec& l : c.lights) {
                ProbeCase one = c;
                one.lights = {l};
                sum += exactRadiance(one) * factor(oneMinusCosMax(l, c.x));
            }
            return sum;
        };
        if (strategy == "cone" && !coneWrong.empty()) return coneWrong;
        if (strategy == "cone") {
            if (allFit([&](const ProbeCase& c) {
                    return perLight(c, [](double) { return 1.0 / kTwoPi; });
                }))
                return "conePdf is missing its 2π: the cone's solid angle is 2π·(1 − cos θmax)";
            if (allFit([&](const ProbeCase& c) {
                    return perLight(c, [](double m) { return 1.0 / m; });
                }))
                return "conePdf is missing its (1 − cos θmax): the cone's solid angle is "
                       "2π·(1 − cos θmax), not 2π";
            // Right where the light lies on the normal, wrong where it does not.
            bool onAxisRight = false, offAxisWrong = false, onlyOffAxisWrong = true;
            for (const CaseRun* r : usable) {
                const Vec3 a = glm::normalize(r->c->lights[0].centre - r->c->x);
                const bool onAxis = glm::dot(a, r->c->n) > 1.0 - 1e-12;
                const bool ok = fits(*r, r->exact);
                onAxisRight = onAxisRight || (onAxis && ok);
                offAxisWrong = offAxisWrong || (!onAxis && !ok);
                onlyOffAxisWrong = onlyOffAxisWrong && (ok || !onAxis);
            }
            if (onAxisRight && offAxisWrong && onlyOffAxisWrong)
                return "the cone's axis does not point at the light's centre: right when the "
                       "light lies along the normal, wrong elsewhere (sample about (c − x)/d)";
        }
        if (strategy == "area" && allFit(areaWithoutSolidAngle))
            return "area samples not converted to solid angle: each counts Lₑ·cos θ·4πR² "
                   "without cos θ′/r²";
    }
    return "";
}

// Every case of params "cases" with every strategy of params "strategies".
void casesTest(TestContext& ctx, TestResult& r, const std::string& passed,
               const std::string& failed) {
    const TestSpec& spec = ctx.spec();
    const std::vector<std::string> names = spec.params.at("cases").get<std::vector<std::string>>();
    const int samples = ctx.param("samples"), reps = ctx.param("reps");
    const int channels = channelsOf(spec);
    Verdicts v;
    std::vector<std::pair<std::string, std::string>> plan; // (strategy, case), in report order
    for (const std::string& strategy : strategiesOf(spec))
        for (const std::string& name : names)
            plan.emplace_back(strategy, name);
    std::vector<CaseRun> runs(plan.size());
    ctx.forEachCase(
        plan.size(),
        [&](TestContext& c, std::size_t k) {
            runs[k] = runCase(c, plan[k].second, plan[k].first, samples, reps, ctx.seed() + k);
        },
        [&](std::size_t k) { checkRun(ctx, r, runs[k], channels, v); });
    r.status = v.passed ? Status::Passed : Status::Failed;
    r.summary = v.passed ? passed : failed;
    if (!v.passed) {
        bool coneOff = false;
        for (const CaseRun& run : runs)
            coneOff = coneOff || (run.strategy == "cone" &&
                                  (!run.nonFinite.empty() ||
                                   (run.c->known == Known::Exact && !fits(run, run.exact))));
        r.diagnosis = diagnose(runs, coneOff ? coneEvidence(ctx) : "");
    }
}

CheckCount casesChecks() {
    return [](const TestSpec& t) {
        int n = 0;
        for (const std::string& name : t.params.at("cases").get<std::vector<std::string>>())
            for (const std::string& s : strategiesOf(t))
                if (tTested(allCases()[std::size_t(caseIndex(name))], s)) n += channelsOf(t);
        return n;
    };
}

TestBody cases(const std::string& passed, const std::string& failed) {
    return [passed, failed](TestContext& ctx, TestResult& r) { casesTest(ctx, r, passed, failed); };
}

// The variance ordering naive > area > explicit: naive and area at most max_ratio × their exact
// variances, explicit below area's, by one-sided large-sample tests per case and strategy. The
// exact variances are ordered with a margin over max_ratio (test_exact.cpp).
void varianceTest(TestContext& ctx, TestResult& r) {
    const std::vector<std::string> names =
        ctx.spec().params.at("cases").get<std::vector<std::string>>();
    const int samples = ctx.param("samples"), reps = ctx.param("reps");
    const double maxRatio = ctx.paramNumber("max_ratio");
    Verdicts v;
    std::vector<CaseRun> runs;
    std::uint64_t k = 0;
    std::string worst;
    double worstRatio = 0.0;
    for (const std::string& name : names) {
        std::string ordering = name + ": variance of one call, ";
        for (const std::string& strategy : kAllStrategies) {
            runs.push_back(runCase(ctx, name, strategy, samples, reps, ctx.seed() + k++));
            const CaseRun& run = runs.back();
            const std::string where = runHead(run);
            if (!run.nonFinite.empty()) {
                v.check(false, where + run.nonFinite, r.details);
                continue;
            }
            const SampleVariances sv = sampleVariances(*run.c, 0);
            // Naive and area: at most maxRatio × their own exact variance. Explicit: below the
            // area strategy's exact variance (any unbiased way of sampling directions inside the
            // cone qualifies, e.g. the lecture's disc facing x; their variances differ).
            const bool cone = strategy == "cone";
            const double exact = (strategy == "naive" ? sv.naive
                                  : cone              ? sv.cone
                                                      : sv.area) /
                                 samples;
            const double bound = cone ? sv.area / samples : maxRatio * exact;
            const Summary& s = run.channel[0];
            const double ratio = s.variance / exact;
            Verdict t = judge(varianceLargeSampleTest(s, bound, Tail::Greater), ctx.alpha());
            v.check(t.pass,
                    where + "variance " + num(s.variance) + " = " + num(ratio) +
                        "x the strategy's exact " + num(exact) + " (needs <= " +
                        (cone ? "the area strategy's " + num(bound) : num(maxRatio) + "x") + "), " +
                        t.text,
                    r.details);
            ordering += strategy + " " + num(s.variance) + (strategy == "cone" ? "" : " > ");
            if (!t.pass && s.variance / bound > worstRatio) {
                worstRatio = s.variance / bound;
                worst = fn(strategy);
            }
        }
        r.details.push_back("      " + ordering);
    }
    r.status = v.passed ? Status::Passed : Status::Failed;
    r.summary = v.passed ? "each strategy is as noisy as it should be: naive > area > cone"
                : worst.empty()
                    ? "the variances are not as they should be (see the checks)"
                    : worst + " is up to " + num(worstRatio) + "x noisier than its bound allows";
    if (!v.passed) {
        r.diagnosis = diagnose(runs);
        if (!r.diagnosis.empty()) r.summary += ", and biased: see the tests of the mean";
    }
}

// Which of the cone's two laws is off, from its cells (bins × phiBins inside, one outside): cos θ
// (uniform on [cos θmax, 1]) and φ (uniform on [0, 2π)), each by its own chi-square test at α,
// with where its density is off the most. "" when neither marginal alone is off.
std::string offMarginals(const std::vector<double>& cells, int bins, int phiBins, double cosMax,
                         TestContext& ctx) {
    std::vector<double> cosCells(std::size_t(bins), 0.0), phiCells(std::size_t(phiBins), 0.0);
    double inside = 0.0;
    for (int a = 0; a < bins; ++a)
        for (int b = 0; b < phiBins; ++b) {
            const double o = cells[std::size_t(a * phiBins + b)];
            cosCells[std::size_t(a)] += o;
            phiCells[std::size_t(b)] += o;
            inside += o;
        }
    auto worst = [](const std::vector<double>& o, double each, int& at) {
        double ratio = 1.0;
        for (std::size_t k = 0; k < o.size(); ++k)
            if (std::fabs(o[k] / each - 1.0) > std::fabs(ratio - 1.0)) {
                ratio = o[k] / each;
                at = int(k);
            }
        return ratio;
    };
    std::string off;
    const double cosEach = inside / bins, phiEach = inside / phiBins;
    if (!judge(chiSquareGoodnessOfFit(cosCells, std::vector<double>(cosCells.size(), cosEach)),
               ctx.alpha())
             .pass) {
        int at = 0;
        const double ratio = worst(cosCells, cosEach, at);
        const double lo = 1.0 - (1.0 - cosMax) * (at + 1) / bins,
                     hi = 1.0 - (1.0 - cosMax) * at / bins;
        off = "cos θ is not uniform on [cos θmax, 1]: density " + num(ratio) +
              "x the uniform one for cos θ in [" + num(lo) + ", " + num(hi) +
              "] (cos θ = 1 − u.x·(1 − cos θmax))";
    }
    if (!judge(chiSquareGoodnessOfFit(phiCells, std::vector<double>(phiCells.size(), phiEach)),
               ctx.alpha())
             .pass) {
        int at = 0;
        const double ratio = worst(phiCells, phiEach, at);
        off += std::string(off.empty() ? "" : "; ") + "φ is not uniform on [0, 2π): density " +
               num(ratio) + "x the uniform one for φ in [" + num(kTwoPi * at / phiBins) + ", " +
               num(kTwoPi * (at + 1) / phiBins) + "] (φ = 2π·u.y)";
    }
    return off;
}

// squareToCone: χ² of (cos θ, φ) cells against the uniform density in the cone, per cone.
void coneDistribution(TestContext& ctx, TestResult& r) {
    const int n = ctx.param("n"), bins = ctx.param("cos_bins"), phiBins = ctx.param("phi_bins");
    Verdicts v;
    double longest = 0.0;  ///< the largest | |w| − 1 | of any cone
    std::string marginals; ///< which marginal law is off, at the first cone whose cells are
    for (std::size_t i = 0; i < coneCosines().size(); ++i) {
        const double cm = coneCosines()[i];
        const std::vector<std::string> args{
            "cone", "cos=" + std::to_string(i), "n=" + std::to_string(n),
            "seed=" + std::to_string((ctx.seed() + i) % (1ULL << 62))};
        ctx.run(args);
        const std::vector<double>& d = ctx.values("directions", 3 * std::size_t(n));
        ctx.replayInFreshChild(args, {{"directions", 3}}, std::size_t(n));
        const std::string where = "squareToCone(u, " + num(cm) + "): ";
        const std::string bad = describeNonFinite(d, "directions");
        if (!bad.empty()) {
            v.check(false, where + bad, r.details);
            continue;
        }
        // Cells of equal solid angle: bins × phiBins inside the cone, one outside it.
        std::vector<double> observed(std::size_t(bins * phiBins) + 1, 0.0),
            expected(observed.size(), double(n) / (bins * phiBins));
        expected.back() = 0.0;
        double worstLength = 0.0;
        const double width = 1.0 - cm;
        for (int k = 0; k < n; ++k) {
            const Vec3 w(d[3 * k], d[3 * k + 1], d[3 * k + 2]);
            worstLength = std::fmax(worstLength, std::fabs(glm::length(w) - 1.0));
            const double t = (1.0 - w.z) / width; // 0 on the axis, 1 on the rim
            if (!(t >= -1e-9 && t <= 1.0 + 1e-9)) {
                observed.back() += 1;
                continue;
            }
            const int a = std::clamp(int(t * bins), 0, bins - 1);
            double phi = std::atan2(w.y, w.x);
            if (phi < 0) phi += kTwoPi;
            const int b = std::clamp(int(phi / kTwoPi * phiBins), 0, phiBins - 1);
            observed[std::size_t(a * phiBins + b)] += 1;
        }
        v.check(worstLength <= 1e-9,
                where + "largest | |w| - 1 | = " + atMostText(worstLength, 1e-9), r.details);
        longest = std::fmax(longest, worstLength);
        const ChiSquareResult chi = chiSquareGoodnessOfFit(observed, expected);
        Verdict t = judge(chi, ctx.alpha());
        if (!t.pass && marginals.empty())
            marginals = offMarginals(observed, bins, phiBins, cm, ctx);
        v.check(t.pass,
                where + std::to_string(n) + " directions in " + std::to_string(bins) + " cos θ x " +
                    std::to_string(phiBins) + " φ cells, " + num(observed.back()) +
                    " outside the cone, " + t.text,
                r.details);
    }
    r.status = v.passed ? Status::Passed : Status::Failed;
    r.summary = v.passed ? "squareToCone is uniform in the cone"
                         : "squareToCone is not uniform "
                           "in the cone";
    if (v.passed) return;
    if (longest > 1e-9)
        r.diagnosis = "squareToCone's directions are not unit length (| |w| - 1 | up to " +
                      num(longest) + "): sin θ = √(1 − cos²θ)";
    else if (!marginals.empty())
        r.diagnosis = marginals;
}

// conePdf integrates to 1 over its cone: conePdf(c)·2π(1 − c) = 1.
void conePdfTest(TestContext& ctx, TestResult& r) {
    ctx.run({"cone_pdf"});
    const std::vector<double>& pdf = ctx.values("pdf", coneCosines().size());
    Verdicts v;
    double worst = 1.0;
    for (std::size_t i = 0; i < pdf.size(); ++i) {
        const double c = coneCosines()[i];
        const double integral = pdf[i] * kTwoPi * (1.0 - c);
        const bool ok = std::fabs(integral - 1.0) <= 1e-9;
        v.check(ok,
                "conePdf(" + num(c) + ") = " + numTo(pdf[i], 1e-10 * std::fabs(pdf[i])) +
                    ": integral over the cone " + withinText(integral, 1.0, 1e-9),
                r.details);
        if (!ok && std::fabs(integral - 1.0) > std::fabs(worst - 1.0)) worst = integral;
        if (!ok && !std::isfinite(integral)) worst = integral;
    }
    r.status = v.passed ? Status::Passed : Status::Failed;
    r.summary = v.passed ? "conePdf integrates to 1 over the cone"
                         : "conePdf does not integrate "
                           "to 1";
    if (!v.passed) {
        bool twoPi = true, oneMinus = true;
        for (std::size_t i = 0; i < pdf.size(); ++i) {
            const double c = coneCosines()[i], integral = pdf[i] * kTwoPi * (1.0 - c);
            twoPi = twoPi && std::fabs(integral / kTwoPi - 1.0) < 1e-6;
            oneMinus = oneMinus && std::fabs(integral / (1.0 - c) - 1.0) < 1e-6;
        }
        r.diagnosis = twoPi      ? "conePdf is missing its 2π: 1/(2π·(1 − cos θmax))"
                      : oneMinus ? "conePdf is missing its (1 − cos θmax): 1/(2π·(1 − cos θmax))"
                                 : "";
    }
}

// coneCosThetaMax within half an ulp of the exact value where R/d < 1e-4 (the best a double
// can do: 1 − cos θmax ≈ (R/d)²/2 keeps ~(R/d)²·2^52 of its ulps), 1e-9 relative elsewhere.
void cosThetaMaxTest(TestContext& ctx, TestResult& r) {
    ctx.run({"cos_max"});
    const std::vector<double>& cos = ctx.values("cos", precisionInputs().size());
    Verdicts v;
    bool tinyFailed = false, otherFailed = false;
    for (std::size_t i = 0; i < cos.size(); ++i) {
        const SizeInput& in = precisionInputs()[i];
        const long double exact = exactCosThetaMax(in.radius, in.distance);
        const double s = in.radius / in.distance;
        const long double err = std::fabs(static_cast<long double>(cos[i]) - exact);
        const bool tiny = s < 1e-4;
        const long double allowed =
            tiny ? 0.5L * 0x1p-53L * 1.02L + 1e-19L : 1e-9L * std::fabs(exact) + 1e-300L;
        const bool ok = std::isfinite(cos[i]) && err <= allowed;
        const long double oneMinus = exactOneMinusCosThetaMax(in.radius, in.distance);
        v.check(ok,
                "coneCosThetaMax(" + num(in.radius) + ", " + num(in.distance) +
                    "), R/d = " + num(s) + ": " +
                    (tiny
                         ? "relative error of 1 − cos θmax " +
                               atMostText(double(err / oneMinus), double(allowed / oneMinus)) +
                               ", half an ulp of cos θmax; of cos θmax " +
                               num(double(err / std::fabs(exact)))
                         : "relative error of 1 − cos θmax " + num(double(err / oneMinus)) +
                               ", of cos θmax " + atMostText(double(err / std::fabs(exact)), 1e-9)),
                r.details, {cos[i]});
        if (!ok) (tiny ? tinyFailed : otherFailed) = true;
    }
    r.status = v.passed ? Status::Passed : Status::Failed;
    r.summary = v.passed ? "coneCosThetaMax is as precise as a double allows, tiny spheres too"
                         : "coneCosThetaMax loses precision";
    if (tinyFailed && !otherFailed)
        r.diagnosis = "cos θmax from √(1 − sin²θmax): 1 − sin²θmax rounds before the root; use "
                      "1 − cos θmax = sin²θmax/(1 + cos θmax)";
}

} // namespace

static std::vector<TestDefinition> lab05Tests() {
    return {
        {"closed_form", casesChecks(),
         cases("all three estimators match π·Lₑ·sin²θmax·cos θc",
               "an estimator misses the closed form")},
        {"several_lights", casesChecks(),
         cases("sphere lights add up, quad lights are skipped", "several lights are wrong")},
        {"below_horizon", casesChecks(),
         cases("right when the horizon cuts the sphere", "wrong when the horizon cuts the sphere")},
        {"tiny_sphere", casesChecks(),
         cases("right for spheres with R/d = 1e-5 and 1e-6", "wrong for a tiny, far sphere")},
        {"on_and_inside", casesChecks(),
         cases("finite and right on, inside, just outside, below and behind a blocker",
               "wrong on or inside the light, or when it cannot be seen")},
        {"variance", [](const TestSpec& t) { return 3 * int(t.params.at("cases").size()); },
         varianceTest},
        {"cone_distribution", fixedChecks(int(coneCosines().size())), coneDistribution},
        {"cone_pdf", fixedChecks(0), conePdfTest},
        {"cos_theta_max", fixedChecks(0), cosThetaMaxTest},
        {"images", imageChecks(), gradeImages},
        {"stress", casesChecks(),
         cases("finite and unbiased from R/d = 1e-6 to 0.999, overhead to below the horizon",
               "wrong or not finite at an extreme")},
    };
}

MCLAB_REGISTER_LAB("05_sphere_light", lab05Tests);

} // namespace mc::grade
