// Lab 3 driver (given): the lecture's pictures of your disc and triangle samplers, and a table
// of their moments against the exact values.
//
//   lab03_sampling [--out DIR] [--seed S] [--quick]
//
// Writes, into DIR: one PNG of 2000 points for each sampler; the lecture's "r = u (wrong)"
// beside your r = √u; a 16×16 jittered grid of the square pushed through your polar and
// concentric maps; table.txt; and section.json for the demo page.

#include "../common/driver.h"
#include "mc/bitmap_font.h"
#include "mc/math.h"
#include "mc/point_plot.h"
#include "sampling.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

constexpr int kPlotPoints = 2000;
constexpr int kPanelPixels = 420;
const mc::Vec3 kInk(0.015, 0.02, 0.045); // linear RGB: near-black, a little blue
const mc::Vec3 kOutline(0.2);            // the domain's outline: mid grey after sRGB encoding

// ---------------------------------------------------------------------------------------------
// Pictures.

std::string writePicture(const std::string& dir, const std::string& name, const mc::Image& im) {
    std::string error;
    if (!mc::writePng(dir + "/" + name, im, 0.0, &error))
        throw std::runtime_error("cannot write the picture: " + error);
    std::printf("wrote %s/%s\n", dir.c_str(), name.c_str());
    return name;
}

/// A panel under its title (mc/bitmap_font.h), so that a picture opened on its own, and each panel
/// of a side-by-side one, says what it shows.
mc::Image titled(const mc::Image& panel, const std::string& title) {
    return mc::withTitle(panel, title, 2, kInk);
}

mc::PointPlot discPanel() {
    mc::PointPlot plot(kPanelPixels, kPanelPixels, {-1.04, -1.04}, {1.04, 1.04}, 4);
    plot.circle({0.0, 0.0}, 1.0, 1.5, kOutline);
    return plot;
}

void drawPoints(mc::PointPlot& plot, const std::vector<mc::Vec2>& points) {
    for (const mc::Vec2& p : points)
        plot.dot(p, 1.6, kInk);
}

/// kPlotPoints uniform pairs u in [0, 1)², the same for every map that shows them.
std::vector<mc::Vec2> uniformInputs(std::uint64_t seed, std::uint64_t stream, int n) {
    mc::Rng rng(seed, stream);
    std::vector<mc::Vec2> u(n);
    for (mc::Vec2& v : u) {
        v.x = rng.uniform();
        v.y = rng.uniform();
    }
    return u;
}

std::vector<mc::Vec2> mapped(const std::vector<mc::Vec2>& u,
                             const std::function<mc::Vec2(mc::Vec2)>& map) {
    std::vector<mc::Vec2> out;
    out.reserve(u.size());
    for (const mc::Vec2& v : u)
        out.push_back(map(v));
    return out;
}

mc::Image discPicture(const std::vector<mc::Vec2>& points) {
    mc::PointPlot plot = discPanel();
    drawPoints(plot, points);
    return plot.image();
}

/// The standard triangle (1, 0), (0, 1), (0, 0) of the barycentric plane (b₀, b₁), edges drawn.
mc::Image trianglePicture(const std::vector<mc::Vec2>& points) {
    mc::PointPlot plot(kPanelPixels, kPanelPixels, {-0.03, -0.03}, {1.03, 1.03}, 4);
    const mc::Vec2 a(1.0, 0.0), b(0.0, 1.0), c(0.0, 0.0);
    for (auto [p, q] : {std::pair{a, b}, {b, c}, {c, a}})
        plot.segment(p, q, 1.5, kOutline);
    drawPoints(plot, points);
    return plot.image();
}

/// A 3D triangle seen square-on: points and vertices in an orthonormal frame of its plane.
struct PlaneView {
    mc::Vec3 origin, e1, e2;
    mc::Vec2 operator()(const mc::Vec3& p) const {
        return {glm::dot(p - origin, e1), glm::dot(p - origin, e2)};
    }
};

PlaneView planeOf(const mc::Vec3& p0, const mc::Vec3& p1, const mc::Vec3& p2) {
    mc::Vec3 e1 = glm::normalize(p1 - p0);
    mc::Vec3 n = glm::normalize(glm::cross(p1 - p0, p2 - p0));
    return {p0, e1, glm::cross(n, e1)};
}

mc::Image triangle3dPicture(const mc::Vec3 (&p)[3], const std::vector<mc::Vec3>& points) {
    const PlaneView view = planeOf(p[0], p[1], p[2]);
    mc::Vec2 v[3] = {view(p[0]), view(p[1]), view(p[2])};
    mc::Vec2 lo = glm::min(v[0], glm::min(v[1], v[2])), hi = glm::max(v[0], glm::max(v[1], v[2]));
    const mc::Vec2 pad = 0.03 * (hi - lo);
    mc::PointPlot plot(kPanelPixels, kPanelPixels, lo - pad, hi + pad, 4);
    for (int i = 0; i < 3; ++i)
        plot.segment(v[i], v[(i + 1) % 3], 1.5, kOutline);
    for (const mc::Vec3& q : points)
        plot.dot(view(q), 1.6, kInk);
    return plot.image();
}

// The jittered grid: cells coloured by hue along u₁ and a light/dark checkerboard, so both the
// rings (u₁ → radius under the polar map) and the wedges (u₂ → angle) can be told apart.
constexpr int kGrid = 16;

mc::Vec3 hueColor(double hue) {
    mc::Vec3 c;
    for (int k = 0; k < 3; ++k) {
        double t = std::fmod(hue + k / 3.0, 1.0);
        c[k] = std::clamp(std::fabs(6.0 * t - 3.0) - 1.0, 0.0, 1.0);
    }
    return c;
}

mc::Vec3 cellColor(int i, int j, double lightness) {
    // Hues from red to violet (not round to red again: the first and last column differ).
    const double tone = (i + j) % 2 == 0 ? 1.0 : 0.5;
    mc::Vec3 c = hueColor(0.8 * i / (kGrid - 1)) * tone;
    return lightness * mc::Vec3(1.0) + (1.0 - lightness) * c; // towards white
}

/// Fill each cell's image by pushing a dense grid of u's through the map, for u₁ in
/// [0, u1Max): several u's land in every pixel even where the polar map stretches the rim's
/// cells (the first pass) or squeezes u₁ near 0 into the centre (the second).
void fillCells(mc::PointPlot& plot, const std::function<mc::Vec2(mc::Vec2)>& map, double u1Max,
               int steps1, int steps2) {
    for (int b = 0; b < steps2; ++b)
        for (int a = 0; a < steps1; ++a) {
            mc::Vec2 u(u1Max * (a + 0.5) / steps1, (b + 0.5) / steps2);
            int i = std::min(kGrid - 1, int(u.x * kGrid)),
                j = std::min(kGrid - 1, int(u.y * kGrid));
            plot.setPixel(map(u), cellColor(i, j, 0.45));
        }
}

/// The cell edges u₁ = i/16 and u₂ = j/16, pushed through the map as polylines.
void drawCellEdges(mc::PointPlot& plot, const std::function<mc::Vec2(mc::Vec2)>& map) {
    const int steps = 512;
    const mc::Vec3 edge(0.12);
    for (int line = 0; line <= kGrid; ++line) {
        // The edge at 1 is drawn just below it: the warps are defined on [0, 1).
        const double c = std::min(double(line) / kGrid, mc::kOneMinusEpsilon);
        for (int s = 0; s < steps; ++s) {
            double t0 = double(s) / steps,
                   t1 = std::min(double(s + 1) / steps, mc::kOneMinusEpsilon);
            plot.segment(map({c, t0}), map({c, t1}), 0.8, edge);
            plot.segment(map({t0, c}), map({t1, c}), 0.8, edge);
        }
    }
}

mc::Image gridPicture(const std::function<mc::Vec2(mc::Vec2)>& map, bool square,
                      const std::vector<mc::Vec2>& jittered) {
    mc::PointPlot plot =
        square ? mc::PointPlot(kPanelPixels, kPanelPixels, {-0.02, -0.02}, {1.02, 1.02}, 4)
               : discPanel();
    fillCells(plot, map, 1.0, 2048, 2048);
    fillCells(plot, map, 1.0 / 64, 2048, 512);
    drawCellEdges(plot, map);
    for (int j = 0; j < kGrid; ++j)
        for (int i = 0; i < kGrid; ++i) {
            mc::Vec2 p = map(jittered[std::size_t(j * kGrid + i)]);
            plot.dot(p, 3.2, kInk);
            plot.dot(p, 2.2, cellColor(i, j, 0.0));
        }
    return plot.image();
}

std::vector<mc::Vec2> jitteredGrid(std::uint64_t seed) {
    mc::Rng rng(seed, 316);
    std::vector<mc::Vec2> u;
    for (int j = 0; j < kGrid; ++j)
        for (int i = 0; i < kGrid; ++i) {
            double x = (i + rng.uniform()) / kGrid, y = (j + rng.uniform()) / kGrid;
            u.push_back({x, y});
        }
    return u;
}

/// The lecture's wrong map, given: radius r = u₁ crowds the points toward the centre (the
/// density is 1/(2πr), not 1/π).
mc::Vec2 squareToDiscWrong(mc::Vec2 u) {
    double r = u.x, theta = mc::kTwoPi * u.y;
    return {r * std::cos(theta), r * std::sin(theta)};
}

// ---------------------------------------------------------------------------------------------
// The table: moments of a statistic of each sampler's points against closed forms.

struct Moments {
    double mean = 0.0, variance = 0.0;
};

/// Mean and variance of s(X)
/// for X uniform on the triangle (p0, p1, p2), s(X) = |X − c|², c the centroid. With
/// X − c = Σ bᵢ(pᵢ − c) and (b₀, b₁, b₂) ~ Dirichlet(1, 1, 1), the moments are sums of
/// Gᵢⱼ = (pᵢ − c)·(pⱼ − c) times E[Π bᵢ^αᵢ] = 2·Π αᵢ! / (2 + Σ αᵢ)!.
Moments triangleSpreadMoments(const mc::Vec3 (&p)[3]) {
    const mc::Vec3 c = (p[0] + p[1] + p[2]) / 3.0;
    double g[3][3];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            g[i][j] = glm::dot(p[i] - c, p[j] - c);
    auto moment = [](std::initializer_list<int> indices) {
        int alpha[3] = {0, 0, 0}, total = 0;
        for (int i : indices)
            ++alpha[i], ++total;
        auto factorial = [](int n) {
            double f = 1.0;
            for (int k = 2; k <= n; ++k)
                f *= k;
            return f;
        };
        return 2.0 * factorial(alpha[0]) * factorial(alpha[1]) * factorial(alpha[2]) /
               factorial(2 + total);
    };
    double m1 = 0.0, m2 = 0.0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            m1 += g[i][j] * moment({i, j});
            for (int k = 0; k < 3; ++k)
                for (int l = 0; l < 3; ++l)
                    m2 += g[i][j] * g[k][l] * moment({i, j, k, l});
        }
    return {m1, m2 - m1 * m1};
}

struct Row {
    std::string sampler, statistic;
    Moments measured, exact;
    double pdfMin = 0.0, pdfMax = 0.0, pdfExact = 0.0;
    bool hasPdf = true;
    int n = 0;
};

/// Accumulates a statistic and the pdf the sampler claims at each of its points.
class RowBuilder {
public:
    RowBuilder(std::string sampler, std::string statistic, Moments exact, double pdfExact)
        : row_{std::move(sampler), std::move(statistic), {}, exact, 1e300, -1e300, pdfExact} {}
    void add(double s, double pdf) {
        ++row_.n;
        double d = s - mean_;
        mean_ += d / row_.n;
        m2_ += d * (s - mean_); // Welford: no cancellation for a million samples
        row_.pdfMin = std::min(row_.pdfMin, pdf);
        row_.pdfMax = std::max(row_.pdfMax, pdf);
    }
    Row done(bool hasPdf = true) {
        row_.measured = {mean_, row_.n > 1 ? m2_ / (row_.n - 1) : 0.0};
        row_.hasPdf = hasPdf;
        return row_;
    }

private:
    Row row_;
    double mean_ = 0.0, m2_ = 0.0;
};

std::string formatPdf(const Row& r) {
    if (!r.hasPdf) return "-";
    char text[48];
    if (r.pdfMin == r.pdfMax)
        std::snprintf(text, sizeof text, "%.6f", r.pdfMin);
    else
        std::snprintf(text, sizeof text, "%.4g..%.4g", r.pdfMin, r.pdfMax);
    return text;
}

struct Acceptance {
    long long draws = 0, points = 0;
    bool counted = true; ///< false: a call's draws could not be counted
};

std::string tableText(const std::vector<Row>& rows, const Acceptance& acceptance) {
    std::string text;
    char line[256];
    std::snprintf(line, sizeof line, "%-22s %-9s %10s %10s %8s %10s %10s  %-17s %10s\n", "sampler",
                  "statistic", "mean", "exact", "z", "variance", "exact", "your pdf at points",
                  "exact pdf");
    text += line;
    for (const Row& r : rows) {
        // z: the mean's error in standard errors (from the exact variance). |z| > 4 happens by
        // chance about once in 16000 rows; a wrong sampler gives hundreds.
        double z = (r.measured.mean - r.exact.mean) / std::sqrt(r.exact.variance / r.n);
        std::snprintf(line, sizeof line,
                      "%-22s %-9s %10.6f %10.6f %+8.2f %10.6f %10.6f  %-17s %10.6f\n",
                      r.sampler.c_str(), r.statistic.c_str(), r.measured.mean, r.exact.mean, z,
                      r.measured.variance, r.exact.variance, formatPdf(r).c_str(), r.pdfExact);
        text += line;
    }
    text += "\nstatistic: s = x^2 + y^2 on the disc (exact mean 1/2, variance 1/12); |X - c|^2,\n"
            "the squared distance to the centroid, on a triangle. " +
            std::to_string(rows.front().n) + " points a row.\n";
    if (!acceptance.counted) {
        text += "\nrejection: could not count its draws (it does not draw from the generator it "
                "is given, or draws more than 10^6 numbers a point).\n";
    } else {
        const double pairs = 0.5 * double(acceptance.draws);
        const double rate = acceptance.points / pairs, exact = mc::kPi / 4.0;
        const double z = (rate - exact) / std::sqrt(exact * (1.0 - exact) / pairs);
        std::snprintf(line, sizeof line,
                      "\nrejection: %lld uniforms for %lld points, %.4f a point (exact 8/pi = "
                      "%.4f);\n           acceptance %.5f a pair (exact pi/4 = %.5f), z = %+.2f\n",
                      acceptance.draws, acceptance.points,
                      double(acceptance.draws) / acceptance.points, 8.0 / mc::kPi, rate, exact, z);
        text += line;
    }
    return text;
}

/// Counts the numbers a call to the student's rejection sampler takes from its generator:
/// step a copy made before the call until it equals the generator after it.
mc::Vec2 countedRejection(mc::Rng& rng, Acceptance& acceptance) {
    mc::Rng before = rng;
    mc::Vec2 p = lab3::sampleDiscRejection(rng);
    long long steps = 0;
    while (acceptance.counted && before != rng) {
        before.nextUInt32();
        if (++steps > 1000000) acceptance.counted = false;
    }
    acceptance.draws += steps;
    ++acceptance.points;
    return p;
}

std::vector<Row> measureTable(std::uint64_t seed, int n, const mc::Vec3 (&tri)[3],
                              Acceptance& acceptance) {
    const Moments disc{0.5, 1.0 / 12.0};
    const double discPdf = mc::kInvPi;
    auto r2 = [](mc::Vec2 p) { return p.x * p.x + p.y * p.y; };
    std::vector<Row> rows;

    mc::Rng rng(seed, 31);
    RowBuilder rejection("rejection", "x^2+y^2", disc, discPdf);
    for (int i = 0; i < n; ++i) {
        mc::Vec2 p = countedRejection(rng, acceptance);
        rejection.add(r2(p), lab3::uniformDiscPdf(p));
    }
    rows.push_back(rejection.done());

    // The warps from fresh uniforms each, one stream a row.
    auto warpRow = [&](const std::string& name, std::uint64_t stream, auto&& make, auto&& stat,
                       auto&& pdf, Moments exact, double pdfExact, bool hasPdf) {
        mc::Rng r(seed, stream);
        RowBuilder row(name, stat.first, exact, pdfExact);
        for (int i = 0; i < n; ++i) {
            mc::Vec2 u(r.uniform(), r.uniform());
            auto p = make(u);
            row.add(stat.second(p), hasPdf ? pdf(p) : 0.0);
        }
        rows.push_back(row.done(hasPdf));
    };
    const std::pair<std::string, std::function<double(mc::Vec2)>> discStat{"x^2+y^2", r2};
    warpRow("polar", 32, lab3::squareToDiscPolar, discStat, lab3::uniformDiscPdf, disc, discPdf,
            true);
    warpRow("concentric", 33, lab3::squareToDiscConcentric, discStat, lab3::uniformDiscPdf, disc,
            discPdf, true);
    // E[u²] = 1/3, Var = 1/5 − 1/9 = 4/45: the row shows what a wrong map looks like.
    warpRow("r = u (wrong, given)", 32, squareToDiscWrong, discStat, lab3::uniformDiscPdf, disc,
            discPdf, false);

    const mc::Vec3 standard[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 0}};
    const mc::Vec2 centroid2(1.0 / 3.0, 1.0 / 3.0);
    const std::pair<std::string, std::function<double(mc::Vec2)>> spread2{
        "|X-c|^2", [&](mc::Vec2 b) { return glm::dot(b - centroid2, b - centroid2); }};
    warpRow("triangle (b0, b1)", 34, lab3::squareToTriangle, spread2, lab3::uniformTrianglePdf,
            triangleSpreadMoments(standard), 2.0, true);

    const mc::Vec3 centroid3 = (tri[0] + tri[1] + tri[2]) / 3.0;
    const double area = 0.5 * glm::length(glm::cross(tri[1] - tri[0], tri[2] - tri[0]));
    const double pdf3 = lab3::trianglePointPdf(tri[0], tri[1], tri[2]); // the same everywhere
    const std::pair<std::string, std::function<double(mc::Vec3)>> spread3{
        "|X-c|^2", [&](const mc::Vec3& x) { return glm::dot(x - centroid3, x - centroid3); }};
    warpRow(
        "triangle 3D", 35,
        [&](mc::Vec2 u) { return lab3::sampleTrianglePoint(tri[0], tri[1], tri[2], u); }, spread3,
        [&](const mc::Vec3&) { return pdf3; }, triangleSpreadMoments(tri), 1.0 / area, true);
    return rows;
}

// ---------------------------------------------------------------------------------------------

void run(const lab::DriverOptions& options) {
    const std::string& out = options.outDir;
    const std::uint64_t seed = options.seed;
    // A triangle in no axis plane, so that a mix-up of coordinates shows.
    const mc::Vec3 tri[3] = {{1.0, 0.2, 0.5}, {-0.4, 1.1, -0.2}, {0.3, -0.7, 1.2}};

    // The table first: it calls every function, so a missing one stops the driver before any
    // picture is half made.
    Acceptance acceptance;
    const std::vector<Row> rows =
        measureTable(seed, options.quick ? 100000 : 1000000, tri, acceptance);
    const std::string table = tableText(rows, acceptance);
    std::printf("Lab 3: your samplers' points against the exact moments\n\n%s\n", table.c_str());
    lab::writeOutputFile(out, "table.txt", table);

    // 2000 points a sampler. Polar, concentric and the wrong map share their u's.
    mc::Rng rejectionRng(seed, 41);
    std::vector<mc::Vec2> rejection(kPlotPoints);
    for (mc::Vec2& p : rejection)
        p = lab3::sampleDiscRejection(rejectionRng);
    const std::vector<mc::Vec2> u = uniformInputs(seed, 42, kPlotPoints);
    const std::vector<mc::Vec2> polar = mapped(u, lab3::squareToDiscPolar);
    writePicture(out, "disc_rejection.png",
                 titled(discPicture(rejection), "sampleDiscRejection: rejection"));
    writePicture(out, "disc_polar.png",
                 titled(discPicture(polar), "squareToDiscPolar: r = sqrt(u1)"));
    writePicture(
        out, "disc_concentric.png",
        titled(discPicture(mapped(u, lab3::squareToDiscConcentric)), "squareToDiscConcentric"));
    writePicture(
        out, "disc_wrong_right.png",
        mc::sideBySide({titled(discPicture(mapped(u, squareToDiscWrong)), "WRONG: r = u1 (given)"),
                        titled(discPicture(polar), "RIGHT: r = sqrt(u1) (yours)")},
                       16));

    const std::vector<mc::Vec2> ut = uniformInputs(seed, 43, kPlotPoints);
    writePicture(
        out, "triangle.png",
        titled(trianglePicture(mapped(ut, lab3::squareToTriangle)), "squareToTriangle: (b0, b1)"));
    std::vector<mc::Vec3> points3;
    for (const mc::Vec2& v : ut)
        points3.push_back(lab3::sampleTrianglePoint(tri[0], tri[1], tri[2], v));
    writePicture(out, "triangle_3d.png",
                 titled(triangle3dPicture(tri, points3), "sampleTrianglePoint, in 3D"));

    const std::vector<mc::Vec2> grid = jitteredGrid(seed);
    writePicture(
        out, "grid_polar_concentric.png",
        mc::sideBySide(
            {titled(gridPicture([](mc::Vec2 v) { return v; }, true, grid), "u: 16 x 16 jittered"),
             titled(gridPicture(lab3::squareToDiscPolar, false, grid), "polar map"),
             titled(gridPicture(lab3::squareToDiscConcentric, false, grid), "concentric map")},
            16));

    lab::writeSection(
        out,
        {"Lab 3: sampling a disc and a triangle",
         "Warps turn uniform numbers u in [0,1)^2 into points with a chosen density: here the "
         "uniform density on the unit disc (1/pi) and on a triangle (1/area). Rejection throws "
         "away the corners of the square; the polar map takes r = sqrt(u1) so that equal areas "
         "get equal numbers of points; the concentric map (Shirley and Chiu) does the same while "
         "keeping square cells compact, which matters once the u's are stratified (lab 2). The "
         "table compares the moments of each sampler's points, and the pdf it reports, with the "
         "exact values.",
         {{"Moments of the samplers' points", table}},
         {{"disc_wrong_right.png", "r = u (wrong) beside r = sqrt(u) (right)",
           "The same 2000 u's through r = u1 (left: the points crowd toward the centre, density "
           "1/(2 pi r)) and through the polar map r = sqrt(u1) (right: uniform)."},
          {"disc_rejection.png", "Rejection",
           "2000 points: uniform pairs in [-1,1]^2 kept when "
           "inside the unit circle (about 4/pi pairs a point)."},
          {"disc_polar.png", "Polar map", "2000 points, r = sqrt(u1), theta = 2 pi u2."},
          {"disc_concentric.png", "Concentric map",
           "The same 2000 u's through the Shirley-Chiu concentric map."},
          {"grid_polar_concentric.png", "A 16 x 16 jittered grid through both maps",
           "Left: the square, one jittered point in each cell, cells coloured by column (hue) "
           "and a checkerboard. Middle: the polar map stretches the cells into thin wedges at "
           "the centre and thin arcs at the rim. Right: the concentric map keeps each cell "
           "compact, so stratification in u stays stratification on the disc."},
          {"triangle.png", "Triangle (b0, b1)",
           "2000 points of the lecture's map b0 = 1 - sqrt(u1), b1 = sqrt(u1) u2 on the triangle "
           "(1,0), (0,1), (0,0)."},
          {"triangle_3d.png", "A triangle in 3D, seen in its plane",
           "2000 points of sampleTrianglePoint on (1, 0.2, 0.5), (-0.4, 1.1, -0.2), (0.3, -0.7, "
           "1.2), drawn in an orthonormal frame of the triangle's plane."}}});
}

// A function not written yet stops the program (runDriver names it and the file); the demo page
// still lists the lab, saying which function it stopped at.
void runListed(const lab::DriverOptions& options) {
    try {
        run(options);
    } catch (const mc::NotImplemented& e) {
        const std::string name = e.function().substr(e.function().rfind(':') + 1);
        lab::writeSection(options.outDir,
                          {"Lab 3: " + name + " not written yet",
                           std::string(e.what()) +
                               ": write it in labs/03_sampling/sampling.cpp, then run "
                               "./mclab demo again to see its table and point plots here.",
                           {},
                           {}});
        throw;
    }
}

} // namespace

int main(int argc, char** argv) {
    lab::DriverOptions options =
        lab::parseDriverOptions(argc, argv, "lab03_sampling", "out/03_sampling");
    return lab::runDriver(options, "labs/03_sampling/sampling.cpp", runListed);
}
