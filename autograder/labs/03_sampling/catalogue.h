// Lab 3: the densities the samplers should follow, and the catalogue of common mistakes with the
// densities they give instead. A failing test compares the student's histogram with each
// mistake's exact density and names the one that fits.
#pragma once

#include "labs/03_sampling/inputs.h"

#include <functional>
#include <string>
#include <vector>

namespace mc::grade::lab3 {

/// A density of points in the plane of a histogram: the disc's (x, y), or a triangle's
/// barycentrics (b₀, b₁).
struct PlaneDensity {
    std::string description; ///< names it in a report; for a mistake, the mistake itself
    /// The density at a point, with respect to area in that plane.
    std::function<double(Vec2)> at;
    /// The probability of cell (i, j) of `grid` (exact up to rounding; see core/quadrature.h).
    std::function<double(const Grid&, int i, int j)> cellProbability;
    /// The map that makes this density in the lecture's conventions (a mistaken warp of u), or
    /// empty when no warp makes it (a mistake of the rejection sampler).
    std::function<Vec2(Vec2)> map;
};

const PlaneDensity& uniformDisc();     ///< 1/π on the unit disc
const PlaneDensity& uniformTriangle(); ///< 2 on b₀, b₁ ≥ 0, b₀ + b₁ ≤ 1

/// The catalogued sampler mistakes: the disc's (r = u, r = u², θ = πu, rejection from [0, 1]²,
/// concentric with a wrong quadrant) and the triangle's (independent b₀ = u₁, b₁ = u₂; b₁ = u₂
/// without √u₁; b₀ = √u₁ with b₁ = √u₁·u₂).
const std::vector<PlaneDensity>& discMistakes();
const std::vector<PlaneDensity>& triangleMistakes();

/// Expected counts of N samples in every cell of `grid`, row by row from the bottom, and one
/// last cell for the points outside the grid (expected 0). The cell probabilities are cached
/// per density and grid.
std::vector<double> expectedCounts(const PlaneDensity& d, const Grid& grid, double n);

/// The diagnosis phrases of the samplers and pdfs that are checked by value rather than by a
/// density (report strings are matched by autograder/mistakes/03_sampling/*/expect.json).
inline const char* kRimMistake =
    "points on the rim: a square point normalised onto the circle (p / |p|) instead of rejected";

/// What a pdf returning `ratio` times the right value inside the domain looks like, or "" when
/// no catalogued pdf mistake gives that ratio. kind: "disc", "triangle" or "point".
std::string pdfMistake(const std::string& kind, double ratio);

} // namespace mc::grade::lab3
