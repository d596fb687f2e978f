// The catalogued mistakes of lab 4 that show in the mean, with the mean each predicts at a probe
// case, for the judge's diagnosis. Predictions integrate the mistaken integrand over each light
// numerically (Gauss–Legendre), unoccluded; they are only compared on unoccluded cases.
#pragma once

#include "cases.h"

#include <functional>
#include <string>
#include <vector>

namespace mc::grade::lab4cases {

struct MeanMistake {
    std::string description;
    std::function<Vec3(const ProbeCase&)> mean; ///< the mean estimate it gives at a case
};

/// The mistakes, most specific first.
const std::vector<MeanMistake>& meanMistakes();

/// ρ/π·Σ_lights ∫ Lₑ·cos θ·cos θ′/r² dA by quadrature, unoccluded: the exact answer computed the
/// slow way, to check the Lambert formula (and to predict each mistake, which changes a term).
Vec3 integrateOverLights(const ProbeCase& c);

} // namespace mc::grade::lab4cases
