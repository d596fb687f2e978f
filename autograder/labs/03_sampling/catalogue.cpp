#include "labs/03_sampling/catalogue.h"

#include "core/quadrature.h"

#include <cmath>
#include <map>
#include <mutex>

namespace mc::grade::lab3 {

namespace {

// A disc density with independent radius (CDF F, density f) and angle (density a).
PlaneDensity polar(std::string description, std::function<double(double)> F,
                   std::function<double(double)> f, std::function<double(double)> a,
                   std::vector<double> breaks, std::function<Vec2(Vec2)> map) {
    PolarDensity pd{F, a, std::move(breaks)};
    PlaneDensity d;
    d.description = std::move(description);
    d.at = [f, a](Vec2 p) {
        const double r = std::sqrt(p.x * p.x + p.y * p.y);
        return r > 1.0 || r == 0.0 ? 0.0 : a(std::atan2(p.y, p.x)) * f(r) / r;
    };
    d.cellProbability = [pd](const Grid& g, int i, int j) {
        return polarDensityOverRect(pd, g.cx(i), g.cx(i + 1), g.cy(j), g.cy(j + 1));
    };
    d.map = std::move(map);
    return d;
}

// A density c0 + c1·b₀ + c2·b₁ on a convex polygon of the (b₀, b₁) plane.
PlaneDensity linear(std::string description, std::vector<Vec2> polygon, double c0, double c1,
                    double c2, std::function<Vec2(Vec2)> map) {
    PlaneDensity d;
    d.description = std::move(description);
    d.at = [polygon, c0, c1, c2](Vec2 p) {
        for (std::size_t k = 0; k < polygon.size(); ++k) {
            const Vec2 a = polygon[k], b = polygon[(k + 1) % polygon.size()];
            if ((b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x) < 0.0) return 0.0;
        }
        return c0 + c1 * p.x + c2 * p.y;
    };
    d.cellProbability = [polygon, c0, c1, c2](const Grid& g, int i, int j) {
        return linearDensityOverRect(polygon, c0, c1, c2, g.cx(i), g.cx(i + 1), g.cy(j),
                                     g.cy(j + 1));
    };
    d.map = std::move(map);
    return d;
}

double square(double r) {
    return r * r;
}
double twice(double r) {
    return 2.0 * r;
}
double evenly(double) {
    return kInv2Pi;
}
Vec2 onCircle(double r, double theta) {
    return {r * std::cos(theta), r * std::sin(theta)};
}

const std::vector<Vec2> kTriangle{{0, 0}, {1, 0}, {0, 1}};
const std::vector<Vec2> kSquare{{0, 0}, {1, 0}, {1, 1}, {0, 1}};

} // namespace

const PlaneDensity& uniformDisc() {
    static const PlaneDensity d =
        polar("uniform on the disc", square, twice, evenly, {},
              [](Vec2 u) { return onCircle(std::sqrt(u.x), kTwoPi * u.y); });
    return d;
}

const PlaneDensity& uniformTriangle() {
    static const PlaneDensity d =
        linear("uniform on the triangle", kTriangle, 2.0, 0.0, 0.0, [](Vec2 u) {
            return Vec2{1.0 - std::sqrt(u.x), std::sqrt(u.x) * u.y};
        });
    return d;
}

const std::vector<PlaneDensity>& discMistakes() {
    static const std::vector<PlaneDensity> m = {
        polar(
            "r = u instead of r = sqrt(u): the points crowd the centre (density 1/(2 pi r))",
            [](double r) { return r; }, [](double) { return 1.0; }, evenly, {},
            [](Vec2 u) { return onCircle(u.x, kTwoPi * u.y); }),
        polar(
            "r = u^2 instead of r = sqrt(u): the points crowd the centre even more",
            [](double r) { return std::sqrt(r); }, [](double r) { return 0.5 / std::sqrt(r); },
            evenly, {}, [](Vec2 u) { return onCircle(u.x * u.x, kTwoPi * u.y); }),
        polar(
            "theta = pi u instead of 2 pi u: only the upper half of the disc", square, twice,
            [](double t) { return t >= 0.0 ? kInvPi : 0.0; }, {0.0},
            [](Vec2 u) { return onCircle(std::sqrt(u.x), kPi * u.y); }),
        polar(
            "rejection from [0,1]^2 (x = u1, y = u2 instead of 2u - 1): only the quarter x, y >= 0",
            square, twice, [](double t) { return t >= 0.0 && t <= 0.5 * kPi ? 2.0 * kInvPi : 0.0; },
            {0.0, 0.5 * kPi}, nullptr),
        polar(
            "concentric map with a wrong quadrant (r = |a|): the left quarter is folded onto the "
            "right one",
            square, twice,
            [](double t) {
                const double a = std::fabs(t);
                return a < 0.25 * kPi ? kInvPi : a > 0.75 * kPi ? 0.0 : kInv2Pi;
            },
            {-0.75 * kPi, -0.25 * kPi, 0.25 * kPi, 0.75 * kPi},
            [](Vec2 u) {
                const double a = 2.0 * u.x - 1.0, b = 2.0 * u.y - 1.0;
                if (a == 0.0 && b == 0.0) return Vec2(0.0);
                if (std::fabs(a) > std::fabs(b)) return onCircle(std::fabs(a), 0.25 * kPi * b / a);
                return onCircle(b, 0.5 * kPi - 0.25 * kPi * a / b);
            }),
    };
    return m;
}

const std::vector<PlaneDensity>& triangleMistakes() {
    static const std::vector<PlaneDensity> m = {
        linear("independent b0 = u1, b1 = u2: uniform on the unit square, half the points "
               "outside the triangle",
               kSquare, 1.0, 0.0, 0.0, [](Vec2 u) { return u; }),
        linear("b1 = u2 without the sqrt(u1) factor: b1 is uniform on [0, 1] whatever b0, a third "
               "of the points outside the triangle",
               kSquare, 2.0, -2.0, 0.0,
               [](Vec2 u) {
                   return Vec2{1.0 - std::sqrt(u.x), u.y};
               }),
        linear("b0 = sqrt(u1) in place of 1 - sqrt(u1) (with b1 = sqrt(u1) u2): uniform on the "
               "triangle b1 <= b0, partly outside",
               {{0, 0}, {1, 0}, {1, 1}}, 2.0, 0.0, 0.0,
               [](Vec2 u) {
                   return Vec2{std::sqrt(u.x), std::sqrt(u.x) * u.y};
               }),
    };
    return m;
}

std::vector<double> expectedCounts(const PlaneDensity& d, const Grid& g, double n) {
    static std::mutex lock;
    static std::map<std::string, std::vector<double>> probabilities;
    const std::string key = d.description + "|" + std::to_string(g.nx) + "x" +
                            std::to_string(g.ny) + "|" + std::to_string(g.x0) + "," +
                            std::to_string(g.x1) + "," + std::to_string(g.y0) + "," +
                            std::to_string(g.y1);
    std::lock_guard<std::mutex> hold(lock);
    auto it = probabilities.find(key);
    if (it == probabilities.end()) {
        std::vector<double> p;
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i)
                p.push_back(std::max(0.0, d.cellProbability(g, i, j)));
        p.push_back(0.0); // outside the grid
        it = probabilities.emplace(key, std::move(p)).first;
    }
    std::vector<double> c = it->second;
    for (double& v : c)
        v *= n;
    return c;
}

std::string pdfMistake(const std::string& kind, double ratio) {
    auto near = [ratio](double r) { return std::fabs(ratio / r - 1.0) < 1e-6; };
    if (kind == "disc" && near(kPi)) return "uniformDiscPdf returns 1 instead of 1/pi";
    if (kind == "disc" && near(kPi * kPi)) return "uniformDiscPdf returns pi instead of 1/pi";
    if (kind == "triangle" && near(0.5))
        return "uniformTrianglePdf returns 1 instead of 2 (the triangle's area is 1/2, so its "
               "density is 2)";
    if (kind == "triangle" && near(0.25))
        return "uniformTrianglePdf returns 0.5 (the area) instead of 2 (one over the area)";
    if (kind == "point" && near(0.5))
        return "trianglePointPdf returns 1/|cross| instead of 2/|cross|: the area is half the "
               "cross product's length";
    if (kind == "point" && near(2.0))
        return "trianglePointPdf returns 4/|cross|: the area is half the cross product's length, "
               "not a quarter";
    return "";
}

} // namespace mc::grade::lab3
