// Lab 6: write the functions below. Their contracts are in glossy.h.
#include "glossy.h"

#include "area_light.h" // lab 4: directLight
#include "mc/frame.h"
#include "mc/not_implemented.h"

namespace lab6 {

mc::Vec3 squareToPhongLobe(mc::Vec2 u, double exponent) {
    // TODO: cos θ = (1 − u.x)^(1/(n+1)), φ = 2π·u.y; sin θ from (1 − cos θ)(1 + cos θ).
    (void)u;
    (void)exponent;
    throw mc::NotImplemented("lab6::squareToPhongLobe");
}

double phongLobePdf(const mc::Vec3& w, double exponent) {
    // TODO: (n+1)/(2π)·cosⁿθ above the tangent plane, 0 below.
    (void)w;
    (void)exponent;
    throw mc::NotImplemented("lab6::phongLobePdf");
}

mc::Vec3 reflect(const mc::Vec3& wo, const mc::Vec3& n) {
    // TODO: the mirror direction of wo about n.
    (void)wo;
    (void)n;
    throw mc::NotImplemented("lab6::reflect");
}

mc::Vec3 phongBrdf(const mc::Material& m, const mc::Vec3& n, const mc::Vec3& wo,
                   const mc::Vec3& wi) {
    // TODO: specular·(n+2)/(2π)·cosⁿα, α between wi and reflect(wo, n); 0 below the surface.
    (void)m;
    (void)n;
    (void)wo;
    (void)wi;
    throw mc::NotImplemented("lab6::phongBrdf");
}

mc::Vec3 glossyReflection(const mc::SurfacePoint& x, const mc::Vec3& wo, const mc::Material& m,
                          int samples, int lightSamples, mc::Tracer& tracer, mc::Rng& rng) {
    // TODO: for each of `samples` directions of the lobe about reflect(wo, x.n)
    // (mc::Frame(axis).toWorld): skip it below the surface; trace it; at the hit take the
    // light's emission (front side) plus lab4::directLight() there (normal facing the ray);
    // add phongBrdf · Lᵢ · (ωᵢ·n) / pdf. Return the average.
    (void)x;
    (void)wo;
    (void)m;
    (void)samples;
    (void)lightSamples;
    (void)tracer;
    (void)rng;
    throw mc::NotImplemented("lab6::glossyReflection");
}

} // namespace lab6
