// Surface reflectance parameters: a diffuse albedo and a (normalized) Phong lobe.
#pragma once

#include "mc/math.h"

#include <string>

namespace mc {

/// Reflectance of a surface. Which parts a lab uses is up to the lab: the diffuse labs read
/// `diffuse` only; the glossy lab adds the Phong lobe f_s = specular·(exponent+2)/(2π)·cosⁿα.
/// Energy is conserved when max(diffuse + specular) ≤ 1 per channel.
struct Material {
    std::string name;
    Vec3 diffuse{0.5, 0.5, 0.5}; ///< albedo ρ in [0, 1] per channel
    Vec3 specular{0, 0, 0};      ///< Phong weight k_s in [0, 1] per channel
    double exponent = 1.0;       ///< Phong exponent n ≥ 0

    bool isGlossy() const { return maxComponent(specular) > 0.0; }
};

} // namespace mc
