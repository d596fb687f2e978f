// Lab 3: sampling a disc and a triangle.
//
// You write the functions below in sampling.cpp. Everything else is given.
//
// A warp turns uniform random numbers u in [0, 1)² into points with a chosen density. Each
// sampler here aims at the UNIFORM density on its domain, and each comes with its pdf: the
// density of the points it makes, with respect to area on the domain. A renderer divides by
// that pdf (lab 4 samples disc and triangle lights with these functions), so a pdf that does not
// match its sampler makes every image wrong.
//
// Warps take u rather than a generator so that stratified (lab 2) or quasi-random inputs can be
// pushed through them. Your warps must accept every u in [0, 1)², including 0 and values just
// below 1, and return points inside the domain.
//
// What each contract fixes: for sampleDiscRejection, the procedure (two draws a try); for the
// warps squareToDiscPolar, squareToDiscConcentric, squareToTriangle and sampleTrianglePoint,
// the DISTRIBUTION of the points (the map named below is the one to write, but any piecewise
// smooth map with that distribution passes, a many-to-one one such as the fold of the square
// onto the triangle included); for the pdfs, the exact function.
#pragma once

#include "mc/math.h"
#include "mc/rng.h"

namespace lab3 {

// ---------------------------------------------------------------------------------------------
// The unit disc {(x, y) : x² + y² ≤ 1}. Uniform density: 1/π.

/// Rejection sampling: draw (x, y) = (2u₁ - 1, 2u₂ - 1) uniform on [-1, 1]², with u₁ and u₂
/// from rng.uniform(), until x² + y² ≤ 1, and return that point. About 4/π ≈ 1.27 pairs a point.
mc::Vec2 sampleDiscRejection(mc::Rng& rng);

/// The polar map: radius r = √u₁, angle θ = 2π·u₂; returns (r cos θ, r sin θ).
/// (r = u₁ is the lecture's "wrong" map: it crowds the points toward the centre.)
mc::Vec2 squareToDiscPolar(mc::Vec2 u);

/// The concentric map of Shirley and Chiu: maps u to (a, b) = 2u - 1 in [-1, 1]², then each of
/// the four wedges |a| > |b| and |a| ≤ |b| to the matching quarter of the disc:
///     |a| > |b| :  r = a,  θ = (π/4)·(b/a)
///     otherwise :  r = b,  θ = π/2 - (π/4)·(a/b)      (the centre (0, 0) maps to (0, 0))
/// It is uniform like the polar map but keeps a square cell compact on the disc.
mc::Vec2 squareToDiscConcentric(mc::Vec2 u);

/// The density of the three disc samplers above, with respect to area in the plane: 1/π at
/// points of the unit disc (boundary included), 0 outside.
double uniformDiscPdf(mc::Vec2 p);

// ---------------------------------------------------------------------------------------------
// Triangles. A point p = b₀·p₀ + b₁·p₁ + b₂·p₂ with barycentrics b₀, b₁ ≥ 0, b₀ + b₁ ≤ 1 and
// b₂ = 1 - b₀ - b₁.

/// The lecture's map to uniform barycentrics: b₀ = 1 - √u₁, b₁ = √u₁·u₂; returns (b₀, b₁).
/// Uniform on the triangle {b₀, b₁ ≥ 0, b₀ + b₁ ≤ 1}.
mc::Vec2 squareToTriangle(mc::Vec2 u);

/// The density of squareToTriangle() with respect to area in the (b₀, b₁) plane: 2 inside the
/// triangle (edges included), 0 outside.
double uniformTrianglePdf(mc::Vec2 b);

/// A uniformly distributed point on the 3D triangle (p0, p1, p2), from u through
/// squareToTriangle(): b₀·p0 + b₁·p1 + (1 - b₀ - b₁)·p2. The triangle has non-zero area.
mc::Vec3 sampleTrianglePoint(const mc::Vec3& p0, const mc::Vec3& p1, const mc::Vec3& p2,
                             mc::Vec2 u);

/// The density of sampleTrianglePoint() with respect to surface area on the triangle: 1 / area,
/// the same at every point of it.
double trianglePointPdf(const mc::Vec3& p0, const mc::Vec3& p1, const mc::Vec3& p2);

} // namespace lab3
