// Lab 7's tests: the power heuristic's values; light sampling's points, pdfs and the mean it
// gives; and each path tracer's mean in a furnace (every truncation depth has a closed form) and
// under direct light (Lambert's formula, or quadrature for a glossy floor). Every expected value
// comes from the mathematics (exact.h), never from the reference solution, and every mean is
// judged by a bound valid for any law on the range a conforming estimator keeps.

#include "core/estimator_checks.h"
#include "core/lab_registry.h"
#include "image/image_test.h"
#include "labs/05_sphere_light/exact.h"
#include "labs/07_path_tracing/exact.h"
#include "labs/07_path_tracing/mistake_means.h"

#include <algorithm>
#include <cmath>
#include <functional>

namespace mc::grade {

using namespace lab7;

namespace {

const char* kChannel[3] = {"R", "G", "B"};

std::string str(std::size_t v) {
    return std::to_string(v);
}
std::string arg(const char* key, std::uint64_t v) {
    return std::string(key) + "=" + std::to_string(v);
}
double channel(const Vec3& v, int k) {
    return k == 0 ? v.x : k == 1 ? v.y : v.z;
}

void finish(TestResult& r, const Verdicts& v, const std::string& passed,
            const std::string& failed) {
    r.status = v.passed ? Status::Passed : Status::Failed;
    r.summary = v.passed ? passed : failed;
}

std::uint64_t probeSeed(const TestContext& ctx) {
    return ctx.seed() % (1ULL << 62);
}

// ---------------------------------------------------------------------------------------------

void powerHeuristicTest(TestContext& ctx, TestResult& r) {
    ctx.run({"heuristic"});
    const std::vector<std::pair<double, double>> in = heuristicInputs();
    const std::vector<double>& w = ctx.values("weights", in.size());
    Verdicts v;
    std::size_t wrong = 0, balance = 0, distinguishing = 0, overflowed = 0;
    for (std::size_t i = 0; i < in.size(); ++i) {
        const auto [a, b] = in[i];
        const long double ratio = (long double)b / (long double)a;
        const double want = a > 0.0 ? double(1.0L / (1.0L + ratio * ratio)) : 0.0;
        const double bal = a > 0.0 ? double((long double)a / ((long double)a + b)) : 0.0;
        const bool ok = std::isfinite(w[i]) &&
                        std::fabs(w[i] - want) <= 1e-12 * std::max(want, 1e-300) + 1e-300;
        const bool large =
            std::max(a, b) > 1e100 || (std::max(a, b) > 0 && std::max(a, b) < 1e-100);
        if (!large && std::fabs(bal - want) > 1e-9) {
            ++distinguishing;
            balance += std::isfinite(w[i]) && std::fabs(w[i] - bal) <= 1e-12 * bal;
        } else if (large && !ok) {
            ++overflowed;
        }
        if (ok) continue;
        ++wrong;
        v.check(false,
                "powerHeuristic(" + num(a) + ", " + num(b) + ") = " + num(w[i]) + ", needs " +
                    num(want),
                r.details);
    }
    v.check(wrong == 0,
            str(in.size() - wrong) + " of " + str(in.size()) +
                " pairs give p_a²/(p_a² + p_b²) to 1e-12 (0 when p_a = 0), densities 1e-200 to "
                "1e200 included",
            r.details);
    // Named only on the evidence of every ordinary pair where the two heuristics differ.
    if (distinguishing > 0 && balance == distinguishing && r.diagnosis.empty())
        r.diagnosis = "the balance heuristic p_a/(p_a + p_b): the lab asks for the power "
                      "heuristic p_a²/(p_a² + p_b²)";
    else if (overflowed > 0 && wrong == overflowed && r.diagnosis.empty())
        r.diagnosis = "right for ordinary densities, wrong at 1e±200: the squares overflow or "
                      "underflow; divide by p_a first, 1/(1 + (p_b/p_a)²)";
    if (!r.diagnosis.empty()) r.details.push_back("diagnosis: " + r.diagnosis);
    finish(r, v, "p_a²/(p_a² + p_b²) at every pair, extremes included",
           "not the power heuristic at some pairs");
}

// ---------------------------------------------------------------------------------------------

// One light sample as the probe hands it over.
struct LightSampleView {
    bool ok;
    Vec3 y, ny, wi;
    double distance;
    Vec3 radiance;
    double pdf, light, pdfAtY;
};

LightSampleView sampleAt(const std::vector<double>& d, std::size_t i) {
    const double* p = d.data() + i * kLightSampleValues;
    return {p[0] != 0.0,
            {p[1], p[2], p[3]},
            {p[4], p[5], p[6]},
            {p[7], p[8], p[9]},
            p[10],
            {p[11], p[12], p[13]},
            p[14],
            p[15],
            p[16]};
}

// Where y is off the light's surface, or "" when it lies on it (to 1e-9 of the light's size).
std::string offTheLight(const Scene& scene, const Light& light, const Vec3& y) {
    const double tol = 1e-9;
    if (light.shape == ShapeKind::Sphere) {
        const Sphere& s = scene.spheres[light.shapeIndex];
        const double d = glm::length(y - s.center);
        return std::fabs(d - s.radius) <= tol * s.radius
                   ? ""
                   : "at distance " + num(d) + " from the centre, radius " + num(s.radius);
    }
    Vec3 origin, e1, e2;
    bool triangle = false;
    double size = 0.0;
    if (light.shape == ShapeKind::Quad) {
        const Quad& q = scene.quads[light.shapeIndex];
        origin = q.corner, e1 = q.edge1, e2 = q.edge2;
    } else if (light.shape == ShapeKind::Triangle) {
        const Triangle& t = scene.triangles[light.shapeIndex];
        origin = t.p0, e1 = t.p1 - t.p0, e2 = t.p2 - t.p0, triangle = true;
    } else {
        const Disc& d = scene.discs[light.shapeIndex];
        const double off = glm::dot(y - d.center, d.normal);
        const double radial = glm::length((y - d.center) - off * d.normal);
        if (std::fabs(off) > tol * d.radius) return "off the disc's plane by " + num(off);
        return radial <= d.radius * (1.0 + tol)
                   ? ""
                   : "outside the disc, " + num(radial) + " from its centre (radius " +
                         num(d.radius) + ")";
    }
    size = std::max(glm::length(e1), glm::length(e2));
    const Vec3 n = glm::cross(e1, e2);
    const Vec3 w = y - origin;
    const double off = glm::dot(w, glm::normalize(n));
    if (std::fabs(off) > tol * size) return "off the light's plane by " + num(off);
    const double s = glm::dot(glm::cross(w, e2), n) / glm::dot(n, n),
                 t = glm::dot(glm::cross(e1, w), n) / glm::dot(n, n);
    const bool inside = triangle ? s >= -tol && t >= -tol && s + t <= 1.0 + tol
                                 : s >= -tol && t >= -tol && s <= 1.0 + tol && t <= 1.0 + tol;
    return inside ? "" : "outside the light (edge coordinates " + num(s) + ", " + num(t) + ")";
}

// The solid-angle density the contract gives the direction from x to y on the light, its
// choice included (path_tracing.h: pmf·r²/(A·|cos θ′|), or the sphere's cone density).
double contractPdf(const Scene& scene, const Light& light, double pmf, const Vec3& x,
                   const Vec3& y) {
    if (light.shape == ShapeKind::Sphere) {
        const Sphere& s = scene.spheres[light.shapeIndex];
        const double d = glm::length(s.center - x);
        return pmf / (kTwoPi * double(lab5cases::exactOneMinusCosThetaMax(s.radius, d)));
    }
    const Vec3 n = planarLightNormal(scene, light);
    const Vec3 d = y - x;
    const double r2 = glm::dot(d, d), cosLight = std::fabs(glm::dot(n, d)) / std::sqrt(r2);
    return pmf * r2 / (scene.primitiveArea(light.primitive) * cosLight);
}

// Records a planar light sample's wrong pdf (ratio = its pdf / the contract's) against the two
// known mistakes' factors.
void notePlanarPdf(double ratio, const Vec3& lightNormal, const Vec3& x, const Vec3& y,
                   std::size_t& wrong, std::size_t& cosineMissing, std::size_t& areaMeasure) {
    const Vec3 d = x - y;
    const double r2 = glm::dot(d, d),
                 cosLight = std::fabs(glm::dot(lightNormal, d)) / std::sqrt(r2);
    ++wrong;
    cosineMissing += std::fabs(ratio - cosLight) <= 1e-6 * cosLight;
    areaMeasure += std::fabs(ratio - cosLight / r2) <= 1e-6 * cosLight / r2;
}

// Where x sees two lights or more from the front: the chi-square test of how often each was
// chosen against the power distribution (restricted to them). Appends to `line`; returns the
// diagnosis of a failure ("" when it passes or does not apply).
std::string checkChoice(TestContext& ctx, const Scene& scene, const std::vector<double>& pmf,
                        const Vec3& x, const std::vector<double>& chosen, std::string& line) {
    std::vector<std::size_t> front; // a sample of any other light may rightly be refused
    for (std::size_t l = 0; l < scene.lights.size(); ++l)
        if (seesFront(scene, scene.lights[l], x)) front.push_back(l);
    if (front.size() < 2) return "";
    double total = 0.0, mass = 0.0;
    for (std::size_t l : front)
        total += chosen[l], mass += pmf[l];
    if (!(total > 0.0)) return "";
    std::vector<double> observed, expected;
    for (std::size_t l : front) {
        observed.push_back(chosen[l]);
        expected.push_back(total * pmf[l] / mass);
    }
    const ChiSquareResult chi = chiSquareGoodnessOfFit(observed, expected);
    const Verdict verdict = judge(chi, ctx.alpha());
    std::string counts;
    for (std::size_t i = 0; i < front.size(); ++i)
        counts += (i ? ", " : "") + std::string("light ") + str(front[i]) + " " + num(observed[i]) +
                  " times (by power " + num(expected[i]) + ")";
    line += "; lights chosen " + counts + ": " + verdict.text;
    if (verdict.pass) return "";
    for (std::size_t i = 0; i < front.size(); ++i)
        if (observed[i] == total)
            return "one light always sampled: every sample took light " + str(front[i]) +
                   ", which has probability " + num(pmf[front[i]]) +
                   " by power; choose with lights.pick(uLight)";
    return "";
}

void lightSamplingTest(TestContext& ctx, TestResult& r) {
    const std::size_t n = std::size_t(ctx.param("samples"));
    Verdicts v;
    std::size_t badProbes = 0;
    // Planar-light samples whose pdf is wrong, and of those, how many are off by exactly the
    // factor of a known mistake: |cos θ′| (the cosine at the light forgotten) or |cos θ′|/r² (the
    // pdf left in area measure).
    std::size_t pdfWrong = 0, cosineMissing = 0, areaMeasure = 0;
    // Wrong samples, and of those, how many are right in every number but y's normal, which is
    // exactly minus the light's front normal (and the radiance, which may follow that normal).
    std::size_t samplesWrong = 0, normalReversed = 0;
    bool failedWithoutWrongSample = false; // a probe whose failure no sample explains
    std::string choiceProblem;
    for (std::size_t k = 0; k < lightProbes().size(); ++k) {
        const LightProbe& p = lightProbes()[k];
        const Scene scene = buildScene({p.name, p.scene});
        const std::vector<double> pmf = lightPmf(scene);
        std::vector<double> chosen(scene.lights.size(), 0.0);
        ctx.run({"lights", arg("probe", k), arg("n", n), arg("seed", probeSeed(ctx))});
        const std::vector<double>& d = ctx.values("samples", n * kLightSampleValues);
        std::string firstBad;
        std::size_t bad = 0, taken = 0;
        std::vector<double> contributions(n, 0.0);
        for (std::size_t i = 0; i < n; ++i) {
            const LightSampleView s = sampleAt(d, i);
            if (!s.ok) continue;
            ++taken;
            std::string why;
            const bool finite = isFinite(s.y) && isFinite(s.wi) && isFinite(s.radiance) &&
                                std::isfinite(s.distance) && std::isfinite(s.pdf) &&
                                std::isfinite(s.pdfAtY);
            if (!finite) {
                why = "a value is NaN or Inf";
            } else if (!(s.light >= 0.0) || !(s.light < double(scene.lights.size())) ||
                       s.light != std::floor(s.light)) {
                why = "light index " + num(s.light) + " is not one of the scene's " +
                      str(scene.lights.size()) + " lights";
            } else {
                const Light& light = scene.lights[std::size_t(s.light)];
                const Vec3 toY = s.y - p.x;
                const double dist = glm::length(toY);
                // From the light's own geometry: the normal the sample reports is checked, not
                // trusted.
                const bool front = seesFront(scene, light, p.x);
                const Vec3 normal = light.shape == ShapeKind::Sphere
                                        ? (s.y - scene.spheres[light.shapeIndex].center) /
                                              scene.spheres[light.shapeIndex].radius
                                        : planarLightNormal(scene, light);
                const double want = contractPdf(scene, light, pmf[std::size_t(s.light)], p.x, s.y);
                const std::string off = offTheLight(scene, light, s.y);
                const bool pdfOk = std::fabs(s.pdf - want) <= 1e-6 * want;
                if (!pdfOk && light.shape != ShapeKind::Sphere)
                    notePlanarPdf(s.pdf / want, normal, p.x, s.y, pdfWrong, cosineMissing,
                                  areaMeasure);
                const bool distanceOk = std::fabs(s.distance - dist) <= 1e-9 * dist,
                           wiOk = glm::length(s.wi - toY / dist) <= 1e-9,
                           normalOk = glm::length(s.ny - normal) <= 1e-6,
                           pdfAtYOk = std::fabs(s.pdfAtY - s.pdf) <= 1e-6 * s.pdf;
                const auto radianceIs = [&](bool lit) {
                    return glm::length(s.radiance - (lit ? light.radiance : Vec3(0.0))) <=
                           1e-12 * maxComponent(light.radiance);
                };
                const bool radianceOk = radianceIs(front);
                // The reversed normal's own radiance: the light as if its back were its front.
                const bool reversed = off.empty() && distanceOk && wiOk && pdfOk && pdfAtYOk &&
                                      glm::length(s.ny + normal) <= 1e-6 &&
                                      (radianceOk || radianceIs(!front));
                if (!off.empty())
                    why =
                        "y = " + num(s.y.x) + ", " + num(s.y.y) + ", " + num(s.y.z) + " is " + off;
                else if (!distanceOk)
                    why = "distance " + num(s.distance) + ", |y − x| = " + num(dist);
                else if (!wiOk)
                    why = "wi is not (y − x)/|y − x|";
                else if (!normalOk)
                    why = "y's normal is (" + num(s.ny.x) + ", " + num(s.ny.y) + ", " +
                          num(s.ny.z) + "), the light's front normal there is (" + num(normal.x) +
                          ", " + num(normal.y) + ", " + num(normal.z) + ")";
                else if (!radianceOk)
                    why = std::string("radiance ") + num(s.radiance.x) + ", " + num(s.radiance.y) +
                          ", " + num(s.radiance.z) +
                          (front ? ": x is on the light's front side"
                                 : ": x sees the light's back side, which is black");
                else if (!pdfOk)
                    why = "pdf " + num(s.pdf) +
                          ", the contract's pmf·r²/(A·|cos θ′|) (or cone density) is " + num(want) +
                          " (ratio " + num(s.pdf / want) + ")";
                else if (!pdfAtYOk)
                    why = "lightPdf at y gives " + num(s.pdfAtY) + ", sampleLight's pdf " +
                          num(s.pdf);
                normalReversed += !why.empty() && reversed;
                chosen[std::size_t(s.light)] += 1.0;
                // The estimate the sample gives, right or wrong, so the mean shows its effect.
                if (s.pdf > 0.0) {
                    const double cosI = std::max(0.0, glm::dot(p.n, s.wi));
                    contributions[i] = (s.radiance.x + s.radiance.y + s.radiance.z) * cosI / s.pdf;
                }
            }
            if (why.empty()) continue;
            ++samplesWrong;
            if (bad++ == 0) firstBad = "sample " + str(i) + ": " + why;
        }
        const double exact = exactLightMean(p), range = lightSampleRange(p);
        bool ok = bad == 0;
        std::string line = p.name + ": " + str(taken) + " of " + str(n) + " calls gave a sample";
        if (bad) line += ", " + str(bad) + " wrong (" + firstBad + ")";
        if (range == 0.0) {
            // x inside a sphere light or on a light's plane: no light reaches it.
            const bool none = std::all_of(contributions.begin(), contributions.end(),
                                          [](double c) { return c == 0.0; });
            ok = ok && none;
            line += none ? "; no light reaches x, and none was counted"
                         : "; light counted where none reaches x";
        } else {
            const double lo = *std::min_element(contributions.begin(), contributions.end()),
                         hi = *std::max_element(contributions.begin(), contributions.end());
            const Verdict mean =
                judge(empiricalBernsteinTest(summarize(contributions), exact, range, lo, hi),
                      ctx.alpha());
            ok = ok && mean.pass;
            line += "; mean of Lₑ·cos θ/pdf (RGB summed) " + mean.text;
        }
        if (const std::string problem = checkChoice(ctx, scene, pmf, p.x, chosen, line);
            !problem.empty()) {
            ok = false;
            if (choiceProblem.empty()) choiceProblem = problem;
        }
        if (!ok) ++badProbes;
        failedWithoutWrongSample = failedWithoutWrongSample || (!ok && bad == 0);
        v.check(ok, line, r.details);
    }
    if (pdfWrong > 0 && cosineMissing == pdfWrong)
        r.diagnosis = "the cosine at the light forgotten: every wrong pdf is pmf·r²/A, |cos θ′| "
                      "times the contract's pmf·r²/(A·|cos θ′|)";
    else if (pdfWrong > 0 && areaMeasure == pdfWrong)
        r.diagnosis = "the light's pdf left in area measure: every wrong pdf is pmf/A; in solid "
                      "angle it is pmf·r²/(A·|cos θ′|)";
    else if (samplesWrong > 0 && normalReversed == samplesWrong && !failedWithoutWrongSample)
        r.diagnosis = "the light sample's normal reversed: every wrong sample reports y's normal "
                      "as minus the light's front normal, and is right otherwise (scene.emitted() "
                      "then sees the light's back side, which sends nothing); report the front "
                      "normal";
    else if (!choiceProblem.empty())
        r.diagnosis = choiceProblem;
    if (!r.diagnosis.empty()) r.details.push_back("diagnosis: " + r.diagnosis);
    finish(r, v,
           "points on the lights, pdfs in solid angle with the choice by power, and an unbiased "
           "direct-light estimate at every probe",
           str(badProbes) + " of " + str(lightProbes().size()) + " probes wrong");
}

// ---------------------------------------------------------------------------------------------

// One case's estimates, per channel, for the verdict and for naming a mistake.
struct CaseResult {
    bool passed = false;
    Summary channels[3];
};

// Judges one case's estimates (R × RGB): per channel, finite and ≥ 0, and a mean that the
// empirical Bernstein bound on the conforming range accepts (one-sided on a capped value where
// no range exists). Adds a line per channel that fails, and its mean/exact ratio to `ratios`.
CaseResult judgeCase(TestContext& ctx, TestResult& r, Verdicts& v, const std::string& where,
                     const std::vector<double>& est, const Vec3& exact, const Vec3& range,
                     std::string& ratios) {
    const std::size_t reps = est.size() / 3;
    CaseResult result;
    result.passed = true;
    for (int k = 0; k < 3; ++k) {
        std::vector<double> x(reps);
        std::size_t nonFinite = 0, negative = 0;
        for (std::size_t i = 0; i < reps; ++i) {
            x[i] = est[3 * i + std::size_t(k)];
            nonFinite += !std::isfinite(x[i]);
            negative += std::isfinite(x[i]) && x[i] < 0.0;
        }
        const double want = channel(exact, k);
        std::string line = where + ", " + kChannel[k] + ": ";
        result.channels[k] = summarize(x);
        bool ok = nonFinite == 0 && negative == 0;
        if (!ok) {
            line += str(nonFinite) + " NaN or Inf and " + str(negative) + " negative values in " +
                    str(reps) + " calls";
        } else {
            double cap = channel(range, k);
            Tail tail = Tail::TwoSided;
            if (!std::isfinite(cap)) {
                cap = kFurnaceNeeTruncation * want;
                for (double& xi : x)
                    xi = std::min(xi, cap);
                tail = Tail::Greater;
            }
            const double lo = *std::min_element(x.begin(), x.end()),
                         hi = *std::max_element(x.begin(), x.end());
            const Verdict verdict =
                judge(empiricalBernsteinTest(summarize(x), want, cap, lo, hi, tail), ctx.alpha());
            ok = verdict.pass;
            line += verdict.text;
            if (tail == Tail::Greater)
                line += " (values capped at " + num(cap) + ": tested for too high only)";
            if (!ok)
                ratios += (ratios.empty() ? "" : "; ") + where + " " + kChannel[k] + " mean " +
                          num(result.channels[k].mean / want) + "× the exact value";
        }
        if (!ok) {
            result.passed = false;
            v.check(false, line, r.details);
        }
    }
    return result;
}

// A mistake whose mean is known at every case of a test (in closed form, or by quadrature from
// the contract): named only when the means fit it everywhere (within 6 standard errors, and the
// prediction's own error) while the exact values failed.
struct Prediction {
    Vec3 mean;
    double relativeError = 1e-9; ///< of the computation (quadrature, discretization)
};

struct PredictedMistake {
    const char* name;
    std::vector<Strategy> strategies; ///< the estimators it can be a mistake of
    /// Ways the same mistake can be made (its parameters: a heuristic, where roulette starts);
    /// the mistake is named when the means fit one of them at every case.
    int variants = 1;
    /// Its mean at a case for the strategy and variant; false when it has none there (then that
    /// variant is not named).
    std::function<bool(const PathCase&, Strategy, int, Prediction&)> mean;
    /// What the variant that fits was, appended to the name ("" for nothing).
    std::function<std::string(int)> which = [](int) { return std::string(); };
};

Vec3 furnaceTo(const PathCase& c, int depth) {
    PathCase d = c;
    d.maxDepth = std::max(depth, 0);
    return exactFurnace(d);
}

// The MIS mistakes' variants: which heuristic, and whether the lights are chosen by power or
// every light is sampled (both conform, and change the light density in the weights).
MisRule misVariant(Weight light, Weight bsdf, int variant) {
    return {light, bsdf, variant % 2 == 1};
}

// The furnace chain's discretization error allowed (exact.h: within 1e-3 of the limit).
constexpr double kFurnaceChainError = 2e-3;

// An MIS mean under a rule: by quadrature over the lights, or through the furnace's vertex
// chain.
bool misMean(const PathCase& c, const MisRule& rule, Prediction& p) {
    if (c.scene == SceneKind::Furnace) {
        p = {misFurnace(c, rule), kFurnaceChainError};
    } else {
        p = {misDirect(c, rule), 1e-6};
    }
    return true;
}

// Roulette from vertex 0 … 9: the deepest furnace case bounces 10 times.
constexpr int kRouletteStarts = 10;

const std::vector<PredictedMistake>& predictedMistakes() {
    static const std::vector<PredictedMistake> list{
        {"emission counted twice: by the light sample and again when the BSDF-sampled ray "
         "meets the light (next-event estimation counts emission on the camera ray only; MIS "
         "weights the two so they sum to 1)",
         {Strategy::Nee, Strategy::Mis},
         1,
         [](const PathCase& c, Strategy, int, Prediction& p) {
             const Vec3 exact = c.scene == SceneKind::Furnace ? exactFurnace(c) : exactDirect(c);
             p.mean = c.scene == SceneKind::Furnace ? 2.0 * exact - kFurnaceRadiance : 2.0 * exact;
             return true;
         }},
        {"one bounce too many: the camera ray's hit is vertex 0, and a path ends at vertex "
         "maxDepth (emission is collected at vertices 0 to maxDepth, light sampled at 0 to "
         "maxDepth - 1)",
         {Strategy::Bsdf, Strategy::Nee, Strategy::Mis},
         1,
         [](const PathCase& c, Strategy, int, Prediction& p) {
             if (c.scene != SceneKind::Furnace) return false; // the floor cases cannot tell
             p.mean = furnaceTo(c, c.maxDepth + 1);
             return true;
         }},
        {"one bounce too few: the camera ray's hit is vertex 0, and a path ends at vertex "
         "maxDepth (emission is collected at vertices 0 to maxDepth, light sampled at 0 to "
         "maxDepth - 1)",
         {Strategy::Bsdf, Strategy::Nee, Strategy::Mis},
         1,
         [](const PathCase& c, Strategy, int, Prediction& p) {
             // Only the furnace tells it apart: at one bounce it predicts 0, as anything that
             // loses all the light does.
             if (c.scene != SceneKind::Furnace) return false;
             p.mean = furnaceTo(c, c.maxDepth - 1);
             return true;
         }},
        {"the hit's normal not turned toward the arriving ray: a surface seen from its back "
         "side then samples and lights the side away from the path (every surface reflects on "
         "both sides; flip the geometric normal to face −ray.d)",
         {Strategy::Bsdf, Strategy::Nee, Strategy::Mis},
         1,
         [](const PathCase& c, Strategy, int, Prediction& p) {
             if (c.scene == SceneKind::Furnace) return false;
             p.mean = c.scene == SceneKind::BackFloor ? Vec3(0.0) : exactDirect(c);
             return true;
         }},
        {"the throughput is not multiplied by each bounce's weight f·cos/pdf (bsdfSample's "
         "weight): every vertex counts as if it were the first",
         {Strategy::Bsdf, Strategy::Nee},
         1,
         [](const PathCase& c, Strategy s, int, Prediction& p) {
             if (c.scene == SceneKind::Furnace) {
                 // β stays 1: each bounce adds Lₑ (BSDF sampling) or a·Lₑ (a light sample).
                 const double perBounce = s == Strategy::Bsdf ? 1.0 : c.albedo;
                 p.mean = kFurnaceRadiance * (1.0 + double(c.maxDepth) * perBounce);
                 return true;
             }
             // At one bounce next-event estimation never uses β (its light sample is at vertex
             // 0, where β = 1): the mistake predicts the exact answer there.
             p.mean = s == Strategy::Nee ? exactDirect(c) : bsdfUnweightedDirect(c);
             return true;
         }},
        // Σ ∫ (w_light + 1)·f·Lₑ·cos θ dω: each path counted 1 + w_light times.
        {"the BSDF-sampled emission counted with weight 1: MIS weights its light samples but "
         "not the emission its BSDF-sampled rays meet, so light is counted 1 + w_light times "
         "(weight that emission by the power heuristic of its bsdf pdf and the light's pdf of "
         "the point it hit)",
         {Strategy::Mis},
         4,
         [](const PathCase& c, Strategy, int v, Prediction& p) {
             return misMean(c, misVariant(v / 2 ? Weight::Balance : Weight::Power, Weight::One, v),
                            p);
         }},
        {"the two sides' heuristics mixed: the balance heuristic on one side and the power "
         "heuristic on the other, so a path's two weights do not sum to 1 (the power heuristic "
         "on both sides)",
         {Strategy::Mis},
         4,
         [](const PathCase& c, Strategy, int v, Prediction& p) {
             return misMean(c,
                            v / 2 ? misVariant(Weight::Power, Weight::Balance, v)
                                  : misVariant(Weight::Balance, Weight::Power, v),
                            p);
         }},
        // The roulette rules the prediction covers: q = min(1, max channel of β), β after the
        // bounce's weight, from any one vertex on (the reference's rule, undivided); a rule that
        // draws q otherwise is not named.
        {"Russian roulette without dividing by q: a path that goes on with probability q must "
         "carry β/q, or the light of the longer paths is lost",
         {Strategy::Bsdf, Strategy::Nee, Strategy::Mis},
         4 * kRouletteStarts,
         [](const PathCase& c, Strategy s, int v, Prediction& p) {
             if (c.scene != SceneKind::Furnace) return false;
             if (s != Strategy::Mis && v % 4 != 0) return false; // the heuristic plays no part
             const Weight w = v % 4 / 2 ? Weight::Balance : Weight::Power;
             p = {rouletteUndividedFurnace(c, s, v / 4, misVariant(w, w, v % 4)),
                  s == Strategy::Mis ? kFurnaceChainError : 1e-9};
             return true;
         },
         [](int v) {
             return " (the means fit q = min(1, max β) from vertex " + std::to_string(v / 4) +
                    " on, not divided)";
         }},
    };
    return list;
}

bool fits(const Summary& s, const Prediction& p, int k) {
    const double predicted = channel(p.mean, k);
    const double tolerance = std::max(6.0 * s.standardError, 1e-9 * std::fabs(predicted)) +
                             p.relativeError * std::fabs(predicted);
    return std::fabs(s.mean - predicted) <= tolerance;
}

bool fitsAll(const CaseResult& r, const Prediction& p) {
    for (int k = 0; k < 3; ++k)
        if (!fits(r.channels[k], p, k)) return false;
    return true;
}

// The predicted mistake of `strategy` that every case's means fit, when exactly one does and the
// exact values do not ("" otherwise: two that fit would contradict each other); `evidence` says
// how closely its prediction fits.
std::string nameMistake(Strategy strategy, const std::vector<PathCase>& cases,
                        const std::vector<Vec3>& exact, const std::vector<CaseResult>& results,
                        std::string& evidence, std::vector<TestResult::RuledOut>& ruledOut) {
    bool exactFits = true;
    for (std::size_t i = 0; exactFits && i < cases.size(); ++i)
        exactFits = fitsAll(results[i], {exact[i]});
    std::vector<std::string> named, fit;
    for (const PredictedMistake& m : predictedMistakes()) {
        if (std::find(m.strategies.begin(), m.strategies.end(), strategy) == m.strategies.end())
            continue;
        // Ruled out: some variant predicts every case, and no variant fits them.
        bool predictedEverywhere = false, anyFits = false;
        for (int variant = 0; variant < m.variants; ++variant) {
            bool all = true, predictsAll = true;
            double worst = -1.0;
            std::string where;
            for (std::size_t i = 0; all && i < cases.size(); ++i) {
                Prediction predicted;
                predictsAll = m.mean(cases[i], strategy, variant, predicted);
                all = predictsAll && fitsAll(results[i], predicted);
                for (int k = 0; all && k < 3; ++k) {
                    const Summary& x = results[i].channels[k];
                    const double want = channel(predicted.mean, k);
                    // In standard errors, at least the fit's floor (a furnace case without
                    // roulette gives BSDF sampling one value, its standard error rounding).
                    const double z = std::fabs(x.mean - want) /
                                     std::max({x.standardError, 1e-9 * std::fabs(want), 1e-300});
                    if (z <= worst) continue;
                    worst = z;
                    where = cases[i].name + ", " + kChannel[k] + ": mean " + num(x.mean) +
                            ", predicted " + num(want);
                }
            }
            if (all) {
                anyFits = true;
                named.push_back(m.name + m.which(variant));
                fit.push_back("its predicted means fit every case, the farthest " + num(worst) +
                              " standard errors off (" + where + ")");
                break;
            }
            // `all` stopped at the first case that failed to fit or had no prediction.
            if (predictsAll) {
                bool rest = true;
                for (std::size_t i = 0; rest && i < cases.size(); ++i) {
                    Prediction unused;
                    rest = m.mean(cases[i], strategy, variant, unused);
                }
                predictedEverywhere = predictedEverywhere || rest;
            }
        }
        if (predictedEverywhere && !anyFits)
            ruledOut.push_back({strategyFunction(strategy), m.name});
    }
    if (exactFits || named.size() != 1) return "";
    evidence = fit.front();
    return named.front();
}

void pathTest(TestContext& ctx, TestResult& r, Strategy strategy, int family) {
    const std::vector<PathCase>& cases = family == 0 ? furnaceCases() : directCases();
    const std::size_t reps = std::size_t(ctx.param("reps"));
    Verdicts v;
    std::size_t passed = 0;
    std::string ratios;
    std::vector<CaseResult> results;
    std::vector<Vec3> exact;
    for (std::size_t i = 0; i < cases.size(); ++i) {
        const PathCase& c = cases[i];
        ctx.run({"path", arg("family", std::uint64_t(family)), arg("case", i),
                 arg("strategy", std::uint64_t(strategy)), arg("reps", reps),
                 arg("seed", probeSeed(ctx))});
        const std::vector<double>& est = ctx.values("estimates", 3 * reps);
        exact.push_back(family == 0 ? exactFurnace(c) : exactDirect(c));
        results.push_back(
            judgeCase(ctx, r, v, c.name, est, exact.back(), estimateRange(c, strategy), ratios));
        passed += results.back().passed;
    }
    v.check(passed == cases.size(),
            str(passed) + " of " + str(cases.size()) + " cases: " + strategyFunction(strategy) +
                (family == 0 ? " gives Lₑ·(1 + a + … + a^maxDepth) in the furnace"
                             : " gives the exact direct light (maxDepth 1)"),
            r.details);
    if (!ratios.empty()) r.details.push_back("where it is off: " + ratios);
    // Every run rules mistakes out (the evidence other tests' names are checked against); a
    // name is given only where a case failed.
    std::string evidence;
    const std::string name = nameMistake(strategy, cases, exact, results, evidence, r.ruledOut);
    if (passed < cases.size() && !name.empty()) {
        r.diagnosis = name;
        r.details.push_back("diagnosis: " + name + "; " + evidence);
    }
    finish(r, v, std::string(strategyFunction(strategy)) + " is unbiased at every case",
           std::string(strategyFunction(strategy)) + "'s mean is off at " +
               str(cases.size() - passed) + " of " + str(cases.size()) + " cases");
}

TestBody pathBody(Strategy strategy, int family) {
    return
        [strategy, family](TestContext& ctx, TestResult& r) { pathTest(ctx, r, strategy, family); };
}

CheckCount perCaseChannel(int family) {
    return [family](const TestSpec&) {
        return 3 * int(family == 0 ? furnaceCases().size() : directCases().size());
    };
}

// ---------------------------------------------------------------------------------------------

// Σ over a group of points of one strategy's per-point sample variance, with that sum's own
// variance (per point (m₄ − s⁴(n−3)/(n−1))/n, the large-sample variance of s²).
struct PooledVariance {
    double v = 0.0, varianceOfV = 0.0;
};

PooledVariance pooledVariance(const std::vector<double>& est, std::size_t first, std::size_t points,
                              std::size_t reps) {
    PooledVariance p;
    for (std::size_t i = first; i < first + points; ++i) {
        const std::vector<double> x(est.begin() + std::ptrdiff_t(i * reps),
                                    est.begin() + std::ptrdiff_t((i + 1) * reps));
        const Summary s = summarize(x);
        const double n = double(s.n), s4 = s.variance * s.variance;
        p.v += s.variance;
        p.varianceOfV += std::max(0.0, s.fourthMoment - s4 * (n - 3.0) / (n - 1.0)) / n;
    }
    return p;
}

// Whether strategy a's cost × variance exceeds `factor` times b's, significantly: a one-sided
// z-test on the log of the ratio, its standard error by the delta method.
Verdict slowerThan(TestContext& ctx, const PooledVariance& a, double costA, const PooledVariance& b,
                   double costB, double factor, std::string& ratioText) {
    if (!(a.v > 0.0)) {
        ratioText = "0 (no variance)";
        return {true, "no variance at all"};
    }
    if (!(b.v > 0.0)) {
        ratioText = "infinite (the other has no variance)";
        return {false, "the other strategy has no variance here"};
    }
    const double ratio = (a.v * costA) / (b.v * costB);
    ratioText = num(ratio);
    const double se = std::sqrt(a.varianceOfV / (a.v * a.v) + b.varianceOfV / (b.v * b.v));
    return judge(zTest(std::log(ratio), std::log(factor), se, Tail::Greater), ctx.alpha());
}

// The efficiency probe's numbers for one scene: per strategy, each point's R luminances, and
// the rays a call.
struct EfficiencyRun {
    std::vector<double> estimates;
    double cost[3] = {0, 0, 0};
    std::string nonFinite;
};

EfficiencyRun runEfficiency(TestContext& ctx, bool veach, std::size_t points, std::size_t reps,
                            std::uint64_t seed) {
    const std::vector<std::string> args{"efficiency",
                                        veach ? "scene=lab7_veach" : "scene=lab7_cornell",
                                        arg("reps", reps), arg("seed", seed)};
    ctx.run(args);
    EfficiencyRun run;
    run.estimates = ctx.values("estimates", 3 * points * reps);
    const std::vector<double>& rays = ctx.values("rays", 3);
    for (int s = 0; s < 3; ++s)
        run.cost[s] = rays[std::size_t(s)] / double(points * reps);
    run.nonFinite = describeNonFinite(run.estimates, "estimates");
    return run;
}

// The two-sample Kolmogorov–Smirnov test: D = sup |F_a − F_b| of the two empirical
// distributions, and its p-value by Kolmogorov's limiting law with Stephens' small-sample
// correction. Valid for any law; where the laws have atoms (ties are stepped over together, as
// the distributions themselves jump) its p-value is too large, which rejects less often, and, as
// the constant-weights name is given on a failure to reject, leans toward giving that name (the
// laws it tells apart are far apart: docs/autograder.md).
struct KsResult {
    double d = 0.0, p = 1.0;
};

KsResult twoSampleKs(std::vector<double> a, std::vector<double> b) {
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    const double na = double(a.size()), nb = double(b.size());
    KsResult r;
    for (std::size_t i = 0, j = 0; i < a.size() && j < b.size();) {
        const double x = std::min(a[i], b[j]);
        while (i < a.size() && a[i] == x)
            ++i;
        while (j < b.size() && b[j] == x)
            ++j;
        r.d = std::max(r.d, std::fabs(double(i) / na - double(j) / nb));
    }
    const double ne = na * nb / (na + nb);
    const double lambda = (std::sqrt(ne) + 0.12 + 0.11 / std::sqrt(ne)) * r.d;
    if (lambda < 1.18) {
        // Q(λ) = 1 − √(2π)/λ·Σ exp(−(2j − 1)²π²/(8λ²)), which converges fast for small λ.
        if (lambda < 0.2) return r; // Q > 1 − 1e-12
        double sum = 0.0;
        for (int j = 1; j <= 8; ++j)
            sum +=
                std::exp(-double((2 * j - 1) * (2 * j - 1)) * kPi * kPi / (8.0 * lambda * lambda));
        r.p = std::clamp(1.0 - std::sqrt(kTwoPi) / lambda * sum, 0.0, 1.0);
    } else {
        // Q(λ) = 2·Σ (−1)^(j−1) exp(−2j²λ²).
        double sum = 0.0;
        for (int j = 1; j <= 100; ++j)
            sum += (j % 2 ? 2.0 : -2.0) * std::exp(-2.0 * double(j * j) * lambda * lambda);
        r.p = std::clamp(sum, 0.0, 1.0);
    }
    return r;
}

// MIS with the constant weights 1/2 at maxDepth 1 (lab7_veach's), the camera ray's hit fixed
// and not emitting (test_exact.cpp checks both of the scene): each call is ½·(a light sample's
// term) + ½·(a BSDF sample's), drawn independently, with the laws of the student's own NEE and BSDF
// sampling at that point. So its values follow the law of ½·(NEE's value + BSDF sampling's value),
// a law every point's three runs sample. A two-sample Kolmogorov–Smirnov test of MIS's values
// against ½·(NEE_i + BSDF_i) on each plate (its points pooled, both sides alike) checks that law
// itself, which no heavy tail upsets; the variances' relation, Var_MIS = (Var_NEE + Var_BSDF)/4,
// does not tell: on every plate one strategy is heavy-tailed, its variance's standard error as
// large as itself, and a correct MIS fits it within 6 standard errors.
std::string constantWeightsEvidence(TestContext& ctx, const std::vector<double>& est,
                                    std::size_t points, std::size_t reps) {
    std::string evidence;
    for (std::size_t plate = 0; plate < kVeachPlates; ++plate) {
        std::vector<double> mis, halves;
        for (std::size_t i = plate * kPointsPerPlate; i < (plate + 1) * kPointsPerPlate; ++i)
            for (std::size_t k = 0; k < reps; ++k) {
                mis.push_back(est[(2 * points + i) * reps + k]);
                halves.push_back(0.5 * (est[i * reps + k] + est[(points + i) * reps + k]));
            }
        const KsResult ks = twoSampleKs(mis, halves);
        if (!(ks.p >= ctx.alpha())) return "";
        evidence += (plate ? "; plate " : "plate ") + str(plate + 1) + " D = " + num(ks.d) +
                    " (p = " + num(ks.p) + ")";
    }
    return evidence;
}

// On each of Veach's plates, the student's MIS against the strategy the plate is made for (the
// scene's description): BSDF sampling on the two sharp plates at the back, light sampling on the
// two rough ones at the front; on the Cornell box, NEE against BSDF sampling. A verdict never
// rests on the other strategy's sample variance where that strategy is heavy-tailed (NEE on the
// sharpest plate misses its rare large values in most runs and looks far better than it is): the
// strategy a plate is made for is the well-behaved one there.
void efficiencyTest(TestContext& ctx, TestResult& r) {
    const std::size_t reps = std::size_t(ctx.param("reps"));
    const double tolerance = ctx.paramNumber("tolerance");
    Verdicts v;
    const char* names[3] = {"BSDF sampling", "NEE", "MIS"};
    bool plateFailed = false, otherFailed = false;
    std::string halvesLaw;
    for (const bool veach : {true, false}) {
        const std::size_t points = veach ? kVeachPlates * kPointsPerPlate : kCornellPoints;
        const std::string scene = veach ? "lab7_veach" : "lab7_cornell";
        const EfficiencyRun run = runEfficiency(ctx, veach, points, reps, probeSeed(ctx));
        if (!run.nonFinite.empty()) {
            v.check(false, scene + ": " + run.nonFinite, r.details);
            otherFailed = true;
            continue;
        }
        const std::string costs = "rays a call: BSDF " + num(run.cost[0]) + ", NEE " +
                                  num(run.cost[1]) + ", MIS " + num(run.cost[2]);
        if (!veach) {
            const PooledVariance bsdf = pooledVariance(run.estimates, 0, points, reps),
                                 nee = pooledVariance(run.estimates, points, points, reps);
            std::string ratio;
            const Verdict verdict =
                slowerThan(ctx, nee, run.cost[1], bsdf, run.cost[0], 1.0, ratio);
            otherFailed = otherFailed || !verdict.pass;
            v.check(verdict.pass,
                    scene + ", " + str(points) + " points: NEE's variance × rays is " + ratio +
                        " times BSDF sampling's (must not be significantly above 1; " + costs +
                        "): " + verdict.text,
                    r.details);
            continue;
        }
        for (std::size_t plate = 0; plate < kVeachPlates; ++plate) {
            PooledVariance pv[3];
            for (std::size_t s = 0; s < 3; ++s)
                pv[s] = pooledVariance(run.estimates, s * points + plate * kPointsPerPlate,
                                       kPointsPerPlate, reps);
            const std::size_t madeFor = plate < kVeachPlates / 2 ? 0 : 1;
            std::string ratio;
            const Verdict verdict = slowerThan(ctx, pv[2], run.cost[2], pv[madeFor],
                                               run.cost[madeFor], tolerance, ratio);
            plateFailed = plateFailed || !verdict.pass;
            v.check(verdict.pass,
                    "lab7_veach plate " + str(plate + 1) + " of 4 (back to front, exponent " +
                        (plate == 0   ? "10^4"
                         : plate == 1 ? "1000"
                         : plate == 2 ? "100"
                                      : "10") +
                        "): MIS's variance × rays is " + ratio + " times " + names[madeFor] +
                        "'s, the strategy this plate is made for (must not be significantly "
                        "above " +
                        num(tolerance) + "; " + costs + "): " + verdict.text,
                    r.details);
        }
        halvesLaw = constantWeightsEvidence(ctx, run.estimates, points, reps);
    }
    // Named only where the failures are MIS's on the plates, whose law the evidence checks.
    if (plateFailed && !otherFailed && !halvesLaw.empty()) {
        r.diagnosis = "constant MIS weights 1/2: on every Veach plate your MIS's values follow "
                      "the law of ½·(your NEE's value) + ½·(your BSDF sampling's), the average "
                      "of the two estimators, which keeps half of the worse one's noise; weight "
                      "each sample by the power heuristic of the two densities";
        r.details.push_back("diagnosis: " + r.diagnosis);
        r.details.push_back("two-sample Kolmogorov–Smirnov test of MIS's values against ½·(NEE "
                            "+ BSDF sampling), per plate: " +
                            halvesLaw + ", none below α = " + num(ctx.alpha()));
    }
    finish(r, v,
           "MIS as good as the strategy each Veach plate is made for, NEE better than BSDF "
           "sampling on the Cornell box",
           "a strategy is less efficient than it should be (see the lines above)");
}

// One mean a probe, and one chi-square of the light choice where x sees two lights or more.
int lightSamplingChecks(const TestSpec&) {
    int checks = 0;
    for (const LightProbe& p : lightProbes()) {
        const Scene scene = buildScene({p.name, p.scene});
        int front = 0;
        for (const Light& light : scene.lights)
            front += seesFront(scene, light, p.x);
        checks += 1 + (front >= 2);
    }
    return checks;
}

} // namespace

static std::vector<TestDefinition> lab07Tests() {
    return {
        {"power_heuristic", fixedChecks(0), powerHeuristicTest},
        {"light_sampling", lightSamplingChecks, lightSamplingTest},
        {"direct_bsdf", perCaseChannel(1), pathBody(Strategy::Bsdf, 1)},
        {"direct_nee", perCaseChannel(1), pathBody(Strategy::Nee, 1)},
        {"direct_mis", perCaseChannel(1), pathBody(Strategy::Mis, 1)},
        {"furnace_bsdf", perCaseChannel(0), pathBody(Strategy::Bsdf, 0)},
        {"furnace_nee", perCaseChannel(0), pathBody(Strategy::Nee, 0)},
        {"furnace_mis", perCaseChannel(0), pathBody(Strategy::Mis, 0)},
        {"efficiency", fixedChecks(int(kVeachPlates) + 1), efficiencyTest},
        {"images", imageChecks(), gradeImages},
    };
}

MCLAB_REGISTER_LAB("07_path_tracing", lab07Tests);

} // namespace mc::grade
