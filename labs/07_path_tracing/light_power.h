// Lab 7 (given): choosing one light of a scene in proportion to its power.
//
// Next-event estimation samples one light per vertex. Choosing it by power sends the samples
// where most light comes from: a light's power is Φ = π·A·mean(Lₑ) (its area A, a sphere's
// 4πR², times the channels' mean radiance), the flux a uniform Lambertian emitter of that
// radiance sends from its front side.
#pragma once

#include "mc/scene.h"

#include <cstdint>
#include <vector>

namespace lab7 {

class LightPower {
public:
    /// The distribution over scene.lights. Lights of zero power have probability 0; when every
    /// light has zero power (or there is none), each light is equally likely.
    explicit LightPower(const mc::Scene& scene);

    std::size_t count() const { return pmf_.size(); }
    /// The probability of choosing light `light` (index into scene.lights); 0 past the end.
    double pmf(std::uint32_t light) const { return light < pmf_.size() ? pmf_[light] : 0.0; }
    /// The light chosen by u in [0, 1), by inverting the cumulative distribution: light i is
    /// returned for u in [cdf(i), cdf(i + 1)), so with probability pmf(i). count() > 0.
    std::uint32_t pick(double u) const;

private:
    std::vector<double> pmf_, cdf_; // cdf_[i] = Σ_{j<i} pmf_[j], and cdf_.back() = 1
};

} // namespace lab7
