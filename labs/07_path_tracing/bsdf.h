// Lab 7 (given): the suite's material as a BSDF, with the sampling a path tracer needs.
//
// A material (mc/material.h) reflects with f(ωo, ωi) = ρ/π + f_s(ωo, ωi): lab 4's diffuse part
// plus lab 6's normalized Phong lobe, f_s = k_s·(n+2)/(2π)·cosⁿα. Both directions are unit
// vectors pointing away from the surface; `n` is the unit normal of the side the path arrives
// on. Nothing is transmitted: f = 0 when ωo or ωi lies below the surface (ω·n ≤ 0).
//
// Sampling is a one-sample mixture: the diffuse part (cosine-weighted hemisphere about n) with
// probability P_d, the lobe (lab 6's squareToPhongLobe about the mirror direction of ωo) with
// probability 1 − P_d, P_d = mean(ρ) / (mean(ρ) + mean(k_s)), the channels' means of the two
// albedos. The pdf of a direction is therefore the mixture's, P_d·cos θ/π + (1 − P_d)·lobe pdf,
// whichever part drew it; this is the density MIS needs.
#pragma once

#include "mc/material.h"
#include "mc/math.h"

namespace lab7 {

/// f(ωo, ωi) per channel, sr⁻¹: ρ/π + lab6::phongBrdf(m, n, ωo, ωi), 0 when ωo·n ≤ 0 or ωi·n ≤ 0.
mc::Vec3 bsdfEval(const mc::Material& m, const mc::Vec3& n, const mc::Vec3& wo, const mc::Vec3& wi);

/// The density per steradian with which bsdfSample(m, n, ωo, ...) draws ωi (the mixture's pdf,
/// see above); 0 for ωi below the surface, for ωo below it, and for a black material.
double bsdfPdf(const mc::Material& m, const mc::Vec3& n, const mc::Vec3& wo, const mc::Vec3& wi);

/// One sampled direction.
struct BsdfSample {
    mc::Vec3 wi;        ///< unit, away from the surface, ωi·n > 0
    double pdf = 0.0;   ///< bsdfPdf(m, n, ωo, ωi) > 0
    mc::Vec3 weight{0}; ///< f(ωo, ωi)·(ωi·n) / pdf per channel, finite and ≥ 0
};

/// A direction from the mixture, from uChoice (which part) and u (the part's warp), all uniform
/// in [0, 1). False when it gives no direction that light can arrive from: a black material,
/// ωo below the surface, or a lobe direction that falls below it (a path ends there). The
/// probability of false is part of the estimator: do not draw again.
bool bsdfSample(const mc::Material& m, const mc::Vec3& n, const mc::Vec3& wo, double uChoice,
                mc::Vec2 u, BsdfSample& sample);

/// The probability P_d of drawing from the diffuse part (see above); 0 for a black material.
double diffuseChoiceProbability(const mc::Material& m);

} // namespace lab7
