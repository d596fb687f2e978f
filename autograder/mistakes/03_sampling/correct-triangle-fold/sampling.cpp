// Lab 3 catalogue (correct): squareToTriangle() by folding the unit square onto the triangle:
// keep u when u1 + u2 <= 1, else reflect it to (1 - u1, 1 - u2). Uniform, and 2-to-1.
#include "sampling.h"

#include <cmath>

namespace lab3 {

mc::Vec2 sampleDiscRejection(mc::Rng& rng) {
    for (;;) {
        double x = 2.0 * rng.uniform() - 1.0, y = 2.0 * rng.uniform() - 1.0;
        if (x * x + y * y <= 1.0) return {x, y};
    }
}

mc::Vec2 squareToDiscPolar(mc::Vec2 u) {
    double r = std::sqrt(u.x), theta = mc::kTwoPi * u.y;
    return {r * std::cos(theta), r * std::sin(theta)};
}

mc::Vec2 squareToDiscConcentric(mc::Vec2 u) {
    double a = 2.0 * u.x - 1.0, b = 2.0 * u.y - 1.0;
    if (a == 0.0 && b == 0.0) return {0.0, 0.0};
    double r, theta;
    if (std::fabs(a) > std::fabs(b)) {
        r = a;
        theta = (mc::kPi / 4.0) * (b / a);
    } else {
        r = b;
        theta = mc::kPi / 2.0 - (mc::kPi / 4.0) * (a / b);
    }
    return {r * std::cos(theta), r * std::sin(theta)};
}

double uniformDiscPdf(mc::Vec2 p) {
    return p.x * p.x + p.y * p.y <= 1.0 ? mc::kInvPi : 0.0;
}

mc::Vec2 squareToTriangle(mc::Vec2 u) {
    if (u.x + u.y <= 1.0) return u;
    return {1.0 - u.x, 1.0 - u.y};
}

double uniformTrianglePdf(mc::Vec2 b) {
    return b.x >= 0.0 && b.y >= 0.0 && b.x + b.y <= 1.0 ? 2.0 : 0.0;
}

mc::Vec3 sampleTrianglePoint(const mc::Vec3& p0, const mc::Vec3& p1, const mc::Vec3& p2,
                             mc::Vec2 u) {
    mc::Vec2 b = squareToTriangle(u);
    return b.x * p0 + b.y * p1 + (1.0 - b.x - b.y) * p2;
}

double trianglePointPdf(const mc::Vec3& p0, const mc::Vec3& p1, const mc::Vec3& p2) {
    return 2.0 / glm::length(glm::cross(p1 - p0, p2 - p0));
}

} // namespace lab3
