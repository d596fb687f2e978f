// Lab 3: the inputs the grader chooses, shared by the probe (which feeds them to the student's
// functions) and the judge (which recomputes them to interpret the answers). Everything here is
// deterministic: the same seed gives the same u's in both processes.
#pragma once

#include "mc/math.h"
#include "mc/rng.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace mc::grade::lab3 {

/// The functions the probe can evaluate at a u (probe argument map=K).
enum class Map { Polar = 0, Concentric = 1, Triangle = 2, TrianglePoint = 3 };

/// The i-th u of a distribution test: independent uniform pairs from the seed's stream.
inline std::vector<Vec2> uniformInputs(std::uint64_t seed, std::size_t n) {
    Rng rng(seed, 0x3a5);
    std::vector<Vec2> u(n);
    for (Vec2& v : u) {
        v.x = rng.uniform();
        v.y = rng.uniform();
    }
    return u;
}

/// Where a map may have a seam (a line across which it is continuous but not smooth, or jumps):
/// the concentric map's diagonals and axes of [-1, 1]², the u₁ = u₂ diagonal (Heitz 2019), the
/// midlines. The Jacobian test keeps its u's away from them; the finite differences would straddle
/// the seam there.
inline bool nearSeam(Vec2 u, double margin) {
    const double a = 2.0 * u.x - 1.0, b = 2.0 * u.y - 1.0;
    return std::fabs(std::fabs(a) - std::fabs(b)) < 2.0 * margin || std::fabs(a) < 2.0 * margin ||
           std::fabs(b) < 2.0 * margin || std::fabs(u.x - u.y) < margin;
}

/// The u's of the Jacobian test: in [0.001, 0.999]², away from the seams above.
inline std::vector<Vec2> jacobianInputs(std::uint64_t seed, std::size_t n) {
    Rng rng(seed, 0x7ac);
    std::vector<Vec2> u;
    while (u.size() < n) {
        Vec2 v{0.001 + 0.998 * rng.uniform(), 0.001 + 0.998 * rng.uniform()};
        if (!nearSeam(v, 1e-3)) u.push_back(v);
    }
    return u;
}

/// The central-difference step for coordinate t of u, relative to its distance from the edges
/// of [0, 1] (the polar map's √u₁ has unbounded derivatives at u₁ = 0) and from 1/2 (the
/// concentric map's angle b/a turns fast near the centre).
inline double jacobianStep(double t) {
    return 1e-4 * std::min({t, 1.0 - t, std::fabs(t - 0.5)});
}

/// The five inputs whose images give the finite differences at u: u, u ± h₁e₁, u ± h₂e₂.
inline std::array<Vec2, 5> jacobianStencil(Vec2 u) {
    const double h1 = jacobianStep(u.x), h2 = jacobianStep(u.y);
    return {u, Vec2{u.x + h1, u.y}, Vec2{u.x - h1, u.y}, Vec2{u.x, u.y + h2}, Vec2{u.x, u.y - h2}};
}

/// The edge cases every warp must survive: 0, 1 − 2⁻⁵³, the cell borders 0.25, 0.5, 0.75 and a
/// few values right next to them, in every combination, plus the concentric map's diagonals.
inline std::vector<Vec2> stressInputs() {
    const double values[] = {0.0,   kOneMinusEpsilon, 0.25,         0.5, 0.75, 1e-300,
                             1e-12, 0.5 - 0x1p-53,    0.5 + 0x1p-53};
    std::vector<Vec2> u;
    for (double x : values)
        for (double y : values)
            u.push_back({x, y});
    const double diagonal[] = {0.0, 0.1, 0.3, 0.7, 0.9, kOneMinusEpsilon, 1e-12};
    for (double t : diagonal) {
        u.push_back({t, t});
        u.push_back({t, 1.0 - t});
        u.push_back({1.0 - t, t});
    }
    // 1 - t may round up to 1 for the smallest t: keep every input in [0, 1).
    for (Vec2& v : u)
        v = glm::min(v, Vec2(kOneMinusEpsilon));
    return u;
}

/// A 3D triangle of the tests.
struct TestTriangle {
    const char* name;
    Vec3 p0, p1, p2;
};

/// The triangle of the distribution and Jacobian tests: ordinary size, not axis-aligned.
inline TestTriangle distributionTriangle() {
    return {"ordinary", {0.3, -1.2, 2.0}, {2.5, 0.4, 1.1}, {-0.7, 1.9, -0.4}};
}

/// The stress triangles: huge, tiny, needle-thin, far from the origin.
inline std::vector<TestTriangle> stressTriangles() {
    return {
        {"huge (1e6)", {-1e6, -2e6, 3e5}, {2e6, 1e6, -1e6}, {5e5, -1e6, 2e6}},
        {"tiny (1e-6)", {1e-6, 2e-6, -1e-6}, {3e-6, 1e-6, 0.0}, {-1e-6, 4e-6, 2e-6}},
        {"needle (1 long, 1e-7 wide)", {0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {0.5, 1e-7, 0.0}},
        {"needle along a diagonal", {1.0, 1.0, 1.0}, {2.0, 2.0, 2.0}, {1.5, 1.5, 1.5 + 1e-6}},
        {"far from the origin (1e4)",
         {1e4, -2e4, 3e4},
         {1e4 + 1.0, -2e4 + 0.5, 3e4},
         {1e4 + 0.2, -2e4 + 1.0, 3e4 + 0.7}},
        {"huge and far (1e6 at 1e7)",
         {1e7, 1e7, -1e7},
         {1e7 + 1e6, 1e7, -1e7},
         {1e7, 1e7 + 1e6, -1e7 + 1e6}},
    };
}

/// Every triangle whose pdf is checked: the distribution triangle, then the stress triangles.
inline std::vector<TestTriangle> allTriangles() {
    std::vector<TestTriangle> all{distributionTriangle()};
    for (const TestTriangle& t : stressTriangles())
        all.push_back(t);
    return all;
}

/// Histogram grids: disc samples over [-1, 1]², barycentrics (b₀, b₁) over [0, 1]².
struct Grid {
    int nx, ny;
    double x0, x1, y0, y1;
    double cellArea() const { return (x1 - x0) * (y1 - y0) / (double(nx) * ny); }
    double cx(int i) const { return x0 + (x1 - x0) * i / nx; }
    double cy(int j) const { return y0 + (y1 - y0) * j / ny; }
};
inline Grid discGrid(int cells) {
    return {cells, cells, -1.0, 1.0, -1.0, 1.0};
}
inline Grid triangleGrid(int cells) {
    return {cells, cells, 0.0, 1.0, 0.0, 1.0};
}

/// The points at which the probe averages a pdf over a cell: a Fibonacci lattice (1597 points,
/// generator 987), which samples a region cut by a slanted or curved edge evenly (a half cell cut
/// by the triangle's diagonal to 3e-4), where a square grid aligned with the diagonal would
/// count the diagonal's points twice. (The smaller 987-point lattice contains the direction
/// (1, -1) itself and misses the half cell by 2%.)
inline constexpr int kLatticePoints = 1597, kLatticeGenerator = 987;
inline Vec2 latticePoint(int k) {
    const double y = double(k) * kLatticeGenerator / kLatticePoints;
    return {(k + 0.5) / kLatticePoints, y - std::floor(y)};
}

/// Points where a pdf is checked one by one, each with whether it lies in the domain. Disc: the
/// centre, inside points, points on the rim (exactly on the axes, and 1e-12 inside elsewhere),
/// points 1e-6 outside and far outside. Triangle (b₀, b₁): vertices, edges, inside, outside.
struct PdfPoint {
    Vec2 p;
    bool inside;
};
inline std::vector<PdfPoint> discPdfPoints() {
    std::vector<PdfPoint> pts{{{0, 0}, true},  {{1, 0}, true},      {{0, 1}, true},
                              {{-1, 0}, true}, {{0, -1}, true},     {{0.3, -0.4}, true},
                              {{2, 0}, false}, {{1e6, 1e6}, false}, {{-0.8, 0.8}, false}};
    for (int k = 0; k < 16; ++k) {
        const double t = kTwoPi * (k + 0.3) / 16;
        const Vec2 d{std::cos(t), std::sin(t)};
        pts.push_back({d * (1.0 - 1e-12), true});
        pts.push_back({d * 0.5, true});
        pts.push_back({d * (1.0 + 1e-6), false});
    }
    return pts;
}
inline std::vector<PdfPoint> trianglePdfPoints() {
    return {{{0, 0}, true},        {{1, 0}, true},        {{0, 1}, true},
            {{0.5, 0.5}, true},    {{0.25, 0}, true},     {{0, 0.75}, true},
            {{0.2, 0.3}, true},    {{0.6, 0.1}, true},    {{1.0 / 3, 1.0 / 3}, true},
            {{-1e-6, 0.5}, false}, {{0.5, -1e-6}, false}, {{0.5, 0.5 + 1e-6}, false},
            {{0.8, 0.8}, false},   {{-0.5, -0.5}, false}, {{1.5, 0.2}, false},
            {{0.9, 0.3}, false},   {{1e6, -1e6}, false},  {{0.1, 0.95}, false}};
}

} // namespace mc::grade::lab3
