// Lab 3: write the functions below. Their contracts are in sampling.h.
#include "sampling.h"

#include "mc/not_implemented.h"

namespace lab3 {

mc::Vec2 sampleDiscRejection(mc::Rng& rng) {
    // TODO: draw x = 2u - 1 and y = 2v - 1 until the point lies in the unit disc.
    (void)rng;
    throw mc::NotImplemented("lab3::sampleDiscRejection");
}

mc::Vec2 squareToDiscPolar(mc::Vec2 u) {
    // TODO: r = sqrt(u.x), theta = 2 pi u.y.
    (void)u;
    throw mc::NotImplemented("lab3::squareToDiscPolar");
}

mc::Vec2 squareToDiscConcentric(mc::Vec2 u) {
    // TODO: the Shirley-Chiu map, wedge by wedge.
    (void)u;
    throw mc::NotImplemented("lab3::squareToDiscConcentric");
}

double uniformDiscPdf(mc::Vec2 p) {
    // TODO: 1/pi inside the unit disc, 0 outside.
    (void)p;
    throw mc::NotImplemented("lab3::uniformDiscPdf");
}

mc::Vec2 squareToTriangle(mc::Vec2 u) {
    // TODO: b0 = 1 - sqrt(u.x), b1 = sqrt(u.x) * u.y.
    (void)u;
    throw mc::NotImplemented("lab3::squareToTriangle");
}

double uniformTrianglePdf(mc::Vec2 b) {
    // TODO: 2 inside the triangle b0, b1 >= 0, b0 + b1 <= 1; 0 outside.
    (void)b;
    throw mc::NotImplemented("lab3::uniformTrianglePdf");
}

mc::Vec3 sampleTrianglePoint(const mc::Vec3& p0, const mc::Vec3& p1, const mc::Vec3& p2,
                             mc::Vec2 u) {
    // TODO: barycentrics from squareToTriangle(u), then the weighted sum of the corners.
    (void)p0;
    (void)p1;
    (void)p2;
    (void)u;
    throw mc::NotImplemented("lab3::sampleTrianglePoint");
}

double trianglePointPdf(const mc::Vec3& p0, const mc::Vec3& p1, const mc::Vec3& p2) {
    // TODO: one over the triangle's area (half the length of a cross product).
    (void)p0;
    (void)p1;
    (void)p2;
    throw mc::NotImplemented("lab3::trianglePointPdf");
}

} // namespace lab3
