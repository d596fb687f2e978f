#include "labs/06_glossy/diffuse_hit.h"

#include "core/quadrature.h"
#include "labs/04_area_light/irradiance.h"
#include "labs/06_glossy/lobe_math.h"

#include <cmath>
#include <vector>

namespace mc::grade::lab6 {

namespace {

double lightArea() {
    return 4.0 * kHitLightHalfSide * kHitLightHalfSide;
}

} // namespace

Vec3 diffuseHitMean(int pieces) {
    const double h = kDiffuseHeight, l = kHitLightHalfSide, z = kHitLightHeight,
                 n = kDiffuseHitExponent;
    const std::vector<Vec3> light = {{-l, -l, z}, {l, -l, z}, {l, l, z}, {-l, l, z}};
    const Vec3 litSide(0.0, 0.0, -1.0); // D's side that faces the light (and x)
    auto integrand = [&](double x, double y) {
        const Vec3 p(x, y, h);
        const double r2 = glm::dot(p, p);
        return std::pow(h * h / r2, 0.5 * (n + 2.0)) / r2 *
               lab4cases::polygonIrradiance(light, p, litSide);
    };
    // D and the light are both centred on the z axis and square, so the integrand has the
    // square's symmetry: four times the quadrant x, y ≥ 0.
    const double a = kDiffuseHalfSide;
    const double quadrant = integrate1D(
        [&](double x) {
            return integrate1D([&](double y) { return integrand(x, y); }, 0.0, a, pieces);
        },
        0.0, a, pieces);
    const Vec3 scale = kDiffuseHitSpecular * ((n + 2.0) / kTwoPi) * (kDiffuseHitAlbedo / kPi) *
                       kDiffuseHitRadiance;
    return scale * (4.0 * quadrant);
}

Vec3 diffuseHitBound() {
    const double n = kDiffuseHitExponent, d = kDiffuseHeight - kHitLightHeight;
    return kDiffuseHitSpecular * ((n + 2.0) / (n + 1.0)) * (kDiffuseHitAlbedo / kPi) *
           kDiffuseHitRadiance * (lightArea() / (d * d));
}

} // namespace mc::grade::lab6
