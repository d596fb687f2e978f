#include "mc/hemisphere.h"

namespace mc {

Vec3 squareToUniformHemisphere(Vec2 u) {
    double z = 1.0 - u.x;
    // 1 − z² = u.x·(2 − u.x), without the cancellation of 1 − z² near the normal.
    double r = safeSqrt(u.x * (2.0 - u.x));
    double phi = kTwoPi * u.y;
    return {r * std::cos(phi), r * std::sin(phi), z};
}

double uniformHemispherePdf(const Vec3& w) {
    return w.z >= 0.0 ? kInv2Pi : 0.0;
}

Vec3 squareToCosineHemisphere(Vec2 u) {
    double r = safeSqrt(u.x);
    double z = safeSqrt(1.0 - u.x);
    double phi = kTwoPi * u.y;
    return {r * std::cos(phi), r * std::sin(phi), z};
}

double cosineHemispherePdf(const Vec3& w) {
    return w.z >= 0.0 ? w.z * kInvPi : 0.0;
}

} // namespace mc
