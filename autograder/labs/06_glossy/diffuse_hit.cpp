#include "labs/06_glossy/diffuse_hit.h"

#include "core/quadrature.h"
#include "labs/04_area_light/irradiance.h"
#include "labs/06_glossy/lobe_math.h"

#include <cmath>
#include <functional>
#include <vector>

namespace mc::grade::lab6 {

namespace {

double lightArea() {
    return 4.0 * kHitLightHalfSide * kHitLightHalfSide;
}

// ∫ over [−w, w]² of g(x, y) (h/r)^(n+2)/r² dA, the quadrant's integral times 4 (g, D and the
// lights are symmetric about both axes).
double planeIntegral(const std::function<double(double, double)>& g, double w, int pieces) {
    const double h = kDiffuseHeight, n = kDiffuseHitExponent;
    auto f = [&](double x, double y) {
        const double r2 = x * x + y * y + h * h;
        return std::pow(h * h / r2, 0.5 * (n + 2.0)) / r2 * g(x, y);
    };
    return 4.0 * integrate1D(
                     [&](double x) {
                         return integrate1D([&](double y) { return f(x, y); }, 0.0, w, pieces);
                     },
                     0.0, w, pieces);
}

// k_s·(n+2)/(2π)·Lₑ, RGB: the factor every term shares.
Vec3 lobeFactor() {
    return kDiffuseHitSpecular * ((kDiffuseHitExponent + 2.0) / kTwoPi) * kDiffuseHitRadiance;
}

} // namespace

Vec3 diffuseHitMean(int pieces) {
    const double l = kHitLightHalfSide, z = kHitLightHeight;
    const std::vector<Vec3> light = {{-l, -l, z}, {l, -l, z}, {l, l, z}, {-l, l, z}};
    const Vec3 litSide(0.0, 0.0, -1.0); // D's side that faces the lower light (and x)
    auto irradiance = [&](double x, double y) {
        return lab4cases::polygonIrradiance(light, Vec3(x, y, kDiffuseHeight), litSide);
    };
    // The frame: the whole square less its hole.
    const double frame = planeIntegral(irradiance, kDiffuseHalfSide, pieces) -
                         planeIntegral(irradiance, kBackLightHalfSide, pieces);
    return lobeFactor() * (kDiffuseHitAlbedo / kPi) * frame;
}

Vec3 backEmissionExcess(int pieces) {
    return lobeFactor() *
           planeIntegral([](double, double) { return 1.0; }, kBackLightHalfSide, pieces);
}

Vec3 diffuseHitBound() {
    const double n = kDiffuseHitExponent, d = kDiffuseHeight - kHitLightHeight;
    return kDiffuseHitSpecular * ((n + 2.0) / (n + 1.0)) * (kDiffuseHitAlbedo / kPi) *
           kDiffuseHitRadiance * (lightArea() / (d * d));
}

} // namespace mc::grade::lab6
