// Lab 7 (given): lights chosen by power. The contract is in light_power.h.
#include "light_power.h"

#include <algorithm>

namespace lab7 {

namespace {

double lightArea(const mc::Scene& scene, const mc::Light& light) {
    return scene.primitiveArea(light.primitive);
}

} // namespace

LightPower::LightPower(const mc::Scene& scene) {
    double total = 0.0;
    for (const mc::Light& light : scene.lights) {
        const mc::Vec3& le = light.radiance;
        const double power = mc::kPi * lightArea(scene, light) * (le.x + le.y + le.z) / 3.0;
        pmf_.push_back(std::max(power, 0.0));
        total += pmf_.back();
    }
    for (double& p : pmf_)
        p = total > 0.0 ? p / total : 1.0 / double(pmf_.size());
    cdf_.assign(pmf_.size() + 1, 0.0);
    for (std::size_t i = 0; i < pmf_.size(); ++i)
        cdf_[i + 1] = cdf_[i] + pmf_[i];
    cdf_.back() = 1.0;
}

std::uint32_t LightPower::pick(double u) const {
    // The last i with cdf_[i] <= u. A light of probability 0 is never returned: not one before
    // a later light (equal cdf entries), nor one at the end, where rounding can leave cdf_[i]
    // a hair below 1.
    const auto it = std::upper_bound(cdf_.begin(), cdf_.end() - 1, u);
    std::size_t i = std::size_t(it - cdf_.begin());
    i = i == 0 ? 0 : i - 1;
    while (i + 1 < pmf_.size() && pmf_[i] == 0.0)
        ++i;
    while (i > 0 && pmf_[i] == 0.0)
        --i;
    return std::uint32_t(i);
}

} // namespace lab7
