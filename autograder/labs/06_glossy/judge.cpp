// Lab 6's tests: the Phong lobe's distribution (chi-square in a variable that resolves the lobe
// at every exponent), its Jacobian, its pdf and its extremes; the mirror direction; the BRDF's
// values and energy; the glossy estimator against the exact answer inside a box of lights and
// where its rays meet a diffuse surface from either side; and an image. Every expected value comes
// from the mathematics (lobe_math.h), never from the reference solution's outputs, so another
// correct warp (cos θ = u^(1/(n+1))) passes.

#include "core/estimator_checks.h"
#include "core/lab_registry.h"
#include "image/image_test.h"
#include "labs/06_glossy/diffuse_hit.h"
#include "labs/06_glossy/lobe_math.h"

#include <algorithm>
#include <climits>
#include <cmath>

namespace mc::grade {

using namespace lab6;

namespace {

// The catalogue's diagnoses (autograder/mistakes/06_glossy expects these words).
const char* const kExponentN =
    "n in place of n+1 in the sampling exponent: cos θ = (1 − u)^(1/n) has the density "
    "n/(2π)·cos^(n−1)θ, not the pdf's (n+1)/(2π)·cosⁿθ";
const char* const kPdfN2 = "the pdf with n+2: phongLobePdf() uses the BRDF's (n+2)/(2π) instead "
                           "of the lobe's (n+1)/(2π)";
const char* const kAboutNormal =
    "the lobe about the normal instead of the mirror direction: right at normal incidence, "
    "wrong at oblique incidence; sample about reflect(wo, x.n)";
const char* const kCosForgotten = "the cosine of the incident direction forgotten: weight each "
                                  "direction by phongBrdf·(ωᵢ·n)/pdf";
const char* const kBelowNegative =
    "directions below the surface kept, with a negative cosine: ωᵢ·n ≤ 0 must contribute 0";
const char* const kBelowCounted =
    "directions below the surface counted (|ωᵢ·n|, or a BRDF that is not 0 there): ωᵢ·n ≤ 0 "
    "must contribute 0";
const char* const kWoBelowCounted =
    "wo below the surface not checked: phongBrdf() must be 0 when wo·n ≤ 0 as well as when "
    "ωᵢ·n ≤ 0";
const char* const kBackSideDark =
    "a diffuse surface met from its back side gets no direct light at all, as when the hit's "
    "normal is not turned toward the arriving ray or the point handed to directLight lies behind "
    "the surface: turn hit.surface.n toward the ray (as glossy.h says) and hand directLight the "
    "hit with that normal";
const char* const kBackEmission =
    "a light's back side counted as emitting: a light emits from its front side only, and "
    "scene.emitted(primitive, hit, -wi) is 0 behind it";
const char* kChannel[3] = {"R", "G", "B"};

std::string arg(const char* key, std::uint64_t v) {
    return std::string(key) + "=" + std::to_string(v);
}
std::string str(std::size_t v) {
    return std::to_string(v);
}
std::string vec(const Vec3& v) {
    return "(" + num(v.x) + ", " + num(v.y) + ", " + num(v.z) + ")";
}
Vec3 at(const std::vector<double>& v, std::size_t i) {
    return {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
}
void finish(TestResult& r, const Verdicts& v, const std::string& passed,
            const std::string& failed) {
    r.status = v.passed ? Status::Passed : Status::Failed;
    r.summary = v.passed ? passed : failed;
}

// Whether the z's of a warp at inputs us (exponent e) are those of cos θ = (1 − u)^(1/n): the
// catalogued sampling mistake. Only finite values are compared; at least one must differ from
// the correct warps.
bool looksLikeExponentN(const std::vector<Vec2>& us, const std::vector<double>& zs, double e) {
    if (e <= 0.0) return false;
    std::size_t compared = 0;
    for (std::size_t i = 0; i < us.size(); ++i) {
        if (!std::isfinite(zs[i])) continue;
        const double want = std::pow(1.0 - us[i].x, 1.0 / e),
                     alt = std::pow(us[i].x, 1.0 / e); // the u^(1/n) variant
        if (std::fabs(zs[i] - want) > 1e-9 && std::fabs(zs[i] - alt) > 1e-9) return false;
        ++compared;
    }
    return compared > 0;
}

// ---------------------------------------------------------------------------------------------

// n directions of squareToPhongLobe() at exponent index k, binned: s = cos^(n+1) θ is uniform on
// [0, 1] for the lobe (its CDF), and so is φ/2π, so sCells × phiCells cells of equal probability
// resolve the lobe at every n.
struct LobeSample {
    std::string nonFinite;     ///< describeNonFinite's text, "" when every value is finite
    std::size_t offLength = 0; ///< directions not of unit length (to 1e-9)
    std::size_t below = 0;     ///< directions with z < 0
    std::vector<double> zs;    ///< each direction's z
    ChiSquareResult chi;       ///< of the directions above the plane
};

LobeSample sampleLobe(TestContext& ctx, std::size_t k, std::size_t n, int sCells, int phiCells,
                      std::uint64_t seed, bool replay) {
    const double e = lobeExponents()[k];
    const std::vector<std::string> args{"lobe", arg("exponent", k), arg("n", n), arg("seed", seed)};
    ctx.run(args);
    const std::vector<double>& d = ctx.values("directions", 3 * n);
    // A function of its input: a fresh process must map a few of the same inputs to the same
    // directions, bit for bit (docs/autograder.md, "What the grader verifies itself").
    if (replay) ctx.replayInFreshChild(args, {{"directions", 3}}, n);
    LobeSample sample;
    sample.nonFinite = describeNonFinite(d, "directions");
    if (!sample.nonFinite.empty()) return sample;
    std::vector<double> observed(std::size_t(sCells * phiCells), 0.0);
    sample.zs.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3 w = at(d, i);
        sample.zs[i] = w.z;
        if (!(std::fabs(glm::length(w) - 1.0) <= 1e-9)) ++sample.offLength;
        if (!(w.z >= 0.0)) {
            ++sample.below;
            continue;
        }
        const double s = std::exp((e + 1.0) * std::log(std::fmin(w.z, 1.0)));
        double phi = std::atan2(w.y, w.x);
        if (phi < 0.0) phi += kTwoPi;
        const int i1 = std::min(sCells - 1, int(s * sCells)),
                  i2 = std::min(phiCells - 1, int(phi / kTwoPi * phiCells));
        observed[std::size_t(i2 * sCells + i1)] += 1.0;
    }
    const std::vector<double> expected(observed.size(), double(n - sample.below) / observed.size());
    sample.chi = chiSquareGoodnessOfFit(observed, expected);
    return sample;
}

void lobeDistribution(TestContext& ctx, TestResult& r) {
    const int sCells = ctx.param("s_cells"), phiCells = ctx.param("phi_cells");
    const std::size_t n = std::size_t(sCells * phiCells * ctx.param("per_cell"));
    Verdicts v;
    for (std::size_t k = 0; k < lobeExponents().size(); ++k) {
        const double e = lobeExponents()[k];
        const LobeSample sample = sampleLobe(ctx, k, n, sCells, phiCells, ctx.seed(), true);
        const std::string where = "n = " + num(e) + ": ";
        if (!sample.nonFinite.empty()) {
            v.check(false, where + sample.nonFinite, r.details);
            continue;
        }
        v.check(sample.offLength == 0 && sample.below == 0,
                where + str(sample.offLength) + " of " + str(n) +
                    " directions not of unit length (to 1e-9), " + str(sample.below) +
                    " below the lobe's plane (z < 0)",
                r.details);
        const Verdict t = judge(sample.chi, ctx.alpha());
        v.check(t.pass,
                where + "chi-square of " + str(n) + " directions in " + str(sCells) + " x " +
                    str(phiCells) + " cells of equal probability (cos^(n+1) θ by φ): " + t.text,
                r.details);
        if (!t.pass && r.diagnosis.empty() &&
            looksLikeExponentN(uniformInputs(ctx.seed(), k, n), sample.zs, e))
            r.diagnosis = kExponentN;
    }
    finish(r, v, "squareToPhongLobe() has the lobe's density at every exponent",
           "squareToPhongLobe() does not have the lobe's density");
}

// pdf(warp(u)) |det J(u)| is the number of u that reach warp(u): 1 for the named map or any other
// one-to-one map, k for a k-to-1 one (φ = 4πv wraps the circle twice), which the contract allows,
// since it asks for the lobe's density. For k > 1 the Jacobian alone cannot see whether every
// direction has k preimages, so the map's own directions must also pass the chi-square test and
// the pdf must be the lobe's density at them.
void lobeJacobian(TestContext& ctx, TestResult& r) {
    const std::size_t n = std::size_t(ctx.param("n"));
    const double tolerance = ctx.paramNumber("tolerance");
    const std::vector<Vec2> us = jacobianInputs(ctx.seed(), n);
    ctx.run({"jacobian", arg("n", n), arg("seed", ctx.seed())});
    const std::size_t ne = lobeExponents().size();
    // Copies: a many-to-one map's chi-square test below runs the probe again.
    const std::vector<double> pts = ctx.values("points", ne * n * 15);
    const std::vector<double> pdf = ctx.values("pdf", ne * n);
    requireFinite(pts, "squareToPhongLobe directions");
    requireFinite(pdf, "phongLobePdf values");
    Verdicts v;
    for (std::size_t k = 0; k < ne; ++k) {
        const double e = lobeExponents()[k], h = kJacobianStep;
        double worst = 0.0, low = HUGE_VAL, high = -HUGE_VAL, pdfOff = 0.0;
        long kLow = LONG_MAX, kHigh = 0;
        std::size_t seams = 0, used = 0;
        std::string worstAt;
        std::vector<double> zs(n);
        for (std::size_t i = 0; i < n; ++i) {
            auto P = [&](int s) { return at(pts, (k * n + i) * 5 + std::size_t(s)); };
            zs[i] = P(0).z;
            auto det = [](const Vec3& a, const Vec3& b) { return glm::length(glm::cross(a, b)); };
            const double central = det((P(1) - P(2)) / (2.0 * h), (P(3) - P(4)) / (2.0 * h));
            const double forward = det((P(1) - P(0)) / h, (P(3) - P(0)) / h);
            const double backward = det((P(0) - P(2)) / h, (P(0) - P(4)) / h);
            // Where the one-sided differences disagree with the central one, the stencil
            // straddles a seam of the student's map (φ wrapping around): skip that u.
            const double slack = 1e-3 * std::max(central, 1e-300);
            if (std::fabs(forward - central) > slack || std::fabs(backward - central) > slack) {
                ++seams;
                continue;
            }
            ++used;
            const double ratio = pdf[k * n + i] * central;
            low = std::min(low, ratio);
            high = std::max(high, ratio);
            const long preimages = std::isfinite(ratio) ? std::max(1L, std::lround(ratio)) : 1L;
            const double off = std::fabs(ratio - double(preimages)) / double(preimages);
            if (!(off <= worst)) {
                worst = off;
                worstAt = "u = (" + num(us[i].x) + ", " + num(us[i].y) +
                          "): " + numTo(ratio, 0.1 * tolerance);
            }
            if (off <= tolerance) {
                kLow = std::min(kLow, preimages);
                kHigh = std::max(kHigh, preimages);
            }
            const double z = std::clamp(P(0).z, 0.0, 1.0);
            const double lobe = (e + 1.0) / kTwoPi * std::pow(z, e);
            pdfOff = std::max(pdfOff, std::fabs(pdf[k * n + i] / lobe - 1.0));
        }
        const bool integral = seams * 10 <= n && worst <= tolerance && used > 0;
        const bool oneToOne = integral && kHigh == 1;
        const std::string where = "n = " + num(e) + ": pdf(warp(u)) |det J(u)| at " + str(used) +
                                  " u (central differences, h = " + num(h) +
                                  (seams ? "; " + str(seams) + " skipped beside a seam" : "") +
                                  "): ";
        v.check(integral,
                where + (oneToOne ? "1 at every u, a one-to-one map; largest |value - 1| = " +
                                        atMostText(worst, tolerance)
                         : integral ? (kLow == kHigh ? str(std::size_t(kHigh)) + " at every u"
                                                     : "an integer from " + str(std::size_t(kLow)) +
                                                           " to " + str(std::size_t(kHigh))) +
                                          ": a many-to-one map, each direction reached from that "
                                          "many u"
                                    : "largest distance from a whole number of preimages, "
                                      "relative: " +
                                          atMostText(worst, tolerance) + ", at " + worstAt),
                r.details);
        if (integral && !oneToOne) {
            const bool pdfRight = pdfOff <= 1e-9;
            v.check(pdfRight,
                    "n = " + num(e) + ": phongLobePdf at the " + str(used) +
                        " directions: the lobe's (n+1)/(2π)·cosⁿθ to within " +
                        atMostText(pdfOff, 1e-9) + " relative",
                    r.details);
            const LobeSample sample = sampleLobe(
                ctx, k, std::size_t(ctx.param("chi_directions")), ctx.param("chi_s_cells"),
                ctx.param("chi_phi_cells"), ctx.seed() ^ 0x6a09e667ULL, false);
            const Verdict t = sample.nonFinite.empty() ? judge(sample.chi, ctx.alpha())
                                                       : Verdict{false, sample.nonFinite};
            v.check(t.pass,
                    "n = " + num(e) +
                        ": squareToPhongLobe as a many-to-one map: chi-square of its "
                        "directions in cells of equal probability: " +
                        t.text,
                    r.details);
            continue;
        }
        if (integral || !r.diagnosis.empty()) continue;
        if (std::fabs(high / low - 1.0) < 1e-4 && std::fabs(low - (e + 2.0) / (e + 1.0)) < 1e-4)
            r.diagnosis = kPdfN2;
        else if (looksLikeExponentN(us, zs, e))
            r.diagnosis = kExponentN;
    }
    finish(r, v,
           "pdf(warp(u)) |det J(u)| is a whole number of preimages: the pdf is the warp's density",
           "the warp or its pdf is wrong: pdf(warp(u)) |det J(u)| is not a whole number of "
           "preimages, or a many-to-one map's pdf is not the lobe's density");
}

void lobePdf(TestContext& ctx, TestResult& r) {
    const double tolerance = ctx.paramNumber("integral_tolerance");
    const std::vector<ZNode> nodes = pdfNodes();
    ctx.run({"pdf"});
    const std::vector<double>& values = ctx.values("values", lobeExponents().size() * nodes.size());
    requireFinite(values, "phongLobePdf values");
    Verdicts v;
    for (std::size_t k = 0; k < lobeExponents().size(); ++k) {
        const double e = lobeExponents()[k];
        double integral = 0.0, worst = 0.0, belowMax = 0.0;
        std::string worstAt;
        for (std::size_t i = 0; i < nodes.size(); ++i) {
            const double p = values[k * nodes.size() + i], z = nodes[i].z;
            integral += kTwoPi * nodes[i].weight * p;
            if (z <= 0.0) {
                belowMax = std::max(belowMax, std::fabs(p));
                continue;
            }
            const double want = (e + 1.0) * kInv2Pi * std::pow(z, e);
            const double err = std::fabs(p - want) / std::max(want, 1e-300);
            if (want > 1e-200 && err > worst) {
                worst = err;
                worstAt = "cos θ = " + num(z) + ": " + numPair(p, want).first + " instead of " +
                          numPair(p, want).second;
            }
        }
        v.check(std::fabs(integral - 1.0) <= tolerance,
                "n = " + num(e) + ": ∫ pdf dω = " + withinText(integral, 1.0, tolerance) +
                    ", by Gauss-Legendre on pieces graded toward the axis",
                r.details);
        v.check(worst <= 1e-9 && belowMax == 0.0,
                "n = " + num(e) + ": largest relative error against (n+1)/(2π)·cosⁿθ " +
                    atMostText(worst, 1e-9) + (worstAt.empty() ? "" : ", at " + worstAt) +
                    "; largest |pdf| below the plane " + atMostText(belowMax, 0.0),
                r.details);
        if (r.diagnosis.empty() && std::fabs(integral - (e + 2.0) / (e + 1.0)) < 1e-6 &&
            std::fabs(integral - 1.0) > tolerance)
            r.diagnosis = kPdfN2;
    }
    finish(r, v, "phongLobePdf() is the lobe's density and integrates to 1",
           "phongLobePdf() is not the lobe's density");
}

void lobeStress(TestContext& ctx, TestResult& r) {
    const std::vector<Vec2> us = stressInputs();
    const std::vector<double>& es = stressExponents();
    ctx.run({"stress"});
    const std::vector<double>& d = ctx.values("directions", 3 * us.size() * es.size());
    const std::vector<double>& pdf = ctx.values("pdf", us.size() * es.size());
    Verdicts v;
    for (std::size_t k = 0; k < es.size(); ++k) {
        std::size_t bad = 0;
        std::string first;
        std::vector<double> zs;
        for (std::size_t i = 0; i < us.size(); ++i) {
            const Vec3 w = at(d, k * us.size() + i);
            const double p = pdf[k * us.size() + i];
            zs.push_back(w.z);
            const bool ok = isFinite(w) && std::fabs(glm::length(w) - 1.0) <= 1e-9 && w.z >= 0.0 &&
                            std::isfinite(p) && p >= 0.0;
            if (!ok && bad++ == 0)
                first = "u = (" + num(us[i].x) + ", " + num(us[i].y) + ") gave " + vec(w) +
                        ", pdf " + num(p);
        }
        v.check(bad == 0,
                "n = " + num(es[k]) + ": " + str(us.size() - bad) + " of " + str(us.size()) +
                    " edge-case u give a finite unit direction with z >= 0 and a finite pdf" +
                    (bad ? " (the first failure: " + first + ")" : ""),
                r.details);
        if (bad && r.diagnosis.empty())
            for (std::size_t j = 0; j < es.size(); ++j) {
                std::vector<double> zj;
                for (std::size_t i = 0; i < us.size(); ++i)
                    zj.push_back(d[3 * (j * us.size() + i) + 2]);
                if (es[j] >= 1.0 && looksLikeExponentN(us, zj, es[j])) {
                    r.diagnosis = kExponentN;
                    break;
                }
            }
    }
    // The singular configurations: the mirror direction and the normal on a coordinate axis or
    // within 1e-12 of one, through reflect, phongBrdf and glossyReflection (the frame about the
    // mirror direction): finite, >= 0, and a mean that a bound valid for any bounded law accepts.
    ctx.run({"singular", "seed=" + std::to_string(ctx.seed() % (1ULL << 62))});
    const std::vector<SingularCase>& sc = singularCases();
    const std::vector<double>& mirror = ctx.values("mirror", 3 * sc.size());
    const std::vector<double>& brdf = ctx.values("brdf", 3 * sc.size());
    const std::vector<double>& est = ctx.values("estimates", 3 * sc.size() * kSingularReps);
    std::size_t badCases = 0;
    bool estimatorBad = false, estimatorNotFinite = false, reflectBad = false, controlBad = false;
    std::string firstBiased; ///< the first singular case whose mean alone is off
    std::vector<bool> caseOk;
    for (std::size_t i = 0; i < sc.size(); ++i) {
        const SingularCase& c = sc[i];
        const Vec3 m = at(mirror, i), want = 2.0 * glm::dot(c.normal, c.wo) * c.normal - c.wo;
        const Vec3 f = at(brdf, i);
        std::size_t nonFinite = 0, negative = 0;
        for (int k = 0; k < 3 * kSingularReps; ++k) {
            const double e = est[3 * i * kSingularReps + std::size_t(k)];
            nonFinite += !std::isfinite(e);
            negative += std::isfinite(e) && e < 0.0;
        }
        const bool mirrorOk = isFinite(m) && glm::length(m - want) <= 1e-9;
        const bool brdfOk = isFinite(f) && f.x >= 0.0 && f.y >= 0.0 && f.z >= 0.0;
        // The mean, red channel: each of the 4·reps lobe samples weighs L·k_s·(n+2)/(n+1)·cos θᵢ
        // in [0, B] (every direction meets a light of the furnace), so Hoeffding's inequality
        // P(|mean − μ| ≥ t) ≤ 2·exp(−2·m·t²/B²) is a valid test at α whatever the law.
        HypothesisTest h;
        double mean = 0.0;
        const double kR = 0.9, lR = furnaceCases()[0].radiance.x;
        const double thetaR = std::acos(std::clamp(glm::dot(c.normal, c.wo), -1.0, 1.0));
        const double mu = lR * kR * (thetaR == 0.0 ? 1.0 : phongAlbedo(thetaR, c.exponent));
        if (nonFinite == 0) {
            for (int k = 0; k < kSingularReps; ++k)
                mean += est[3 * (i * kSingularReps + std::size_t(k))] / kSingularReps;
            const double B = lR * kR * (c.exponent + 2.0) / (c.exponent + 1.0),
                         m4 = 4.0 * kSingularReps, t = (mean - mu) / B;
            h.test = "Hoeffding bound";
            h.valid = true;
            h.statistic = 2.0 * m4 * t * t;
            h.p = std::min(1.0, 2.0 * std::exp(-h.statistic));
            h.label = "mean " + num(mean) + " vs " + num(mu) + " over " + str(std::size_t(m4)) +
                      " samples in [0, " + num(B) + "]";
        } else {
            h.reason = "not finite";
        }
        const Verdict meanVerdict = judge(h, ctx.alpha());
        const bool ok = mirrorOk && brdfOk && nonFinite == 0 && negative == 0 && meanVerdict.pass;
        const bool control = i + 1 == sc.size();
        caseOk.push_back(ok);
        if (control) controlBad = !ok;
        reflectBad = reflectBad || !mirrorOk;
        if (!control) {
            estimatorBad = estimatorBad || nonFinite || negative || !meanVerdict.pass;
            estimatorNotFinite = estimatorNotFinite || nonFinite || negative;
            if (!meanVerdict.pass && nonFinite == 0 && firstBiased.empty())
                firstBiased = c.name + ": " + h.label;
        }
        if (ok) continue;
        ++badCases;
        v.check(false,
                c.name + " (n = " + vec(c.normal) + ", wo = " + vec(c.wo) + "): " +
                    (mirrorOk ? "" : "reflect gave " + vec(m) + ", needs " + vec(want) + "; ") +
                    (brdfOk ? "" : "phongBrdf at wi = n gave " + vec(f) + "; ") +
                    (nonFinite || negative
                         ? "glossyReflection gave " + str(nonFinite) + " NaN or Inf and " +
                               str(negative) + " negative values in " + str(3 * kSingularReps) +
                               " (RGB of " + str(std::size_t(kSingularReps)) + " calls)"
                         : "glossyReflection finite and >= 0, R " + meanVerdict.text),
                r.details);
    }
    v.check(badCases == 0,
            str(sc.size() - badCases) + " of " + str(sc.size()) +
                " singular configurations (mirror direction and normal on +-x, +-y, +-z, within "
                "1e-12 of them, the mirror on an axis from an oblique normal): reflect, phongBrdf "
                "and glossyReflection finite and >= 0, and the mean of glossyReflection in the "
                "furnace within Hoeffding's bound at α",
            r.details);
    if (estimatorBad && controlBad && r.diagnosis.empty())
        r.details.push_back("diagnosis: glossyReflection is off at the generic control too: not "
                            "a singular frame (see glossy_furnace)");
    // A degenerate frame shows as NaN, Inf or negative values on an axis, or as a case exactly on
    // an axis that fails while the same case 1e-12 from it passes (singularCases() lists each
    // axis as: exactly on it, within 1e-12 of it, oblique). A mean off elsewhere points to
    // another function, so it is described, not named.
    bool onlyExactlyOnAxis = false;
    for (std::size_t i = 0; i + 1 < sc.size(); ++i)
        if (sc[i].name.rfind("mirror and normal exactly", 0) == 0 && !caseOk[i] && caseOk[i + 1])
            onlyExactlyOnAxis = true;
    if ((estimatorNotFinite || onlyExactlyOnAxis) && !reflectBad && !controlBad &&
        r.diagnosis.empty()) {
        r.diagnosis = "glossyReflection breaks where the mirror direction lies on or next to a "
                      "coordinate axis (reflect is right there): the frame about it degenerates, "
                      "e.g. a cross product with a fixed up vector; mc::Frame(axis) handles every "
                      "axis";
        r.details.push_back("diagnosis: " + r.diagnosis);
    } else if (estimatorBad && !controlBad && r.diagnosis.empty()) {
        r.details.push_back("diagnosis: glossyReflection is finite at every singular configuration "
                            "but its mean is off at some (" +
                            firstBiased +
                            "), right at the generic control: see brdf and "
                            "glossy_furnace");
    }
    finish(r, v,
           "finite, unit length and in the lobe at every extreme, and finite at the "
           "singular frames",
           "not finite or off the sphere at an extreme exponent or u, or at a singular frame");
}

void reflectTest(TestContext& ctx, TestResult& r) {
    const std::vector<MirrorInput> in = mirrorInputs();
    ctx.run({"reflect"});
    const std::vector<double>& m = ctx.values("mirror", 3 * in.size());
    std::size_t bad = 0;
    std::string first;
    for (std::size_t i = 0; i < in.size(); ++i) {
        const Vec3 want = 2.0 * glm::dot(in[i].wo, in[i].n) * in[i].n - in[i].wo, got = at(m, i);
        const bool ok =
            isFinite(got) && glm::length(got - want) <= 1e-12 && glm::dot(got, in[i].n) >= -1e-15;
        if (!ok && bad++ == 0)
            first = "wo = " + vec(in[i].wo) + ", n = " + vec(in[i].n) +
                    " (wo·n = " + num(glm::dot(in[i].wo, in[i].n)) + "): got " + vec(got) +
                    ", expected " + vec(want);
    }
    Verdicts v;
    v.check(bad == 0,
            str(in.size() - bad) + " of " + str(in.size()) +
                " mirror directions within 1e-12 of 2(wo·n)n − wo, on the normal's side (wo·n "
                "from 1 down to 1e-12)" +
                (bad ? "; the first wrong: " + first : ""),
            r.details);
    finish(r, v, "reflect() is the mirror direction", "reflect() is not the mirror direction");
}

void brdfTest(TestContext& ctx, TestResult& r) {
    const std::vector<BrdfInput> in = brdfInputs();
    ctx.run({"brdf"});
    const std::vector<double>& f = ctx.values("values", 3 * in.size());
    std::size_t bad = 0, belowWrong = 0, belowInputs = 0, woOnlyWrong = 0;
    std::string first;
    for (std::size_t i = 0; i < in.size(); ++i) {
        const double lobe = phongLobeValue(in[i].exponent, in[i].n, in[i].wo, in[i].wi);
        const Vec3 want = in[i].specular * lobe, got = at(f, i);
        const double scale = std::max(maxComponent(want), 1e-300);
        const bool below = glm::dot(in[i].wi, in[i].n) <= 0.0 || glm::dot(in[i].wo, in[i].n) <= 0.0;
        const bool ok = isFinite(got) && maxComponent(absVec(got - want)) <= 1e-8 * scale;
        belowInputs += below;
        if (!ok && below) ++belowWrong;
        if (!ok && glm::dot(in[i].wi, in[i].n) > 0.0 && glm::dot(in[i].wo, in[i].n) <= 0.0)
            ++woOnlyWrong;
        if (!ok && bad++ == 0)
            first = "n = " + num(in[i].exponent) + ", ωᵢ·n = " + num(glm::dot(in[i].wi, in[i].n)) +
                    ", wo·n = " + num(glm::dot(in[i].wo, in[i].n)) + ": got " + vec(got) +
                    ", expected " + vec(want);
    }
    Verdicts v;
    v.check(bad == 0,
            str(in.size() - bad) + " of " + str(in.size()) +
                " values within a relative 1e-8 of k_s·(n+2)/(2π)·cosⁿα (n = 0 to 1e4; near the "
                "mirror direction, anywhere above, below the surface)" +
                (bad ? "; the first wrong: " + first : ""),
            r.details);
    finish(r, v, "phongBrdf() is the normalized Phong lobe", "phongBrdf() is wrong");
    if (belowWrong > 0 && belowWrong == bad) {
        // Which direction's test is missing: wrong only where wo alone is below names wo.
        r.diagnosis = woOnlyWrong == bad ? kWoBelowCounted : kBelowCounted;
        r.details.push_back("diagnosis: wrong only where ωᵢ or wo lies below the surface (" +
                            str(belowWrong) + " of " + str(belowInputs) + " such inputs; " +
                            str(woOnlyWrong) + " with wo alone below)");
    }
}

void energyTest(TestContext& ctx, TestResult& r) {
    const std::vector<double>& angles = energyAngles();
    const std::vector<double>& es = energyExponents();
    ctx.run({"energy"});
    const std::vector<double>& albedo = ctx.values("albedo", angles.size() * es.size());
    requireFinite(albedo, "albedo sums of phongBrdf");
    Verdicts v;
    double highest = 0.0;
    for (std::size_t i = 0; i < angles.size(); ++i)
        for (std::size_t k = 0; k < es.size(); ++k) {
            const double a = albedo[i * es.size() + k],
                         want = i == 0 ? 1.0 : phongAlbedo(angles[i], es[k]);
            highest = std::max(highest, a);
            v.check(a <= 1.0 + 1e-6 && std::fabs(a - want) <= 1e-6,
                    "mirror direction " + num(angles[i] * 180.0 / kPi) + "° from the normal, n = " +
                        num(es[k]) + ": ∫ f cos θᵢ dω for k_s = 1 = " + withinText(a, want, 1e-6) +
                        (i == 0 ? ", exactly 1 at normal incidence" : "") + "; never above 1",
                    r.details);
        }
    finish(r, v, "the BRDF reflects at most what it receives, and all of it at normal incidence",
           "the BRDF's energy is wrong (more out than in, or the wrong albedo)");
    if (!v.passed && highest > 1.0 + 1e-6)
        r.details.push_back("the lobe reflects up to " + num(highest) +
                            " times what it receives: its normalization must be (n+2)/(2π)");
}

// ---------------------------------------------------------------------------------------------
// The glossy estimator in the furnace

struct FurnaceRun {
    const FurnaceCase* c = nullptr;
    Vec3 exact;
    Summary channel[3];
    double minimum = 0.0;
    std::string nonFinite;
};

// L·k_s·(n+2)/(n+1)·∫ g dω over the lobe about the mirror direction: the mean of an estimator
// that weights each lobe sample by k_s·(n+2)/(n+1)·h(cos θᵢ) (g = pdf·h).
Vec3 lobeMean(const FurnaceCase& c, const std::function<double(double, double)>& g, bool above) {
    const double e = c.exponent;
    return c.radiance * c.specular * ((e + 2.0) / (e + 1.0) * lobeIntegral(c.thetaR, e, g, above));
}

Vec3 exactMean(const FurnaceCase& c) {
    return c.radiance * c.specular * (c.thetaR == 0.0 ? 1.0 : phongAlbedo(c.thetaR, c.exponent));
}

bool fits(const FurnaceRun& run, const Vec3& predicted) {
    for (int k = 0; k < 3; ++k) {
        const Summary& s = run.channel[k];
        const double tol = 6.0 * s.standardError + 1e-3 * std::fabs(predicted[k]) + 1e-300;
        if (!(std::fabs(s.mean - predicted[k]) <= tol)) return false;
    }
    return true;
}

// What the student's own functions show, for the furnace's diagnosis: phongLobePdf and phongBrdf
// (wi and wo above the surface) against their exact values (deterministic), and the mean direction
// of squareToPhongLobe at n = 10 from 20000 directions (E[x] = E[y] = 0, E[z] = (n+1)/(n+2); 8
// standard errors).
struct FurnaceEvidence {
    bool pdfRight = true, brdfRight = true, lobeRight = true;
    std::vector<std::string> lines; ///< what is wrong, in numbers
};

FurnaceEvidence furnaceEvidence(TestContext& ctx) {
    FurnaceEvidence ev;
    try {
        const std::vector<ZNode> nodes = pdfNodes();
        ctx.run({"pdf"});
        const std::vector<double>& pdf =
            ctx.values("values", nodes.size() * lobeExponents().size());
        double worst = 1.0;
        for (std::size_t k = 0; k < lobeExponents().size(); ++k)
            for (std::size_t i = 0; i < nodes.size(); ++i) {
                const double e = lobeExponents()[k], z = nodes[i].z;
                const double want = z > 0.0 ? (e + 1.0) * kInv2Pi * std::pow(z, e) : 0.0;
                const double got = pdf[k * nodes.size() + i];
                if (want > 1e-200 && !(std::fabs(got - want) <= 1e-9 * want)) {
                    ev.pdfRight = false;
                    worst = got / want;
                }
            }
        if (!ev.pdfRight)
            ev.lines.push_back("phongLobePdf is off (e.g. " + num(worst) +
                               " x the exact value): see lobe_pdf");
        const std::vector<BrdfInput> in = brdfInputs();
        ctx.run({"brdf"});
        const std::vector<double>& f = ctx.values("values", 3 * in.size());
        for (std::size_t i = 0; i < in.size() && ev.brdfRight; ++i) {
            // Above the surface only: what a correct estimator weights its samples by (a BRDF
            // that is not 0 below is part of the mistake of counting directions there).
            if (glm::dot(in[i].wi, in[i].n) <= 0.0 || glm::dot(in[i].wo, in[i].n) <= 0.0) continue;
            const Vec3 want =
                in[i].specular * phongLobeValue(in[i].exponent, in[i].n, in[i].wo, in[i].wi);
            const Vec3 got = at(f, i);
            if (!(isFinite(got) && maxComponent(absVec(got - want)) <=
                                       1e-8 * std::max(maxComponent(want), 1e-300))) {
                ev.brdfRight = false;
                ev.lines.push_back("phongBrdf is off: " + vec(got) + " where " + vec(want) +
                                   " is exact (n = " + num(in[i].exponent) + "): see brdf");
            }
        }
        const std::size_t n = 20000, k10 = 1; // lobeExponents()[1] = 10
        ctx.run(
            {"lobe", arg("exponent", k10), arg("n", n), arg("seed", ctx.seed() % (1ULL << 62))});
        const std::vector<double>& d = ctx.values("directions", 3 * n);
        std::vector<double> comp[3];
        for (std::size_t i = 0; i < n; ++i)
            for (int c = 0; c < 3; ++c)
                comp[c].push_back(d[3 * i + std::size_t(c)]);
        const double e = lobeExponents()[k10];
        const double want[3] = {0.0, 0.0, (e + 1.0) / (e + 2.0)};
        std::string got;
        for (int c = 0; c < 3; ++c) {
            const Summary sc = summarize(comp[c]);
            got += (c ? ", " : "") + num(sc.mean);
            if (!(std::fabs(sc.mean - want[c]) <= 8.0 * sc.standardError + 1e-12))
                ev.lobeRight = false;
        }
        if (!ev.lobeRight)
            ev.lines.push_back("squareToPhongLobe's mean direction at n = 10 is (" + got +
                               "), the lobe's is (0, 0, " + num(want[2]) +
                               "): see lobe_distribution");
    } catch (const ProbeFailure&) {
        ev.pdfRight = ev.brdfRight = ev.lobeRight = false;
        ev.lines.push_back("the lobe, pdf or BRDF could not be evaluated");
    }
    return ev;
}

std::string diagnoseFurnace(const std::vector<FurnaceRun>& runs, const FurnaceEvidence& ev) {
    for (const FurnaceRun& r : runs)
        if (r.nonFinite.empty() && r.minimum < 0.0) return kBelowNegative;
    struct Candidate {
        const char* description;
        std::function<Vec3(const FurnaceCase&)> mean;
    };
    const std::vector<Candidate> candidates = {
        {kPdfN2,
         [](const FurnaceCase& c) {
             return exactMean(c) * ((c.exponent + 1.0) / (c.exponent + 2.0));
         }},
        {kExponentN,
         [](const FurnaceCase& c) {
             const double e = c.exponent;
             return lobeMean(
                 c,
                 [e](double cosI, double cosA) {
                     return cosI > 0.0 ? e * kInv2Pi * std::pow(cosA, e - 1.0) * cosI : 0.0;
                 },
                 true);
         }},
        {kCosForgotten,
         [](const FurnaceCase& c) {
             const double e = c.exponent;
             return lobeMean(
                 c,
                 [e](double cosI, double cosA) {
                     return cosI > 0.0 ? (e + 1.0) * kInv2Pi * std::pow(cosA, e) : 0.0;
                 },
                 true);
         }},
        {kBelowCounted,
         [](const FurnaceCase& c) {
             const double e = c.exponent;
             return lobeMean(
                 c,
                 [e](double cosI, double cosA) {
                     return (e + 1.0) * kInv2Pi * std::pow(cosA, e) * std::fabs(cosI);
                 },
                 false);
         }},
    };
    std::vector<const FurnaceRun*> usable;
    for (const FurnaceRun& r : runs)
        if (r.nonFinite.empty()) usable.push_back(&r);
    for (const Candidate& m : candidates) {
        // Each candidate's function must be wrong, and the others right.
        const bool pdfMistake = m.description == kPdfN2;
        const bool lobeMistake = m.description == kExponentN;
        if (pdfMistake    ? ev.pdfRight || !ev.brdfRight || !ev.lobeRight
            : lobeMistake ? ev.lobeRight || !ev.brdfRight
                          : !ev.pdfRight || !ev.brdfRight || !ev.lobeRight)
            continue;
        bool all = !usable.empty(), distinguishes = false;
        for (const FurnaceRun* r : usable) {
            const Vec3 predicted = m.mean(*r->c);
            all = all && fits(*r, predicted);
            distinguishes = distinguishes || !fits(*r, r->exact);
        }
        if (all && distinguishes) return m.description;
    }
    // The lobe about the normal: right at normal incidence, and at oblique incidence its
    // directions miss the BRDF's lobe about the mirror direction, so a wrong mean there is low.
    bool normalRight = false, obliqueWrong = false, normalWrong = false, obliqueHigh = false;
    for (const FurnaceRun* r : usable) {
        const bool ok = fits(*r, r->exact);
        if (r->c->thetaR == 0.0) {
            normalRight = normalRight || ok;
            normalWrong = normalWrong || !ok;
        } else {
            obliqueWrong = obliqueWrong || !ok;
            obliqueHigh = obliqueHigh || (!ok && r->channel[0].mean > r->exact.x);
        }
    }
    if (normalRight && !normalWrong && obliqueWrong && !obliqueHigh && ev.pdfRight &&
        ev.brdfRight && ev.lobeRight)
        return kAboutNormal;
    return "";
}

void furnaceTest(TestContext& ctx, TestResult& r) {
    const std::vector<std::string> names =
        ctx.spec().params.at("cases").get<std::vector<std::string>>();
    const int samples = ctx.param("samples"), reps = ctx.param("reps");
    Verdicts v;
    std::vector<FurnaceRun> runs;
    for (std::size_t i = 0; i < names.size(); ++i) {
        std::size_t index = furnaceCases().size();
        for (std::size_t k = 0; k < furnaceCases().size(); ++k)
            if (furnaceCases()[k].name == names[i]) index = k;
        if (index == furnaceCases().size())
            throw std::invalid_argument("06_glossy/lab.json: no furnace case '" + names[i] + "'");
        FurnaceRun run;
        run.c = &furnaceCases()[index];
        run.exact = exactMean(*run.c);
        const std::vector<std::string> args{
            "furnace", arg("case", index), arg("samples", std::uint64_t(samples)),
            arg("reps", std::uint64_t(reps)), arg("seed", (ctx.seed() + i) % (1ULL << 62))};
        ctx.run(args);
        const std::vector<double>& e = ctx.values("estimates", 3 * std::size_t(reps));
        ctx.replayInFreshChild(args, {{"estimates", 3}}, std::size_t(reps));
        run.nonFinite = describeNonFinite(e, "estimates");
        std::vector<double> channel[3];
        for (std::size_t j = 0; j < e.size(); ++j)
            channel[j % 3].push_back(e[j]);
        for (int k = 0; k < 3; ++k)
            run.channel[k] = summarize(channel[k]);
        run.minimum = *std::min_element(e.begin(), e.end());
        const std::string where = names[i] + " (mirror " + num(run.c->thetaR * 180.0 / kPi) +
                                  "° from the normal, n = " + num(run.c->exponent) + ", " +
                                  std::to_string(samples) + " samples, " + std::to_string(reps) +
                                  " runs): ";
        if (!run.nonFinite.empty()) {
            v.check(false, where + run.nonFinite, r.details);
        } else {
            for (int k = 0; k < 3; ++k) {
                const Verdict t = judge(tTest(run.channel[k], run.exact[k]), ctx.alpha());
                v.check(t.pass,
                        where + kChannel[k] + " " + describeMean(run.channel[k], run.exact[k]) +
                            ", " + t.text,
                        r.details);
            }
        }
        runs.push_back(run);
    }
    finish(r, v, "glossyReflection() is unbiased: L·k_s·albedo inside a box of lights",
           "glossyReflection() is biased inside a box of lights");
    if (v.passed) return;
    // A name only on evidence: the furnace's mean cannot tell the functions apart (a pdf with
    // n+2 and a BRDF with n+1 both scale it by (n+1)/(n+2)), so look at each one's own values
    // first, and name a mistake only in a function that is wrong.
    const FurnaceEvidence ev = furnaceEvidence(ctx);
    r.diagnosis = diagnoseFurnace(runs, ev);
    if (r.diagnosis.empty()) {
        for (const std::string& line : ev.lines)
            r.details.push_back("diagnosis: " + line);
        double low = HUGE_VAL, high = -HUGE_VAL;
        for (const FurnaceRun& run : runs)
            if (run.nonFinite.empty() && run.exact.x > 0.0) {
                low = std::min(low, run.channel[0].mean / run.exact.x);
                high = std::max(high, run.channel[0].mean / run.exact.x);
            }
        if (low <= high)
            r.details.push_back("diagnosis: mean / exact (R) from " + num(low) + " to " +
                                num(high) + " over the cases");
    }
}

// ---------------------------------------------------------------------------------------------
// The glossy estimator where its rays meet a diffuse surface, from its front and from its back

void diffuseHitTest(TestContext& ctx, TestResult& r) {
    const int samples = ctx.param("samples"), reps = ctx.param("reps");
    const Vec3 exact = lab6::diffuseHitMean(), bound = lab6::diffuseHitBound();
    const char* const sideName[2] = {"the frame facing x", "the frame seen from its back"};
    Verdicts v;
    bool allZero[2] = {false, false}, sideFits[2] = {true, true}, finite[2] = {false, false};
    Summary summary[2][3];
    double lowest[2][3], highest[2][3];
    for (int side = 0; side < 2; ++side) {
        const std::vector<std::string> args{
            "diffuse", arg("side", std::uint64_t(side)), arg("samples", std::uint64_t(samples)),
            arg("reps", std::uint64_t(reps)),
            arg("seed", (ctx.seed() + std::uint64_t(side)) % (1ULL << 62))};
        ctx.run(args);
        const std::vector<double>& e = ctx.values("estimates", 3 * std::size_t(reps));
        ctx.replayInFreshChild(args, {{"estimates", 3}}, std::size_t(reps));
        const std::string where = std::string(sideName[side]) + " (" + std::to_string(samples) +
                                  " samples, " + std::to_string(reps) + " runs): ";
        if (const std::string bad = describeNonFinite(e, "estimates"); !bad.empty()) {
            v.check(false, where + bad, r.details);
            sideFits[side] = false;
            continue;
        }
        finite[side] = true;
        allZero[side] = std::all_of(e.begin(), e.end(), [](double x) { return x == 0.0; });
        for (int k = 0; k < 3; ++k) {
            std::vector<double> c;
            for (std::size_t j = std::size_t(k); j < e.size(); j += 3)
                c.push_back(e[j]);
            const double lo = *std::min_element(c.begin(), c.end()),
                         hi = *std::max_element(c.begin(), c.end());
            summary[side][k] = summarize(c);
            lowest[side][k] = lo;
            highest[side][k] = hi;
            // A little room above the bound for rounding; a wider range keeps the test valid.
            const double range = bound[k] * (1.0 + 1e-9);
            if (lo < 0.0 || hi > range) {
                v.check(false,
                        where + kChannel[k] + " an estimate of " + num(lo < 0.0 ? lo : hi) +
                            " outside [0, " + num(bound[k]) +
                            "], the range every sample of the contract lies in here",
                        r.details);
                sideFits[side] = false;
                continue;
            }
            const Verdict t = judge(
                empiricalBernsteinTest(summary[side][k], exact[k], range, lo, hi), ctx.alpha());
            sideFits[side] = sideFits[side] && t.pass;
            v.check(t.pass, where + kChannel[k] + " " + t.text, r.details);
        }
    }
    finish(r, v,
           "glossyReflection() is unbiased where its rays meet a diffuse surface from either side, "
           "or a light from behind",
           "glossyReflection() is biased where its rays meet a diffuse surface or a light from "
           "behind");
    if (v.passed) return;
    // Each mistake's own prediction. With the hit's normal facing away from the ray, the frame
    // seen from its back gets no direct light at all (directLight counts no light behind its
    // normal, and a point moved behind the surface has every shadow ray blocked): every estimate
    // there is exactly 0, while the side facing x is right.
    if (sideFits[0] && allZero[1]) {
        r.diagnosis = kBackSideDark;
        return;
    }
    // Counting a light's back side adds its emission wherever the rays meet the hole's light:
    // the mean exact + backEmissionExcess() on both sides, judged as the exact one is, on the range
    // that mistake allows.
    const Vec3 back = exact + lab6::backEmissionExcess();
    const Vec3 backRange = bound + kDiffuseHitSpecular * kDiffuseHitRadiance *
                                       ((kDiffuseHitExponent + 2.0) / (kDiffuseHitExponent + 1.0));
    bool fitsBack = finite[0] && finite[1];
    for (int side = 0; side < 2 && fitsBack; ++side)
        for (int k = 0; k < 3 && fitsBack; ++k)
            // A value outside the range makes the test invalid, which does not pass.
            fitsBack =
                judge(empiricalBernsteinTest(summary[side][k], back[k], backRange[k] * (1.0 + 1e-9),
                                             lowest[side][k], highest[side][k]),
                      ctx.alpha())
                    .pass;
    if (fitsBack && !sideFits[0] && !sideFits[1]) {
        r.diagnosis = kBackEmission;
        return;
    }
    std::string ratios;
    for (int side = 0; side < 2; ++side)
        if (finite[side])
            ratios += (ratios.empty() ? "" : ", ") + num(summary[side][0].mean / exact.x) +
                      " with " + sideName[side];
    if (!ratios.empty()) r.details.push_back("diagnosis: mean / exact (R) " + ratios);
}

CheckCount perExponent(int perOne) {
    return [perOne](const TestSpec&) { return perOne * int(lobeExponents().size()); };
}

} // namespace

static std::vector<TestDefinition> lab06Tests() {
    return {
        {"lobe_distribution", perExponent(1), lobeDistribution},
        {"lobe_jacobian", perExponent(1), lobeJacobian},
        {"lobe_pdf", fixedChecks(0), lobePdf},
        {"lobe_stress", fixedChecks(int(singularCases().size())), lobeStress},
        {"reflect", fixedChecks(0), reflectTest},
        {"brdf", fixedChecks(0), brdfTest},
        {"brdf_energy", fixedChecks(0), energyTest},
        {"glossy_furnace", [](const TestSpec& t) { return 3 * int(t.params.at("cases").size()); },
         furnaceTest},
        {"glossy_diffuse_hit", fixedChecks(6), diffuseHitTest},
        {"images", imageChecks(), gradeImages},
    };
}

MCLAB_REGISTER_LAB("06_glossy", lab06Tests);

} // namespace mc::grade
