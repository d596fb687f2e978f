// Lab 4's tests: the direct light from area lights at probe points whose exact answer is known
// (Lambert's polygon formula, occluders clipped out), its efficiency against the reference
// estimator's exact variance, and stress cases.

#include "core/estimator_checks.h"
#include "core/lab_registry.h"
#include "image/image_test.h"
#include "irradiance.h"
#include "mistakes.h"

#include <algorithm>
#include <cmath>

namespace mc::grade {

using namespace lab4cases;

namespace {

const char* kChannel[3] = {"R", "G", "B"};

std::vector<std::string> directArgs(int caseIndex, int samples, int reps, std::uint64_t seed) {
    return {"direct", "case=" + std::to_string(caseIndex), "samples=" + std::to_string(samples),
            "reps=" + std::to_string(reps), "seed=" + std::to_string(seed % (1ULL << 62))};
}

// The estimates of one case: reps × RGB, split by channel.
struct CaseRun {
    const ProbeCase* c = nullptr;
    Vec3 exact;
    Summary channel[3];
    double minimum = 0.0, maximum = 0.0; ///< over all channels and runs
    double mostShadowRays = 0.0;         ///< the most shadow rays one call traced
    std::string nonFinite;
};

CaseRun runCase(TestContext& ctx, const std::string& name, int samples, int reps,
                std::uint64_t seed, bool replay = true) {
    CaseRun run;
    const int index = caseIndex(name);
    run.c = &allCases()[std::size_t(index)];
    run.exact = exactRadiance(*run.c);
    ctx.run(directArgs(index, samples, reps, seed));
    const std::vector<double> e = ctx.values("estimates", 3 * std::size_t(reps));
    const std::vector<double>& rays = ctx.values("shadow_rays", std::size_t(reps));
    run.mostShadowRays = *std::max_element(rays.begin(), rays.end());
    // The contract leaves the draw order free: a fresh process must give the same answers for
    // a few of the same replicates (docs/autograder.md, "What the grader verifies itself").
    if (replay)
        ctx.replayInFreshChild(directArgs(index, samples, reps, seed), {{"estimates", 3}},
                               std::size_t(reps));
    run.nonFinite = describeNonFinite(e, "estimates");
    std::vector<double> channel[3];
    for (std::size_t i = 0; i < e.size(); ++i)
        channel[i % 3].push_back(e[i]);
    for (int k = 0; k < 3; ++k)
        run.channel[k] = summarize(channel[k]);
    run.minimum = *std::min_element(e.begin(), e.end());
    run.maximum = *std::max_element(e.begin(), e.end());
    return run;
}

std::string rgb(const Vec3& v) {
    return "(" + num(v.x) + ", " + num(v.y) + ", " + num(v.z) + ")";
}
Vec3 means(const CaseRun& run) {
    return {run.channel[0].mean, run.channel[1].mean, run.channel[2].mean};
}

// Whether the observed means fit `predicted` in every channel: within 6 standard errors, or a
// relative 1e-3 (the prediction's own quadrature error).
bool fits(const CaseRun& run, const Vec3& predicted) {
    for (int k = 0; k < 3; ++k) {
        const Summary& s = run.channel[k];
        double tolerance = 6.0 * s.standardError + 1e-3 * std::fabs(predicted[k]) + 1e-300;
        if (!(std::fabs(s.mean - predicted[k]) <= tolerance)) return false;
    }
    return true;
}

const mc::ShapeKind kKinds[3] = {mc::ShapeKind::Quad, mc::ShapeKind::Triangle, mc::ShapeKind::Disc};

const char* kindName(mc::ShapeKind kind) {
    return kind == mc::ShapeKind::Disc       ? "disc"
           : kind == mc::ShapeKind::Triangle ? "triangle"
                                             : "quad";
}

bool hasKind(const ProbeCase& c, mc::ShapeKind kind) {
    for (const LightSpec& l : c.lights)
        if (l.kind == kind) return true;
    return false;
}

// Runs beside a failed test's own, for its diagnosis only (they are not checks): one light of
// each kind seen from its front side, unoccluded, and from behind, where it is exactly 0. They let
// a diagnosis tell a fault of one kind of light, or of which side emits, from a fault of all.
struct Controls {
    std::vector<CaseRun> front, back; ///< in the order of kKinds
};

Controls runControls(TestContext& ctx, int samples, std::uint64_t seed) {
    const char* front[3] = {"quad_overhead", "triangle_overhead", "disc_overhead"};
    const char* back[3] = {"behind_light", "behind_triangle", "behind_disc"};
    Controls c;
    for (int k = 0; k < 3; ++k) {
        c.front.push_back(runCase(ctx, front[k], samples, 2000, seed + 2 * k, false));
        c.back.push_back(runCase(ctx, back[k], samples, 2000, seed + 2 * k + 1, false));
    }
    return c;
}

bool dark(const CaseRun& r) {
    return r.nonFinite.empty() && r.minimum == 0.0 && r.maximum == 0.0;
}

// A diagnosis of a failed test from its own runs and the controls: a catalogued mistake only when
// its predicted means fit every unoccluded run and the exact answer does not; otherwise where the
// evidence points (a kind of light, its sides, shadow rays), or "".
std::string diagnose(TestContext& ctx, const std::vector<CaseRun>& runs, int samples) {
    std::vector<const CaseRun*> usable, lit;
    for (const CaseRun& r : runs) {
        if (!r.c->exactKnown || !r.nonFinite.empty()) continue;
        if (r.minimum < 0.0)
            return "negative estimates: a cosine is not clamped at 0 (a light point below x's "
                   "horizon, or behind the light, must contribute nothing)";
        if (r.c->blockers.empty()) usable.push_back(&r);
        if (r.exact.x > 0.0) lit.push_back(&r);
    }
    const Controls controls = runControls(ctx, samples, ctx.seed() + 1000);
    // A kind of light dark from the front and lit from behind: its sides are swapped.
    std::string swapped;
    for (int k = 0; k < 3; ++k)
        if (dark(controls.front[k]) && controls.back[k].nonFinite.empty() &&
            controls.back[k].maximum > 0.0)
            swapped += std::string(swapped.empty() ? "" : ", ") + kindName(kKinds[k]);
    if (!swapped.empty())
        return "lights emit from their back side only (" + swapped +
               " lights: 0 seen from the front, lit from behind): cos θ′ = n_y·(−ω′) has the "
               "wrong sign, or the light's normal is reversed (the front side is along quad "
               "e₁ × e₂, triangle (p1 − p0) × (p2 − p0), the disc's normal)";
    bool allDark = !lit.empty(), controlsDark = true;
    for (const CaseRun* r : lit)
        allDark = allDark && dark(*r);
    for (const CaseRun& r : controls.front)
        controlsDark = controlsDark && dark(r);
    if (allDark && controlsDark)
        return "every shadow ray is blocked, or no sample is counted: every estimate is exactly 0, "
               "even of an unoccluded light seen from its front side (tMax = ∞ hits the light "
               "itself or what lies behind it; a ray starting below x's surface hits it)";
    // Shadows ignored: every occluded case gives the light it would get with nothing in the way.
    std::size_t occluded = 0, unshadowed = 0;
    bool shadowShows = false;
    for (const CaseRun& r : runs) {
        if (r.c->blockers.empty() || !r.c->exactKnown || !r.nonFinite.empty()) continue;
        ProbeCase open = *r.c;
        open.blockers.clear();
        ++occluded;
        unshadowed += fits(r, exactRadiance(open));
        shadowShows = shadowShows || !fits(r, r.exact);
    }
    if (occluded > 0 && unshadowed == occluded && shadowShows)
        return "shadows ignored: every case with a blocker gets the light it would get with "
               "nothing in the way (the umbra is lit); trace the shadow ray and use its answer";
    // The controls join the evidence, each case once.
    auto alreadyRun = [&](const CaseRun& control) {
        return std::any_of(runs.begin(), runs.end(),
                           [&](const CaseRun& r) { return r.c == control.c; });
    };
    for (const std::vector<CaseRun>* side : {&controls.front, &controls.back})
        for (const CaseRun& r : *side)
            if (!alreadyRun(r)) usable.push_back(&r);
    for (const lab4cases::MeanMistake& m : meanMistakes()) {
        bool all = !usable.empty(), distinguishes = false;
        for (const CaseRun* r : usable) {
            Vec3 predicted = m.mean(*r->c);
            all = all && fits(*r, predicted);
            distinguishes = distinguishes || !fits(*r, r->exact);
        }
        if (all && distinguishes) return m.description;
    }
    // When the simplest case of one kind of light (its front control) is off, and every case
    // without that kind is right, the fault is in sampling that kind (acne would show at every
    // light): say so, in numbers, rather than name a mistake.
    for (int k = 0; k < 3; ++k) {
        const mc::ShapeKind kind = kKinds[k];
        if (fits(controls.front[k], controls.front[k].exact)) continue;
        std::size_t withOff = 0, with = 0, without = 0, withoutOff = 0, withDark = 0;
        std::string first;
        for (const CaseRun* r : usable) {
            if (!(r->exact.x > 0.0)) continue;
            const bool has = hasKind(*r->c, kind), off = !fits(*r, r->exact);
            (has ? with : without) += 1;
            if (has && off && withOff++ == 0)
                first = r->c->name + ": mean/exact " + num(r->channel[0].mean / r->exact.x);
            if (has && off && dark(*r)) ++withDark;
            if (!has && off) ++withoutOff;
        }
        if (without > 0 && withoutOff == 0) {
            const std::string name = kindName(kind);
            const bool allDarkHere = withDark == withOff;
            return "wrong only where a " + name + " light is sampled: " + std::to_string(withOff) +
                   " of " + std::to_string(with) + " cases with one are off (" + first +
                   (allDarkHere ? "; every one exactly 0" : "") + "), all " +
                   std::to_string(without) +
                   " without one are right; look at the points sampled on the " + name +
                   " (the map of u, or the frame about its normal)" +
                   (allDarkHere ? " and at which side of it emits" : "");
        }
    }
    // Light lost at random, never gained: shadow rays that sometimes hit the surface they leave
    // or the light they aim at.
    bool neverGained = !usable.empty(), someLost = false;
    for (const CaseRun* r : usable) {
        const Summary& s = r->channel[0];
        neverGained = neverGained && s.mean <= r->exact.x + 6.0 * s.standardError;
        someLost = someLost || (!fits(*r, r->exact) && s.mean > 0.02 * r->exact.x);
    }
    if (neverGained && someLost)
        return "light lost at random: shadow rays hit the surface they leave or the light point "
               "they aim at (acne); leave x with mc::spawnRayTo(x.p, x.pError, x.n, y)";
    return "";
}

// One case of casesTest: its run and its checks.
void runCaseChecks(TestContext& ctx, TestResult& r, const std::string& name, int samples, int reps,
                   std::uint64_t seed, Verdicts& v, std::vector<CaseRun>& runs) {
    runs.push_back(runCase(ctx, name, samples, reps, seed));
    const CaseRun& run = runs.back();
    const std::string where = name + " (" + std::to_string(samples) + " light samples, " +
                              std::to_string(reps) + " runs): ";
    if (!run.nonFinite.empty()) {
        v.check(false, where + run.nonFinite, r.details);
        return;
    }
    if (!run.c->exactKnown) {
        v.check(run.minimum >= 0.0,
                where + "finite, smallest " + atLeastText(run.minimum, 0.0) + "; mean " +
                    rgb(means(run)),
                r.details);
        return;
    }
    for (int k = 0; k < 3; ++k) {
        const Summary& s = run.channel[k];
        const std::string label = where + kChannel[k] + " ";
        if (run.exact[k] == 0.0) {
            // Exactly 0 for a correct estimator: every sample has cos θ′ ≤ 0 or is blocked.
            v.check(run.minimum >= 0.0 && run.maximum <= 1e-12,
                    label + "estimates in [" + num(run.minimum) + ", " + num(run.maximum) +
                        "], expected exactly 0",
                    r.details);
            continue;
        }
        Verdict t = judge(tTest(s, run.exact[k]), ctx.alpha());
        v.check(t.pass, label + describeMean(s, run.exact[k]) + ", " + t.text, r.details);
    }
}

// Every case of params "cases": a t-test per channel of the mean against the exact answer, an
// exact comparison where the answer is exactly 0, finite and non-negative where it is unknown.
void casesTest(TestContext& ctx, TestResult& r, const std::string& passed,
               const std::string& failed) {
    const std::vector<std::string> names =
        ctx.spec().params.at("cases").get<std::vector<std::string>>();
    const int samples = ctx.param("samples"), reps = ctx.param("reps");
    Verdicts v;
    std::vector<CaseRun> runs;
    bool onlyScaledFail = true;
    for (std::size_t i = 0; i < names.size(); ++i) {
        const bool before = v.passed;
        v.passed = true;
        runCaseChecks(ctx, r, names[i], samples, reps, ctx.seed() + i, v, runs);
        const bool scaled = names[i].rfind("tiny_", 0) == 0 || names[i].rfind("huge_", 0) == 0;
        if (!v.passed && !scaled) onlyScaledFail = false;
        v.passed = v.passed && before;
    }
    r.status = v.passed ? Status::Passed : Status::Failed;
    r.summary = v.passed ? passed : failed;
    if (!v.passed) r.diagnosis = diagnose(ctx, runs, samples);
    if (!v.passed && r.diagnosis.empty() && onlyScaledFail)
        r.diagnosis = "right at ordinary scale, wrong in a scene a million times smaller or "
                      "larger: a fixed offset or epsilon (such as 1e-3) where the offset must "
                      "scale with the scene (mc::spawnRayTo)";
}

CheckCount threePerCase() {
    return [](const TestSpec& t) { return 3 * int(t.params.at("cases").size()); };
}

TestBody cases(const std::string& passed, const std::string& failed) {
    return [passed, failed](TestContext& ctx, TestResult& r) { casesTest(ctx, r, passed, failed); };
}

// The variance of one call at most max_ratio × the reference estimator's (k × k jittered area
// samples), exact by quadrature: a one-sided large-sample test per case and sample count.
void efficiency(TestContext& ctx, TestResult& r) {
    const std::vector<std::string> names =
        ctx.spec().params.at("cases").get<std::vector<std::string>>();
    const std::vector<int> counts = ctx.spec().params.at("samples").get<std::vector<int>>();
    const int reps = ctx.param("reps");
    const double maxRatio = ctx.paramNumber("max_ratio");
    Verdicts v;
    double worst = 0.0, worstIndependent = 0.0;
    std::size_t k = 0;
    std::vector<CaseRun> runs;
    bool biased = false;
    double overBudget = 0.0; ///< the most shadow rays of a call over the contract's budget
    for (const std::string& name : names) {
        for (int samples : counts) {
            const int side = int(std::lround(std::sqrt(double(samples))));
            runs.push_back(runCase(ctx, name, samples, reps, ctx.seed() + k++));
            const CaseRun& run = runs.back();
            biased = biased || !run.nonFinite.empty() || !fits(run, run.exact);
            const std::string where = name + " (" + std::to_string(samples) + " light samples, " +
                                      std::to_string(reps) + " runs): ";
            if (!run.nonFinite.empty()) {
                v.check(false, where + run.nonFinite, r.details);
                continue;
            }
            const ProbeCase& c = *run.c;
            // Variances compare at equal cost only: at most one shadow ray per light sample.
            const double budget = double(samples) * double(c.lights.size());
            v.check(run.mostShadowRays <= budget,
                    where + "at most " + num(budget) + " shadow rays a call (" +
                        std::to_string(samples) + " a light): traced up to " +
                        num(run.mostShadowRays),
                    r.details);
            overBudget = std::max(overBudget, run.mostShadowRays / budget);
            const double reference = jitteredVariance(c, side, 0);
            const double independent = jitteredVariance(c, 1, 0) / samples;
            const Summary& s = run.channel[0];
            const double ratio = s.variance / reference;
            Verdict t =
                judge(varianceLargeSampleTest(s, maxRatio * reference, Tail::Greater), ctx.alpha());
            v.check(t.pass,
                    where + "variance " + num(s.variance) + " = " + num(ratio) +
                        "x the reference's " + num(reference) + " (needs <= " + num(maxRatio) +
                        "x), " + t.text,
                    r.details);
            if (!t.pass && ratio > worst) {
                worst = ratio;
                worstIndependent = s.variance / independent;
            }
        }
    }
    r.status = v.passed ? Status::Passed : Status::Failed;
    r.summary = v.passed ? "as little noise as k x k jittered samples of the light's area"
                         : "correct but noisy: up to " + num(worst) +
                               "x the variance of the reference estimator";
    if (!v.passed && overBudget > 1.0) {
        r.summary = "more light samples than asked: up to " + num(overBudget) +
                    "x the shadow rays the contract allows";
        r.diagnosis = "lightSamples is k², the number of points on each light (a k × k jittered "
                      "set, k = √lightSamples), each with at most one shadow ray";
    } else if (!v.passed && biased) {
        // Noise is only worth comparing for a correct estimate; say what is wrong instead.
        r.summary = "up to " + num(worst) +
                    "x the reference's variance, and biased: see the tests of the mean";
        r.diagnosis = diagnose(ctx, runs, counts.front());
    } else if (!v.passed) {
        if (std::fabs(worstIndependent - 1.0) < 0.3)
            r.diagnosis = "not stratified: the light samples are independent uniform points "
                          "(take them from lab2::jittered2D(k, k, rng))";
        else if (worstIndependent > 1.5)
            r.diagnosis = "much noisier than sampling the light's area: directions sampled over "
                          "the hemisphere (or another strategy) instead of points on the light?";
    }
}

} // namespace

static std::vector<TestDefinition> lab04Tests() {
    return {
        {"quad_light", threePerCase(),
         cases("the direct light from quad lights matches Lambert's formula",
               "the direct light from quad lights is biased")},
        {"triangle_light", threePerCase(),
         cases("the direct light from triangle lights matches Lambert's formula",
               "the direct light from triangle lights is biased")},
        {"disc_light", threePerCase(),
         cases("the direct light from disc lights matches the exact value",
               "the direct light from disc lights is biased")},
        {"back_side", threePerCase(),
         cases("a light's back side gives no light", "light from a light's back side")},
        {"several_lights", threePerCase(),
         cases("the lights' contributions add up", "several lights do not add up")},
        {"occlusion", threePerCase(),
         cases("umbra, penumbra and a ceiling behind the light are right", "shadows are wrong")},
        {"efficiency",
         [](const TestSpec& t) {
             return int(t.params.at("cases").size() * t.params.at("samples").size());
         },
         efficiency},
        {"images", imageChecks(), gradeImages},
        {"stress", threePerCase(),
         cases("finite and unbiased at every scale and grazing angle",
               "wrong or not finite at an extreme")},
    };
}

MCLAB_REGISTER_LAB("04_area_light", lab04Tests);

} // namespace mc::grade
