// The means of catalogued lab 7 mistakes, from the contract and the mathematics, so that the
// judge can name them on evidence: what an MIS estimator gives on average when its two weights
// do not sum to 1, and what Russian roulette gives in the furnace when it does not divide by q.
#pragma once

#include "labs/07_path_tracing/exact.h"

#include <functional>
#include <utility>
#include <vector>

namespace mc::grade::lab7 {

/// A weight an MIS estimator gives a sample of strategy a, as a function of its density p_a
/// under that strategy and p_b under the other (per steradian): the power heuristic
/// p_a²/(p_a² + p_b²), the balance heuristic p_a/(p_a + p_b) (both 0 when p_a = 0), 1, or 1/2.
enum class Weight { Power, Balance, One, Half };
double misWeight(Weight w, double pdfA, double pdfB);

/// How pathTraceMis weights: its light sample by light(p_light, p_bsdf), the emission its
/// BSDF-sampled ray meets by bsdf(p_bsdf, p_light), p_bsdf bsdf.h's mixture pdf. p_light is
/// pmf·p_ω for one light chosen by power, or with everyLight each light's own p_ω (one sample of
/// every light, its pmf divided out: correct-nee-every-light).
struct MisRule {
    Weight light = Weight::Power, bsdf = Weight::Power;
    bool everyLight = false;
};

/// ∫ g(ω, p_ω(ω)) dω over the directions from x toward the light's front side (0 when x sees
/// its back), p_ω the light's own density per steradian at x (path_tracing.h: r²/(A·|cos θ′|),
/// a sphere's cone density), by Gauss–Legendre quadrature over the light's own parametrization:
/// a quad's (s, t), a triangle's map of the square with its Jacobian, a disc's polar coordinates,
/// a sphere's cone of directions in (1 − cos θ, φ). RGB.
Vec3 integrateOverLight(const Scene& scene, const Light& light, const Vec3& x,
                        const std::function<Vec3(const Vec3& wi, double pdf)>& g);

/// pathTraceBsdf's mean at a direct-light case (maxDepth 1) when the throughput is never
/// multiplied by a bounce's weight: each BSDF-sampled direction that meets a light's front side
/// brings its Lₑ, so Σ over the lights of Lₑ·∫ p_bsdf dω over each one's front side, RGB.
Vec3 bsdfUnweightedDirect(const PathCase& c);

/// pathTraceMis's mean at a direct-light case (maxDepth 1) under `rule`: Σ over the lights of
/// ∫ (w_light + w_bsdf)·f·Lₑ·cos θ dω over each one's front side (integrateOverLight). It is
/// exactDirect(c) when the two weights sum to 1.
Vec3 misDirect(const PathCase& c, const MisRule& rule);

/// At a point x of the furnace's faces (n its inward normal): the expected weight of each side
/// of one MIS bounce there, {∫ w_light·cos θ/π dω, ∫ w_bsdf·cos θ/π dω} over the hemisphere
/// (every direction meets a face, whose light pdf is pmf·r²/(A·cos θ′)). They sum to 1 when the
/// two weights do.
std::pair<double, double> furnaceWeights(const Vec3& x, const Vec3& n, const MisRule& rule);

/// The furnace chain's resolution for the judge: 4 × 4 cells of 4 × 4 nodes a face, whose means
/// are within 1e-3 (relative) of the limit at every furnace case (test_exact.cpp).
inline constexpr int kFurnaceCells = 4;

/// The furnace's path vertices x₀, x₁, … at case c as a Markov chain on the cube's faces: x₀
/// where the camera ray hits, x_{j+1} cosine-distributed about x_j's normal (BSDF sampling of
/// the diffuse faces; roulette divided by q leaves the law unchanged). E[g(x_j)] for
/// j = 0 … count − 1 by a Nyström discretization, `cells`² cells of 4 × 4 Gauss nodes on each
/// face (cells a multiple of 4, so that the central half's edges are cell edges).
std::vector<double> furnaceVertexMeans(const PathCase& c, int count,
                                       const std::function<double(const Vec3& x, const Vec3& n)>& g,
                                       int cells = kFurnaceCells);

/// pathTraceMis's mean at a furnace case under `rule`: Lₑ·(1 + Σ_{j<D} a^{j+1}·E[W(x_j)]), W
/// the two sides' expected weights at x_j summed (furnaceWeights). exactFurnace(c) when they sum
/// to 1. `cells`: the chain's resolution (furnaceVertexMeans).
Vec3 misFurnace(const PathCase& c, const MisRule& rule, int cells = kFurnaceCells);

/// A strategy's mean at a furnace case when Russian roulette with q = min(1, max channel of β),
/// β the throughput after the bounce's weight, ends paths after each bounce from vertex `start`
/// on and does not divide the survivors' β by q (MIS weighted by `rule`, whose weights sum to
/// 1). β stays a^k, so a term at vertex k counts with the probability S_k = Π_{j<k, j≥start}
/// min(1, a^{j+1}) of surviving to it: BSDF sampling gives Lₑ·Σ_k a^k·S_k, NEE
/// Lₑ·(1 + Σ_{j<D} a^{j+1}·S_j), MIS Lₑ·(1 + Σ_{j<D} a^{j+1}·(S_j·E[w_light] + S_{j+1}·E[w_bsdf]))
/// (the light sample at x_j needs the path to reach x_j, the emission its BSDF ray meets one
/// more survival).
Vec3 rouletteUndividedFurnace(const PathCase& c, Strategy strategy, int start, const MisRule& rule,
                              int cells = kFurnaceCells);

} // namespace mc::grade::lab7
