// Vector types, constants and the small numeric helpers the tracer is built from.
//
// Everything is double precision: a Monte Carlo lab measures errors down to 1e-6, and a float
// renderer's own rounding would show up in the students' convergence plots.
#pragma once

#include <cmath>
#include <glm/glm.hpp>
#include <limits>

namespace mc {

using Vec2 = glm::dvec2;
using Vec3 = glm::dvec3;

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kTwoPi = 2.0 * kPi;
inline constexpr double kInvPi = 1.0 / kPi;
inline constexpr double kInv2Pi = 1.0 / (2.0 * kPi);
inline constexpr double kInv4Pi = 1.0 / (4.0 * kPi);
inline constexpr double kInfinity = std::numeric_limits<double>::infinity();
/// Largest double below 1: the top of the half-open interval [0, 1).
inline constexpr double kOneMinusEpsilon = 0x1.fffffffffffffp-1;
/// Unit roundoff of double (half the machine epsilon).
inline constexpr double kMachineEpsilon = std::numeric_limits<double>::epsilon() * 0.5;

inline double sqr(double x) {
    return x * x;
}

/// sqrt that clamps tiny negative arguments, produced by rounding, to 0 instead of NaN.
inline double safeSqrt(double x) {
    return std::sqrt(x > 0.0 ? x : 0.0);
}

/// Bound on the relative error of n chained floating-point operations (Higham's gamma_n), used
/// to bound the error of computed hit points.
inline constexpr double gamma(int n) {
    return (n * kMachineEpsilon) / (1.0 - n * kMachineEpsilon);
}

inline bool isFinite(const Vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
inline double maxComponent(const Vec3& v) {
    return std::fmax(v.x, std::fmax(v.y, v.z));
}
inline double minComponent(const Vec3& v) {
    return std::fmin(v.x, std::fmin(v.y, v.z));
}
inline Vec3 absVec(const Vec3& v) {
    return {std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)};
}
/// Rec. 709 luminance of a linear RGB value.
inline double luminance(const Vec3& rgb) {
    return 0.2126 * rgb.x + 0.7152 * rgb.y + 0.0722 * rgb.z;
}

/// The next representable double above / below x (used to round offsets away from surfaces).
inline double nextUp(double x) {
    return std::nextafter(x, kInfinity);
}
inline double nextDown(double x) {
    return std::nextafter(x, -kInfinity);
}

} // namespace mc
