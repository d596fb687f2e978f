// Lab 2: stratified sampling, in one and two dimensions.
//
// You write the two functions below in stratify.cpp. Everything else is given.
//
// Jittered sampling. Split [0, 1) into n equal strata [i/n, (i+1)/n) and take one uniform sample
// in each: Xᵢ = (i + Uᵢ)/n. The estimate
//     S_n = (1/n) · Σᵢ f(Xᵢ)
// is unbiased, and for a smooth f its error falls as n^-1.5 instead of plain Monte Carlo's
// n^-0.5: each sample only varies within its own stratum.
#pragma once

#include "mc/integrand.h"
#include "mc/math.h"
#include "mc/rng.h"

#include <vector>

namespace lab2 {

/// The jittered stratified estimate S_n of ∫₀¹ f(x) dx, f = mc::lectureIntegrand: n strata, one
/// sample in each, each from its own rng.uniform(): stratum i uses uᵢ, the i-th number drawn,
/// as Xᵢ = (i + uᵢ)/n (visiting the strata from the last, or jittering by 1 − uᵢ, will do too),
/// and nothing else is drawn. The grader recomputes S_n from the same generator and requires
/// your value to match it to rounding. n ≥ 1.
double integrateStratified(int n, mc::Rng& rng);

/// A 2D jittered point set: nx·ny points in [0, 1)², exactly one in each cell
/// [i/nx, (i+1)/nx) × [j/ny, (j+1)/ny), uniformly distributed within its cell, for
/// i in [0, nx) and j in [0, ny). Each coordinate's jitter is its own rng.uniform(), 2·nx·ny
/// numbers in all: x = (i + u)/nx, y = (j + v)/ny. Any order, of cells, of coordinates and of
/// the points returned: the grader reads the jitters back from your points and requires them to
/// be the generator's first 2·nx·ny numbers. nx, ny ≥ 1. Lab 4 takes its light samples from it.
std::vector<mc::Vec2> jittered2D(int nx, int ny, mc::Rng& rng);

} // namespace lab2
