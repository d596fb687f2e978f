// Lab 6's diffuse-hit answer (diffuse_hit.h) against its own quadrature at twice the resolution,
// and against a Monte Carlo estimate written from the case's definition alone: Phong lobe
// directions about +z, a ray-plane hit on the frame or its hole, a uniform point on the lower
// light, Lambert's weights.
#include "labs/06_glossy/diffuse_hit.h"
#include "labs/06_glossy/lobe_math.h"
#include "mc/rng.h"
#include "mclab_catch.h"

#include <cmath>

using namespace mc;
using namespace mc::grade::lab6;

TEST_CASE("the diffuse-hit mean has converged in its quadrature", "[lab6]") {
    const Vec3 coarse = diffuseHitMean(16), fine = diffuseHitMean(32);
    const Vec3 backCoarse = coarse + backEmissionExcess(16),
               backFine = fine + backEmissionExcess(32);
    for (int k = 0; k < 3; ++k) {
        CHECK(coarse[k] == Approx(fine[k]).epsilon(1e-11));
        CHECK(backCoarse[k] == Approx(backFine[k]).epsilon(1e-11));
    }
}

TEST_CASE("the diffuse-hit means agree with a Monte Carlo estimate from the case's definition",
          "[lab6]") {
    // One lobe direction and one light point a sample; 10⁶ samples from a fixed seed. Each check
    // allows 5 standard errors: a correct mean fails it with probability below 1e-6 for any seed.
    const double n = kDiffuseHitExponent, h = kDiffuseHeight, a = kDiffuseHalfSide,
                 b = kBackLightHalfSide, l = kHitLightHalfSide, z = kHitLightHeight,
                 area = 4.0 * l * l;
    const Vec3 bound = diffuseHitBound();
    Rng rng(2026, 6);
    const int count = 1000000;
    double sum = 0.0, sum2 = 0.0, backSum = 0.0, backSum2 = 0.0, largest = 0.0;
    for (int i = 0; i < count; ++i) {
        const double cosTheta = std::pow(1.0 - rng.uniform(), 1.0 / (n + 1.0));
        const double sinTheta = std::sqrt(std::max(0.0, 1.0 - cosTheta * cosTheta));
        const double phi = kTwoPi * rng.uniform();
        const Vec3 w(sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta);
        const Vec3 y(l * (2.0 * rng.uniform() - 1.0), l * (2.0 * rng.uniform() - 1.0), z);
        const double weight = kDiffuseHitSpecular.x * (n + 2.0) / (n + 1.0) * cosTheta;
        double value = 0.0, back = 0.0;
        const Vec3 p = w * (h / w.z); // the ray from x meets the plane of D
        if (std::fabs(p.x) <= b && std::fabs(p.y) <= b) {
            back = weight * kDiffuseHitRadiance.x; // the hole's light, met from behind
        } else if (std::fabs(p.x) <= a && std::fabs(p.y) <= a) {
            const Vec3 d = y - p;
            const double r2 = glm::dot(d, d), cosAtD = -d.z / std::sqrt(r2),
                         cosAtLight = cosAtD; // both planes are horizontal
            value = weight * kDiffuseHitAlbedo.x / kPi * kDiffuseHitRadiance.x * cosAtD *
                    cosAtLight * area / r2;
        }
        largest = std::max(largest, value);
        sum += value;
        sum2 += value * value;
        backSum += value + back;
        backSum2 += (value + back) * (value + back);
    }
    auto standardError = [count](double s, double s2) {
        const double mean = s / count;
        return std::sqrt((s2 / count - mean * mean) / (count - 1));
    };
    CHECK(std::fabs(sum / count - diffuseHitMean().x) < 5.0 * standardError(sum, sum2));
    CHECK(std::fabs(backSum / count - diffuseHitMean().x - backEmissionExcess().x) <
          5.0 * standardError(backSum, backSum2));
    CHECK(largest <= bound.x);
    CHECK(sum / count > 0.2 * bound.x); // the bound is not loose by orders of magnitude
}
