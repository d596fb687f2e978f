#include "quadrature.h"

#include <algorithm>
#include <cmath>

namespace mc::grade {

double integrate1D(const std::function<double(double)>& f, double a, double b, int pieces) {
    const double* x = kGauss10Nodes;
    const double* w = kGauss10Weights;
    double sum = 0.0, h = (b - a) / pieces;
    for (int p = 0; p < pieces; ++p) {
        double mid = a + (p + 0.5) * h, half = 0.5 * h;
        for (int k = 0; k < 5; ++k)
            sum += w[k] * half * (f(mid - half * x[k]) + f(mid + half * x[k]));
    }
    return sum;
}

namespace {

// The part [tIn, tOut] of the ray t·(cos θ, sin θ), t ≥ 0, inside the rectangle; false if none.
bool rayInRect(double theta, double x0, double x1, double y0, double y1, double& tIn,
               double& tOut) {
    const double d[2] = {std::cos(theta), std::sin(theta)};
    const double lo[2] = {x0, y0}, hi[2] = {x1, y1};
    tIn = 0.0;
    tOut = HUGE_VAL;
    for (int k = 0; k < 2; ++k) {
        if (d[k] == 0.0) {
            if (lo[k] > 0.0 || hi[k] < 0.0) return false;
            continue;
        }
        double a = lo[k] / d[k], b = hi[k] / d[k];
        if (a > b) std::swap(a, b);
        tIn = std::max(tIn, a);
        tOut = std::min(tOut, b);
    }
    return tOut > tIn;
}

} // namespace

double polarDensityOverRect(const PolarDensity& d, double x0, double x1, double y0, double y1) {
    // Angles where the integrand is not smooth: corners (an edge hands over to the next), the
    // circle's crossings of the edge lines (r_out or r_in reaches 1), the density's own breaks.
    std::vector<double> cuts{-kPi, kPi};
    const double xs[2] = {x0, x1}, ys[2] = {y0, y1};
    for (double x : xs)
        for (double y : ys)
            if (x != 0.0 || y != 0.0) cuts.push_back(std::atan2(y, x));
    for (double x : xs)
        if (std::fabs(x) <= 1.0) {
            const double h = std::sqrt(1.0 - x * x);
            cuts.push_back(std::atan2(h, x));
            cuts.push_back(std::atan2(-h, x));
        }
    for (double y : ys)
        if (std::fabs(y) <= 1.0) {
            const double h = std::sqrt(1.0 - y * y);
            cuts.push_back(std::atan2(y, h));
            cuts.push_back(std::atan2(y, -h));
        }
    for (double b : d.angularBreaks)
        cuts.push_back(b);
    std::sort(cuts.begin(), cuts.end());

    auto integrand = [&](double theta) {
        double tIn, tOut;
        if (!rayInRect(theta, x0, x1, y0, y1, tIn, tOut) || tIn >= 1.0) return 0.0;
        return d.angularDensity(theta) * (d.radialCdf(std::min(tOut, 1.0)) - d.radialCdf(tIn));
    };
    double total = 0.0;
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
        const double a = cuts[k], b = cuts[k + 1];
        if (!(b > a)) continue;
        // A piece the rays miss contributes nothing: skip the quadrature.
        double tIn, tOut;
        if (!rayInRect(0.5 * (a + b), x0, x1, y0, y1, tIn, tOut)) continue;
        total += integrate1D(integrand, a, b, 4);
    }
    return total;
}

namespace {

// Sutherland-Hodgman: the part of `poly` on the left of the directed line a -> b.
std::vector<Vec2> clipLeftOf(const std::vector<Vec2>& poly, Vec2 a, Vec2 b) {
    auto side = [&](Vec2 p) { return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x); };
    std::vector<Vec2> out;
    for (std::size_t i = 0; i < poly.size(); ++i) {
        const Vec2 p = poly[i], q = poly[(i + 1) % poly.size()];
        const double sp = side(p), sq = side(q);
        if (sp >= 0.0) out.push_back(p);
        if ((sp >= 0.0) != (sq >= 0.0)) out.push_back(p + (q - p) * (sp / (sp - sq)));
    }
    return out;
}

} // namespace

double linearDensityOverRect(const std::vector<Vec2>& polygon, double c0, double c1, double c2,
                             double x0, double x1, double y0, double y1) {
    std::vector<Vec2> cell{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    for (std::size_t i = 0; i < polygon.size() && cell.size() >= 3; ++i)
        cell = clipLeftOf(cell, polygon[i], polygon[(i + 1) % polygon.size()]);
    if (cell.size() < 3) return 0.0;
    // Area and centroid by the shoelace formula, about the first vertex (less cancellation).
    double area2 = 0.0, cx = 0.0, cy = 0.0;
    const Vec2 o = cell[0];
    for (std::size_t i = 1; i + 1 < cell.size(); ++i) {
        const Vec2 p = cell[i] - o, q = cell[i + 1] - o;
        const double cross = p.x * q.y - p.y * q.x;
        area2 += cross;
        cx += cross * (p.x + q.x);
        cy += cross * (p.y + q.y);
    }
    if (area2 <= 0.0) return 0.0;
    cx = o.x + cx / (3.0 * area2);
    cy = o.y + cy / (3.0 * area2);
    return 0.5 * area2 * (c0 + c1 * cx + c2 * cy);
}

} // namespace mc::grade
