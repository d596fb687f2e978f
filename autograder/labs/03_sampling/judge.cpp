// Lab 3's tests: uniform sampling of the unit disc (rejection, polar, concentric) and of a
// triangle (barycentrics, and a point of a 3D triangle), with their pdfs.
//
// Every test goes through the inputs: the warps are evaluated at u's the grader chooses and the
// results compared with what the mathematics requires (the exact density over each histogram
// cell, the Jacobian of the map, the domain), never with the reference's own outputs. So a
// solution that orders its random numbers differently, or uses another correct map, passes.

#include "core/estimator_checks.h"
#include "core/heatmap_svg.h"
#include "core/lab_registry.h"
#include "labs/03_sampling/catalogue.h"

#include <algorithm>
#include <climits>
#include <cmath>

namespace mc::grade {

namespace {

using namespace lab3;

enum class Sampler { Rejection, Polar, Concentric, Triangle, TrianglePoint };

struct SamplerInfo {
    const char* function;
    bool disc;
    Map map;
};

SamplerInfo info(Sampler s) {
    switch (s) {
    case Sampler::Rejection:
        return {"sampleDiscRejection", true, Map::Polar};
    case Sampler::Polar:
        return {"squareToDiscPolar", true, Map::Polar};
    case Sampler::Concentric:
        return {"squareToDiscConcentric", true, Map::Concentric};
    case Sampler::Triangle:
        return {"squareToTriangle", false, Map::Triangle};
    case Sampler::TrianglePoint:
        return {"sampleTrianglePoint", false, Map::TrianglePoint};
    }
    return {"?", true, Map::Polar};
}

const char* mapFunction(Map m) {
    switch (m) {
    case Map::Polar:
        return "squareToDiscPolar";
    case Map::Concentric:
        return "squareToDiscConcentric";
    case Map::Triangle:
        return "squareToTriangle";
    case Map::TrianglePoint:
        return "sampleTrianglePoint";
    }
    return "?";
}

std::string str(std::size_t v) {
    return std::to_string(v);
}

std::string arg(const char* key, std::uint64_t v) {
    return std::string(key) + "=" + std::to_string(v);
}

std::string point(Vec2 p) {
    return "(" + num(p.x) + ", " + num(p.y) + ")";
}

// "Within rounding" for the domain of a warp's output.
constexpr double kDomainSlack = 1e-12;

bool inDisc(Vec2 p) {
    return p.x * p.x + p.y * p.y <= 1.0 + kDomainSlack;
}

bool inTriangle(Vec2 b) {
    return b.x >= -kDomainSlack && b.y >= -kDomainSlack && b.x + b.y <= 1.0 + kDomainSlack;
}

// ---------------------------------------------------------------------------------------------
// 3D triangles

// A point's barycentrics in a triangle, and how far it lies outside it: the larger of its
// distance to the triangle's plane and its distance beyond the edges (b_k < 0 times the height
// over edge k). Computed from differences to the point, so a point of a far, small triangle
// loses no more than the rounding of its own coordinates.
struct Barycentric {
    double b0 = 0, b1 = 0, b2 = 0, outside = 0;
};

Barycentric barycentric(const TestTriangle& t, const Vec3& p) {
    const Vec3 n = glm::cross(t.p1 - t.p0, t.p2 - t.p0);
    const double nn = glm::dot(n, n), len = std::sqrt(nn);
    Barycentric b;
    b.b0 = glm::dot(glm::cross(t.p1 - p, t.p2 - p), n) / nn;
    b.b1 = glm::dot(glm::cross(t.p2 - p, t.p0 - p), n) / nn;
    b.b2 = glm::dot(glm::cross(t.p0 - p, t.p1 - p), n) / nn;
    b.outside = std::fabs(glm::dot(p - t.p0, n)) / len;
    const double edge[3] = {glm::length(t.p2 - t.p1), glm::length(t.p0 - t.p2),
                            glm::length(t.p1 - t.p0)};
    const double bs[3] = {b.b0, b.b1, b.b2};
    for (int k = 0; k < 3; ++k)
        if (bs[k] < 0.0) b.outside = std::max(b.outside, -bs[k] * len / edge[k]);
    return b;
}

// The length that "relative to the triangle" refers to: its largest coordinate or its
// diameter, whichever is larger (a point of a far triangle carries the rounding of its
// coordinates, whatever the triangle's size).
double triangleScale(const TestTriangle& t) {
    double s = 0.0;
    for (const Vec3& p : {t.p0, t.p1, t.p2})
        for (int k = 0; k < 3; ++k)
            s = std::max(s, std::fabs(p[k]));
    return std::max(
        {s, glm::length(t.p1 - t.p0), glm::length(t.p2 - t.p1), glm::length(t.p0 - t.p2)});
}

// The triangle's area, in extended precision (the edge vectors of a far triangle are exact).
double triangleArea(const TestTriangle& t) {
    long double e[2][3];
    for (int k = 0; k < 3; ++k) {
        e[0][k] = (long double)t.p1[k] - t.p0[k];
        e[1][k] = (long double)t.p2[k] - t.p0[k];
    }
    const long double c0 = e[0][1] * e[1][2] - e[0][2] * e[1][1],
                      c1 = e[0][2] * e[1][0] - e[0][0] * e[1][2],
                      c2 = e[0][0] * e[1][1] - e[0][1] * e[1][0];
    return double(0.5L * std::sqrt(c0 * c0 + c1 * c1 + c2 * c2));
}

// ---------------------------------------------------------------------------------------------
// Histograms and their figures

std::vector<double> histogram(const std::vector<double>& xy, const Grid& g) {
    std::vector<double> h(std::size_t(g.nx) * g.ny + 1, 0.0);
    for (std::size_t k = 0; k + 1 < xy.size(); k += 2) {
        const double fx = (xy[k] - g.x0) / (g.x1 - g.x0), fy = (xy[k + 1] - g.y0) / (g.y1 - g.y0);
        if (!(fx >= 0.0 && fx <= 1.0 && fy >= 0.0 && fy <= 1.0)) {
            h.back() += 1.0;
            continue;
        }
        // The closed grid: a point on its far edge (b₀ = 1 at u₁ = 0) counts in the last cell.
        const int i = std::min(g.nx - 1, int(fx * g.nx)), j = std::min(g.ny - 1, int(fy * g.ny));
        h[std::size_t(j) * g.nx + i] += 1.0;
    }
    return h;
}

std::vector<double> densityPanel(const std::vector<double>& counts, const Grid& g, double n) {
    std::vector<double> d(counts.begin(), counts.end() - 1);
    for (double& v : d)
        v /= n * g.cellArea();
    return d;
}

std::vector<Vec2> domainOutline(bool disc) {
    return disc ? unitCircleOutline() : std::vector<Vec2>{{0, 0}, {1, 0}, {0, 1}};
}

void attachHistogram(TestContext& ctx, TestResult& r, const std::string& function, bool disc,
                     const Grid& g, const std::vector<double>& observed,
                     const std::vector<double>& expected, const std::vector<double>& xy, double n) {
    HeatMapFigure f;
    f.title = function + ": observed against expected density" +
              (disc ? "" : " (barycentrics b0 across, b1 up)");
    f.x0 = g.x0;
    f.x1 = g.x1;
    f.y0 = g.y0;
    f.y1 = g.y1;
    f.maps.push_back({"observed (your samples)", g.nx, g.ny, densityPanel(observed, g, n)});
    f.maps.push_back({"expected (uniform)", g.nx, g.ny, densityPanel(expected, g, n)});
    f.pointsTitle = "the first 3000 samples";
    f.points.assign(xy.begin(), xy.begin() + std::min<std::size_t>(xy.size(), 6000));
    f.outline = domainOutline(disc);
    ctx.attachSvg(r, "histogram.svg", function + ": observed against expected density",
                  heatMapSvg(f));
}

// The closest catalogued mistake: the one whose exact density the histogram fits best, among
// those the chi-square does not reject at the test's α. Only runs after a test failed, so it
// adds nothing to the false-failure probability.
std::string closestMistake(const std::vector<double>& observed, const Grid& g, double n,
                           const std::vector<PlaneDensity>& mistakes, double alpha,
                           std::string& line) {
    const PlaneDensity* best = nullptr;
    double bestP = -1.0;
    for (const PlaneDensity& m : mistakes) {
        ChiSquareResult chi = chiSquareGoodnessOfFit(observed, expectedCounts(m, g, n));
        if (chi.valid && chi.p >= alpha && chi.p > bestP) {
            best = &m;
            bestP = chi.p;
        }
    }
    if (!best) {
        line = "diagnosis: the histogram matches none of the catalogued mistakes";
        return "";
    }
    line = "diagnosis: the histogram fits the density of a catalogued mistake (chi-square p = " +
           formatNumber(bestP) + "): " + best->description;
    return best->description;
}

// The fraction of disc points on the rim, |p| = 1 to 1e-9: none for a density.
double rimFraction(const std::vector<double>& xy) {
    std::size_t rim = 0;
    for (std::size_t k = 0; k + 1 < xy.size(); k += 2)
        rim += std::fabs(xy[k] * xy[k] + xy[k + 1] * xy[k + 1] - 1.0) < 1e-9;
    return xy.empty() ? 0.0 : double(rim) / double(xy.size() / 2);
}

// ---------------------------------------------------------------------------------------------
// The distribution tests

void distribution(TestContext& ctx, TestResult& r, Sampler s) {
    const SamplerInfo si = info(s);
    const std::string fn = si.function;
    const int cells = ctx.param("cells");
    const Grid g = si.disc ? discGrid(cells) : triangleGrid(cells);
    const double domainArea = si.disc ? kPi : 0.5;
    const std::size_t n =
        std::size_t(std::llround(ctx.paramNumber("per_cell") * domainArea / g.cellArea()));
    const std::size_t dim = s == Sampler::TrianglePoint ? 3 : 2;
    if (s == Sampler::Rejection) {
        ctx.run({"rejection", arg("n", n), arg("seed", ctx.seed())});
    } else {
        const std::vector<std::string> args{"warp", arg("map", int(si.map)), arg("n", n),
                                            arg("seed", ctx.seed())};
        ctx.run(args);
        // A warp is a function of its input: a fresh process must map a few of the same inputs
        // to the same points, bit for bit (docs/autograder.md, "What the grader verifies
        // itself").
        ctx.replayInFreshChild(args, {{"points", dim}}, n);
    }
    const std::vector<double>& raw = ctx.values("points", n * dim);
    requireFinite(raw, fn + " points");

    // The points in the histogram's plane, and which lie outside the domain.
    std::vector<double> xy;
    xy.reserve(2 * n);
    std::size_t outside = 0;
    std::string firstOutside;
    const TestTriangle tri = distributionTriangle();
    const double scale = triangleScale(tri);
    const std::vector<Vec2> us =
        s == Sampler::Rejection ? std::vector<Vec2>{} : uniformInputs(ctx.seed(), n);
    for (std::size_t k = 0; k < n; ++k) {
        Vec2 p;
        bool in;
        if (dim == 3) {
            const Barycentric b = barycentric(tri, {raw[3 * k], raw[3 * k + 1], raw[3 * k + 2]});
            p = {b.b0, b.b1};
            in = b.outside <= 1e-12 * scale;
        } else {
            p = {raw[2 * k], raw[2 * k + 1]};
            in = si.disc ? inDisc(p) : inTriangle(p);
        }
        xy.push_back(p.x);
        xy.push_back(p.y);
        if (!in && outside++ == 0)
            firstOutside = (us.empty() ? "" : "u = " + point(us[k]) + " gave ") +
                           (si.disc ? "(x, y) = " : "(b0, b1) = ") + point(p);
    }
    Verdicts v;
    v.check(outside == 0,
            str(outside) + " of " + str(n) + " points outside the " +
                (si.disc ? "unit disc" : "triangle") +
                (outside ? " (the first: " + firstOutside + ")" : ""),
            r.details);

    const std::vector<double> observed = histogram(xy, g);
    const std::vector<double> expected =
        expectedCounts(si.disc ? uniformDisc() : uniformTriangle(), g, double(n));
    const ChiSquareResult chi = chiSquareGoodnessOfFit(observed, expected);
    const Verdict t = judge(chi, ctx.alpha());
    std::string worst;
    if (!t.pass && chi.worstCell + 1 < observed.size()) {
        const int i = int(chi.worstCell) % g.nx, j = int(chi.worstCell) / g.nx;
        worst = "; the worst cell, [" + num(g.cx(i)) + ", " + num(g.cx(i + 1)) + "] x [" +
                num(g.cy(j)) + ", " + num(g.cy(j + 1)) + "], holds " + num(chi.worstObserved) +
                " points, " + num(chi.worstExpected) + " expected";
    } else if (!t.pass && chi.worstCell + 1 == observed.size()) {
        worst = "; " + num(observed.back()) + " points outside the histogram's grid";
    }
    v.check(t.pass,
            "chi-square of " + str(n) + " points in " + str(cells) + " x " + str(cells) +
                " cells (about " + num(ctx.paramNumber("per_cell")) +
                " expected in a whole cell; cut cells from the exact area) against the uniform "
                "density: " +
                t.text + worst,
            r.details);
    attachHistogram(ctx, r, fn, si.disc, g, observed, expected, xy, double(n));

    r.status = v.passed ? Status::Passed : Status::Failed;
    r.summary = v.passed ? fn + "() is uniform on the " + (si.disc ? "disc" : "triangle")
                         : fn + "() is not uniform on the " + (si.disc ? "disc" : "triangle");
    if (v.passed) return;
    if (si.disc && rimFraction(xy) > 0.005) {
        r.diagnosis = kRimMistake;
        r.details.push_back("diagnosis: " + num(100.0 * rimFraction(xy)) +
                            "% of the points lie on the circle |p| = 1");
        return;
    }
    std::string line;
    r.diagnosis = closestMistake(observed, g, double(n),
                                 si.disc ? discMistakes() : triangleMistakes(), ctx.alpha(), line);
    r.details.push_back(line);
}

// ---------------------------------------------------------------------------------------------
// The rejection sampler's draws

void acceptance(TestContext& ctx, TestResult& r) {
    const std::size_t n = std::size_t(ctx.param("n"));
    ctx.run({"rejection", arg("n", n), arg("seed", ctx.seed())});
    const std::vector<double>& pts = ctx.values("points", 2 * n);
    const std::vector<double>& draws = ctx.values("draws", n);
    requireFinite(pts, "sampleDiscRejection points");
    std::size_t lost = 0, none = 0, odd = 0;
    double total = 0.0;
    for (double d : draws) {
        lost += d < 0.0;
        none += d == 0.0;
        odd += d > 0.0 && std::fmod(d, 2.0) != 0.0;
        total += std::max(d, 0.0);
    }
    Verdicts v;
    const double rate = kPi / 4.0;
    if (lost) {
        v.check(false,
                "a call drew more than 512 numbers from the generator, or replaced it (the probe "
                "counts draws by stepping a copy of the generator until it matches)",
                r.details);
    } else if (none) {
        v.check(false,
                str(none) + " of " + str(n) +
                    " calls drew no number from the generator they were given: draw with "
                    "rng.uniform(), not another generator",
                r.details);
    } else if (odd) {
        v.check(false,
                str(odd) + " calls drew an odd number of values: each attempt draws two, x and y",
                r.details);
    } else {
        // n accepted points after T attempts: T - n failures follow a negative binomial, whose
        // tails are exactly binomial ones: P(T >= t) = P(Bin(t-1, p) <= n-1) and
        // P(T <= t) = P(Bin(t, p) >= n).
        const std::uint64_t attempts = std::uint64_t(total / 2.0);
        const HypothesisTest high = binomialTest(n - 1, attempts - 1, rate, Tail::Less);
        const HypothesisTest low = binomialTest(n, attempts, rate, Tail::Greater);
        HypothesisTest h = high;
        h.test = "negative binomial (exact binomial tails), two-sided";
        h.p = std::min(1.0, 2.0 * std::min(high.p, low.p));
        h.valid = high.valid && low.valid;
        h.label = "accepted " + str(n) + " of " + str(attempts) + " attempts";
        const Verdict t = judge(h, ctx.alpha());
        v.check(t.pass,
                "acceptance rate " + num(double(n) / double(attempts)) + " (" + str(n) +
                    " points from " + str(attempts) +
                    " pairs of numbers) against pi/4 = " + num(rate) + ": " + t.text,
                r.details);
        if (!t.pass && attempts == n)
            r.details.push_back("every call drew exactly two numbers: nothing was rejected");
    }
    r.status = v.passed ? Status::Passed : Status::Failed;
    r.summary = v.passed ? "sampleDiscRejection() accepts pi/4 of its attempts, as it should"
                         : "sampleDiscRejection() does not draw as rejection sampling does";
    if (!v.passed && rimFraction(pts) > 0.005) r.diagnosis = kRimMistake;
}

// ---------------------------------------------------------------------------------------------
// The Jacobian of the warps

// The chi-square of a warp's points against the uniform density (the distribution tests' method:
// `cells` x `cells` cells, about `perCell` points expected in a whole one), at the test's α. For
// the Jacobian test of a many-to-one map, whose density the Jacobian alone does not fix.
HypothesisTest warpUniformity(TestContext& ctx, Map map, int cells, double perCell,
                              std::uint64_t seed) {
    const bool disc = map == Map::Polar || map == Map::Concentric;
    const Grid g = disc ? discGrid(cells) : triangleGrid(cells);
    const std::size_t n = std::size_t(std::llround(perCell * (disc ? kPi : 0.5) / g.cellArea()));
    const std::size_t dim = map == Map::TrianglePoint ? 3 : 2;
    ctx.run({"warp", arg("map", int(map)), arg("n", n), arg("seed", seed)});
    const std::vector<double>& raw = ctx.values("points", n * dim);
    requireFinite(raw, std::string(mapFunction(map)) + " points");
    const TestTriangle tri = distributionTriangle();
    std::vector<double> xy;
    xy.reserve(2 * n);
    for (std::size_t k = 0; k < n; ++k) {
        if (dim == 3) {
            const Barycentric b = barycentric(tri, {raw[3 * k], raw[3 * k + 1], raw[3 * k + 2]});
            xy.push_back(b.b0);
            xy.push_back(b.b1);
        } else {
            xy.push_back(raw[2 * k]);
            xy.push_back(raw[2 * k + 1]);
        }
    }
    ChiSquareResult chi = chiSquareGoodnessOfFit(
        histogram(xy, g), expectedCounts(disc ? uniformDisc() : uniformTriangle(), g, double(n)));
    chi.label = str(n) + " points in " + str(std::size_t(cells)) + " x " + str(std::size_t(cells)) +
                " cells, " + chi.label;
    return chi;
}

// The probability a catalogued density puts outside the domain (the cells the uniform density
// leaves empty, and beyond the grid): a mistake that puts much there is contradicted by a map
// whose images all lie inside.
double massOutside(const PlaneDensity& m, const PlaneDensity& uniform, const Grid& g) {
    const std::vector<double> pm = expectedCounts(m, g, 1.0), pu = expectedCounts(uniform, g, 1.0);
    double out = 0.0;
    for (std::size_t c = 0; c < pm.size(); ++c)
        if (pu[c] == 0.0) out += pm[c];
    double total = 0.0;
    for (double q : pm)
        total += q;
    return out + std::max(0.0, 1.0 - total);
}

void jacobian(TestContext& ctx, TestResult& r, const std::vector<Map>& maps) {
    const std::size_t n = std::size_t(ctx.param("n"));
    const double tolerance = ctx.paramNumber("tolerance");
    const std::vector<Vec2> us = jacobianInputs(ctx.seed(), n);
    const TestTriangle tri = distributionTriangle();
    const double area = triangleArea(tri);
    Verdicts v;
    for (Map map : maps) {
        const std::string fn = mapFunction(map);
        const bool disc = map == Map::Polar || map == Map::Concentric;
        const std::string kind = disc ? "disc" : map == Map::Triangle ? "triangle" : "point";
        const std::string pdfFn = disc                   ? "uniformDiscPdf"
                                  : map == Map::Triangle ? "uniformTrianglePdf"
                                                         : "trianglePointPdf";
        const double uniform = disc ? kInvPi : map == Map::Triangle ? 2.0 : 1.0 / area;
        ctx.run({"jacobian", arg("map", int(map)), arg("n", n), arg("seed", ctx.seed())});
        const std::size_t dim = map == Map::TrianglePoint ? 3 : 2;
        const std::vector<double>& pts = ctx.values("points", n * 5 * dim);
        const std::vector<double>& pdf = ctx.values("pdf", n);
        requireFinite(pts, fn + " points");
        requireFinite(pdf, pdfFn + " values");
        const std::vector<PlaneDensity>& mistakes = disc ? discMistakes() : triangleMistakes();
        std::vector<bool> fits(mistakes.size(), true);
        std::size_t seams = 0, used = 0, inside = 0, imagesOutside = 0;
        double worst = 0.0, pdfLow = HUGE_VAL, pdfHigh = -HUGE_VAL;
        // pdf(warp(u)) |det J(u)| is the number of preimages of warp(u) for a uniform map that is
        // one-to-one almost everywhere on each piece: 1 for a bijection, k for a k-to-1 map (the
        // fold of the square onto the triangle gives 2). Its smallest and largest integer values.
        long kLow = LONG_MAX, kHigh = 0;
        std::string worstAt;
        for (std::size_t i = 0; i < n; ++i) {
            auto P = [&](int k) {
                const double* q = &pts[(5 * i + std::size_t(k)) * dim];
                return Vec3(q[0], q[1], dim == 3 ? q[2] : 0.0);
            };
            const std::array<Vec2, 5> st = jacobianStencil(us[i]);
            const Vec2 u = us[i];
            auto det = [&](const Vec3& a, const Vec3& b) {
                return dim == 2 ? std::fabs(a.x * b.y - a.y * b.x) : glm::length(glm::cross(a, b));
            };
            const double central =
                det((P(1) - P(2)) / (st[1].x - st[2].x), (P(3) - P(4)) / (st[3].y - st[4].y));
            const double forward =
                det((P(1) - P(0)) / (st[1].x - u.x), (P(3) - P(0)) / (st[3].y - u.y));
            const double backward =
                det((P(0) - P(2)) / (u.x - st[2].x), (P(0) - P(4)) / (u.y - st[4].y));
            // The one-sided differences agree with the central one where the map is smooth;
            // where they do not, the stencil straddles a seam of the student's map: skip it.
            const double slack = 1e-3 * std::max(central, 1e-300);
            if (std::fabs(forward - central) > slack || std::fabs(backward - central) > slack) {
                ++seams;
                continue;
            }
            ++used;
            const double ratio = pdf[i] * central;
            // Its distance from the nearest positive integer k, relative to k.
            const long k = std::isfinite(ratio) ? std::max(1L, std::lround(ratio)) : 1L;
            const double off = std::fabs(ratio - double(k)) / double(k);
            if (!(off <= worst)) {
                worst = off;
                worstAt = "u = " + point(u) + ": " + numTo(ratio, 0.1 * tolerance);
            }
            if (off <= tolerance) {
                kLow = std::min(kLow, k);
                kHigh = std::max(kHigh, k);
            }
            // The image in the plane of the catalogue's densities.
            Vec2 image{P(0).x, P(0).y};
            double toPlane = 1.0; // density per plane area -> per the pdf's measure
            if (dim == 3) {
                const Barycentric b = barycentric(tri, P(0));
                image = {b.b0, b.b1};
                toPlane = 1.0 / (2.0 * area);
            }
            const double truth = (disc ? uniformDisc() : uniformTriangle()).at(image) * toPlane;
            if (!(truth > 0.0)) ++imagesOutside;
            if (truth > 0.0) {
                ++inside;
                pdfLow = std::min(pdfLow, pdf[i] / uniform);
                pdfHigh = std::max(pdfHigh, pdf[i] / uniform);
            }
            for (std::size_t m = 0; m < mistakes.size(); ++m) {
                const double q = mistakes[m].at(image) * toPlane;
                const double predicted = q > 0.0 ? pdf[i] / q : HUGE_VAL;
                if (!(std::fabs(ratio - predicted) <= 1e-4 * std::max(1.0, predicted)))
                    fits[m] = false;
            }
        }
        const bool integral = seams * 10 <= n && worst <= tolerance && used > 0;
        const bool oneToOne = integral && kHigh == 1;
        v.check(
            integral,
            fn + " with " + pdfFn + ": pdf(warp(u)) |det J(u)| at " + str(used) +
                " random u (central differences" +
                (seams ? ", " + str(seams) + " skipped beside a seam" : std::string()) + "): " +
                (oneToOne   ? "1 at every u, a one-to-one map; largest |value - 1| = " + num(worst)
                 : integral ? (kLow == kHigh ? str(std::size_t(kHigh)) + " at every u"
                                             : "an integer from " + str(std::size_t(kLow)) +
                                                   " to " + str(std::size_t(kHigh))) +
                                  ": a many-to-one map, each point reached from that many u"
                            : "largest distance from an integer (the number of u that reach the "
                              "point), relative: " +
                                  atMostText(worst, tolerance)) +
                (integral || worstAt.empty() ? "" : ", at " + worstAt),
            r.details);
        if (integral && !oneToOne) {
            // A k-to-1 map has the uniform density only if every point has k preimages, which
            // the Jacobian cannot see: its own points must pass the distribution test, and the
            // pdf must be the uniform density at them (a pdf k times too large with a one-to-one
            // map gives the same products).
            const bool pdfUniform = inside == used && std::fabs(pdfLow - 1.0) <= 1e-9 &&
                                    std::fabs(pdfHigh - 1.0) <= 1e-9;
            v.check(pdfUniform,
                    pdfFn + " at the " + str(used) + " images: " +
                        (pdfUniform ? "the uniform density " + num(uniform)
                                    : "from " + numTo(pdfLow, 1e-10) + " to " +
                                          numTo(pdfHigh, 1e-10) + " times the uniform density, " +
                                          str(used - inside) + " images outside the domain"),
                    r.details);
            const Verdict t =
                judge(warpUniformity(ctx, map, ctx.param("chi_cells"),
                                     ctx.paramNumber("chi_per_cell"), ctx.seed() ^ 0x6a09e667ULL),
                      ctx.alpha());
            v.check(t.pass,
                    fn +
                        " as a many-to-one map: chi-square of its points against the uniform "
                        "density: " +
                        t.text,
                    r.details);
            if (!pdfUniform && inside == used && std::fabs(pdfHigh / pdfLow - 1.0) < 1e-9) {
                r.diagnosis = pdfMistake(kind, pdfLow);
                r.details.push_back("diagnosis: " + pdfFn + " is " + num(pdfLow) +
                                    " times the uniform density" +
                                    (r.diagnosis.empty() ? "" : ": " + r.diagnosis));
            } else if (!t.pass && r.diagnosis.empty()) {
                r.details.push_back(
                    "diagnosis: pdf(warp(u)) |det J(u)| is a whole number at every u, but " + fn +
                    "'s points are not uniform: it reaches some parts of the domain from more u "
                    "than others (the histogram of the distribution test shows where)");
            }
            continue;
        }
        if (integral || !r.diagnosis.empty()) continue;
        if (seams * 10 > n) {
            r.details.push_back("diagnosis: " + fn +
                                " is not smooth: its one-sided differences disagree at " +
                                str(seams) + " of " + str(n) + " u");
            continue;
        }
        // A pdf off by a constant factor, or a catalogued map: ratio = pdf / (mistake's density).
        if (inside > 0 && std::fabs(pdfHigh / pdfLow - 1.0) < 1e-9 &&
            std::fabs(pdfLow - 1.0) > 1e-9) {
            r.diagnosis = pdfMistake(kind, pdfLow);
            r.details.push_back("diagnosis: " + pdfFn + " is " + num(pdfLow) +
                                " times the uniform density" +
                                (r.diagnosis.empty() ? "" : ": " + r.diagnosis));
            continue;
        }
        // A mistake that puts a share q of its points outside the domain is contradicted when
        // none of the images is outside and (1 - q)^used < 1e-6.
        const Grid fitGrid = disc ? discGrid(30) : triangleGrid(30);
        const PlaneDensity& uniformDensity = disc ? uniformDisc() : uniformTriangle();
        for (std::size_t m = 0; m < mistakes.size(); ++m)
            if (fits[m] && imagesOutside == 0 &&
                std::pow(1.0 - massOutside(mistakes[m], uniformDensity, fitGrid), double(used)) <
                    1e-6)
                fits[m] = false;
        for (std::size_t m = 0; m < mistakes.size() && used > 0; ++m)
            if (fits[m]) {
                r.diagnosis = mistakes[m].description;
                r.details.push_back("diagnosis: the Jacobian at every u is that of a catalogued "
                                    "mistake: " +
                                    r.diagnosis);
                break;
            }
        if (r.diagnosis.empty())
            r.details.push_back("diagnosis: matches none of the catalogued mistakes");
    }
    r.status = v.passed ? Status::Passed : Status::Failed;
    r.summary =
        v.passed
            ? "pdf(warp(u)) |det J(u)| counts the u that reach each point: each "
              "warp's pdf is its density"
            : "pdf(warp(u)) |det J(u)| does not fit the warp's density: the warp or its pdf is "
              "wrong";
}

// ---------------------------------------------------------------------------------------------
// The pdfs of the plane

void planePdf(TestContext& ctx, TestResult& r, bool disc) {
    const int cells = ctx.param("cells");
    const double integralTolerance = ctx.paramNumber("integral_tolerance"),
                 cutTolerance = ctx.paramNumber("cut_cell_tolerance");
    const std::string fn = disc ? "uniformDiscPdf" : "uniformTrianglePdf";
    const Grid g = disc ? discGrid(cells) : triangleGrid(cells);
    const std::vector<PdfPoint> special = disc ? discPdfPoints() : trianglePdfPoints();
    ctx.run({"pdf", arg("kind", disc ? 0 : 1), arg("cells", std::uint64_t(cells))});
    const std::vector<double>& means =
        ctx.values("cell_means", std::size_t(cells) * std::size_t(cells));
    const std::vector<double>& at = ctx.values("special", special.size());
    requireFinite(means, fn + " values");
    requireFinite(at, fn + " values");
    const double c = disc ? kInvPi : 2.0;
    const PlaneDensity& exact = disc ? uniformDisc() : uniformTriangle();
    Verdicts v;

    double integral = 0.0;
    for (double m : means)
        integral += m * g.cellArea();
    v.check(std::fabs(integral - 1.0) <= integralTolerance,
            "integral over the " + std::string(disc ? "disc" : "triangle") + ": " +
                withinText(integral, 1.0, integralTolerance) + ", by a " +
                str(std::size_t(kLatticePoints)) + "-point lattice in each of " +
                str(std::size_t(cells) * cells) + " cells",
            r.details);

    std::size_t bad = 0;
    std::string first;
    for (std::size_t k = 0; k < special.size(); ++k) {
        const double want = special[k].inside ? c : 0.0;
        const bool ok = special[k].inside ? std::fabs(at[k] - c) <= 1e-9 * c : at[k] == 0.0;
        if (!ok && bad++ == 0)
            first = fn + point(special[k].p) + " = " + numPair(at[k], want).first + ", should be " +
                    numPair(at[k], want).second;
    }
    v.check(bad == 0,
            str(special.size() - bad) + " of " + str(special.size()) +
                " points inside, on the edge of and outside the domain give the right value" +
                (bad ? " (" + first + ")" : ""),
            r.details);

    // Cell by cell against the exact density: whole cells to rounding, cut cells within the
    // lattice's error.
    std::size_t wrongCells = 0;
    double worstCut = 0.0;
    std::string firstCell;
    std::vector<double> exactDensity;
    for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
            const double want = exact.cellProbability(g, i, j) / g.cellArea();
            exactDensity.push_back(want);
            const double got = means[std::size_t(j) * g.nx + i];
            const bool whole = std::fabs(want - c) <= 1e-12 * c || want == 0.0;
            if (!whole) worstCut = std::max(worstCut, std::fabs(got - want) / c);
            const bool ok = whole ? std::fabs(got - want) <= 1e-9 * c
                                  : std::fabs(got - want) <= cutTolerance * c;
            if (!ok && wrongCells++ == 0)
                firstCell = "[" + num(g.cx(i)) + ", " + num(g.cx(i + 1)) + "] x [" + num(g.cy(j)) +
                            ", " + num(g.cy(j + 1)) + "]: mean " + numPair(got, want).first +
                            ", exact " + numPair(got, want).second;
        }
    v.check(wrongCells == 0,
            "mean of the pdf over each of the histograms' cells against the density the samples "
            "are tested against: " +
                str(wrongCells) +
                " cells differ (whole cells to 1e-9; cells cut by the edge within " +
                num(cutTolerance) + " of the density, largest difference " + num(worstCut) + ")" +
                (wrongCells ? "; the first: " + firstCell : ""),
            r.details);

    HeatMapFigure f;
    f.title = fn + ": your pdf against the uniform density, cell by cell";
    f.x0 = g.x0;
    f.x1 = g.x1;
    f.y0 = g.y0;
    f.y1 = g.y1;
    f.maps.push_back({"your pdf (cell means)", g.nx, g.ny, means});
    f.maps.push_back({"uniform density", g.nx, g.ny, exactDensity});
    f.outline = domainOutline(disc);
    ctx.attachSvg(r, "pdf.svg", fn + " against the uniform density", heatMapSvg(f));

    r.status = v.passed ? Status::Passed : Status::Failed;
    r.summary = v.passed ? fn + "() is " + (disc ? "1/pi" : "2") + " on the domain and 0 outside"
                         : fn + "() is not the uniform density";
    if (!v.passed) {
        // The first special point is inside (the centre, a vertex): the ratio there.
        const double ratio = at[0] / c;
        r.diagnosis = pdfMistake(disc ? "disc" : "triangle", ratio);
        if (!r.diagnosis.empty()) r.details.push_back("diagnosis: " + r.diagnosis);
    }
}

// ---------------------------------------------------------------------------------------------
// Stress: edge-case inputs, and extreme triangles

void warpStress(TestContext& ctx, TestResult& r) {
    const std::vector<Vec2> us = stressInputs();
    Verdicts v;
    for (Map map : {Map::Polar, Map::Concentric, Map::Triangle}) {
        const std::string fn = mapFunction(map);
        const bool disc = map != Map::Triangle;
        ctx.run({"stress", arg("map", int(map))});
        const std::vector<double>& pts = ctx.values("points", 2 * us.size());
        std::size_t bad = 0;
        std::string first;
        for (std::size_t k = 0; k < us.size(); ++k) {
            const Vec2 p{pts[2 * k], pts[2 * k + 1]};
            const bool ok =
                std::isfinite(p.x) && std::isfinite(p.y) && (disc ? inDisc(p) : inTriangle(p));
            if (!ok && bad++ == 0) first = "u = " + point(us[k]) + " gave " + point(p);
        }
        v.check(bad == 0,
                fn + " at " + str(us.size()) +
                    " edge-case u (0, 1 - 2^-53, cell borders, the diagonals): " + str(bad) +
                    " results not finite or outside the " + (disc ? "disc" : "triangle") +
                    (bad ? " (the first: " + first + ")" : ""),
                r.details);
        if (!bad || !r.diagnosis.empty()) continue;
        for (const PlaneDensity& m : disc ? discMistakes() : triangleMistakes()) {
            if (!m.map) continue;
            bool same = true;
            for (std::size_t k = 0; k < us.size() && same; ++k) {
                const Vec2 want = m.map(us[k]);
                same = std::fabs(pts[2 * k] - want.x) <= 1e-9 &&
                       std::fabs(pts[2 * k + 1] - want.y) <= 1e-9;
            }
            if (same) {
                r.diagnosis = m.description;
                r.details.push_back("diagnosis: the results are those of a catalogued mistake: " +
                                    m.description);
                break;
            }
        }
    }
    r.status = v.passed ? Status::Passed : Status::Failed;
    r.summary = v.passed ? "every warp stays finite and in its domain at the edge cases"
                         : "a warp leaves its domain (or is not finite) at an edge case";
}

void pointStress(TestContext& ctx, TestResult& r) {
    const std::vector<Vec2> us = stressInputs();
    const std::vector<TestTriangle> tris = allTriangles();
    ctx.run({"stress", arg("map", int(Map::TrianglePoint))});
    const std::vector<double>& pts = ctx.values("points", 3 * us.size() * tris.size());
    Verdicts v;
    std::vector<bool> fits(triangleMistakes().size(), true);
    for (std::size_t t = 0; t < tris.size(); ++t) {
        const double scale = triangleScale(tris[t]);
        std::size_t bad = 0;
        double worst = 0.0;
        std::string first;
        for (std::size_t k = 0; k < us.size(); ++k) {
            const double* q = &pts[3 * (t * us.size() + k)];
            const Vec3 p{q[0], q[1], q[2]};
            const bool finite = std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
            const Barycentric b = finite ? barycentric(tris[t], p) : Barycentric{};
            const double off = finite ? b.outside / scale : HUGE_VAL;
            worst = std::max(worst, off);
            if (!(off <= 1e-12) && bad++ == 0)
                first = "u = " + point(us[k]) + " gave barycentrics " + point({b.b0, b.b1}) + ", " +
                        num(off) + " of the triangle's size outside";
            for (std::size_t m = 0; m < fits.size(); ++m) {
                const Vec2 want = triangleMistakes()[m].map(us[k]);
                if (!(std::fabs(b.b0 - want.x) <= 1e-6 && std::fabs(b.b1 - want.y) <= 1e-6))
                    fits[m] = false;
            }
        }
        v.check(bad == 0,
                std::string(tris[t].name) + " triangle: " + str(us.size() - bad) + " of " +
                    str(us.size()) +
                    " edge-case points inside to 1e-12 of its size (the farthest outside: " +
                    num(worst) + ")" + (bad ? "; " + first : ""),
                r.details);
    }
    r.status = v.passed ? Status::Passed : Status::Failed;
    r.summary = v.passed ? "sampleTrianglePoint() stays on huge, tiny, thin and far triangles"
                         : "sampleTrianglePoint() leaves an extreme triangle";
    if (!v.passed)
        for (std::size_t m = 0; m < fits.size(); ++m)
            if (fits[m]) {
                r.diagnosis = triangleMistakes()[m].description;
                r.details.push_back("diagnosis: the barycentrics are those of a catalogued "
                                    "mistake: " +
                                    r.diagnosis);
                break;
            }
}

void pointPdf(TestContext& ctx, TestResult& r) {
    const std::vector<TestTriangle> tris = allTriangles();
    ctx.run({"stress", arg("map", int(Map::TrianglePoint))});
    const std::vector<double>& pdf = ctx.values("pdf", tris.size());
    Verdicts v;
    double low = HUGE_VAL, high = -HUGE_VAL;
    for (std::size_t t = 0; t < tris.size(); ++t) {
        const double area = triangleArea(tris[t]), ratio = pdf[t] * area;
        low = std::min(low, ratio);
        high = std::max(high, ratio);
        const auto [pdfText, wantText] = numPair(pdf[t], 1.0 / area);
        v.check(std::isfinite(pdf[t]) && std::fabs(ratio - 1.0) <= 1e-9,
                std::string(tris[t].name) + " triangle (area " + num(area) +
                    "): trianglePointPdf = " + pdfText + ", 1/area = " + wantText + " (ratio " +
                    withinText(ratio, 1.0, 1e-9) + ")",
                r.details, {pdf[t]});
    }
    r.status = v.passed ? Status::Passed : Status::Failed;
    r.summary = v.passed ? "trianglePointPdf() is 1/area on every triangle"
                         : "trianglePointPdf() is not 1/area";
    if (!v.passed && std::isfinite(low) && std::fabs(high / low - 1.0) < 1e-6) {
        r.diagnosis = pdfMistake("point", low);
        if (!r.diagnosis.empty()) r.details.push_back("diagnosis: " + r.diagnosis);
    }
}

} // namespace

static std::vector<TestDefinition> lab03Tests() {
    using S = Sampler;
    return {
        {"disc_rejection_uniform", fixedChecks(1),
         [](TestContext& c, TestResult& r) { distribution(c, r, S::Rejection); }},
        {"disc_rejection_acceptance", fixedChecks(1), acceptance},
        {"disc_polar_uniform", fixedChecks(1),
         [](TestContext& c, TestResult& r) { distribution(c, r, S::Polar); }},
        {"disc_concentric_uniform", fixedChecks(1),
         [](TestContext& c, TestResult& r) { distribution(c, r, S::Concentric); }},
        {"disc_pdf", fixedChecks(0), [](TestContext& c, TestResult& r) { planePdf(c, r, true); }},
        {"disc_jacobian", fixedChecks(2),
         [](TestContext& c, TestResult& r) {
             jacobian(c, r, {Map::Polar, Map::Concentric});
         }},
        {"triangle_uniform", fixedChecks(1),
         [](TestContext& c, TestResult& r) { distribution(c, r, S::Triangle); }},
        {"triangle_pdf", fixedChecks(0),
         [](TestContext& c, TestResult& r) { planePdf(c, r, false); }},
        {"triangle_jacobian", fixedChecks(2),
         [](TestContext& c, TestResult& r) {
             jacobian(c, r, {Map::Triangle, Map::TrianglePoint});
         }},
        {"triangle_point_uniform", fixedChecks(1),
         [](TestContext& c, TestResult& r) { distribution(c, r, S::TrianglePoint); }},
        {"triangle_point_pdf", fixedChecks(0), pointPdf},
        {"warp_stress", fixedChecks(0), warpStress},
        {"triangle_point_stress", fixedChecks(0), pointStress},
    };
}

MCLAB_REGISTER_LAB("03_sampling", lab03Tests);

} // namespace mc::grade
