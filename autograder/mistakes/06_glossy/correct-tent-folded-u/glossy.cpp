// Lab 6, reference solution.
#include "glossy.h"

#include "area_light.h" // lab 4: directLight
#include "mc/frame.h"

#include <cmath>

namespace lab6 {

mc::Vec3 squareToPhongLobe(mc::Vec2 u, double exponent) {
    // cos θ = (1 − u)^(1/(n+1)) = exp(log1p(−u)/(n+1)); 1 − cos θ from expm1 keeps its digits
    // when cos θ rounds to 1 (large n), so sin θ is right near the axis.
    // The tent 1 − |2u − 1| is uniform on [0, 1] when u is, and reaches each value from two u.
    const double folded = 1.0 - std::fabs(2.0 * u.x - 1.0);
    const double e = std::log1p(-folded) / (exponent + 1.0);
    const double cosTheta = std::exp(e);
    const double oneMinusCos = -std::expm1(e);
    const double sinTheta = mc::safeSqrt(oneMinusCos * (1.0 + cosTheta));
    const double phi = mc::kTwoPi * u.y;
    return {std::cos(phi) * sinTheta, std::sin(phi) * sinTheta, cosTheta};
}

double phongLobePdf(const mc::Vec3& w, double exponent) {
    if (!(w.z > 0.0)) return 0.0;
    return (exponent + 1.0) * mc::kInv2Pi * std::pow(std::fmin(w.z, 1.0), exponent);
}

mc::Vec3 reflect(const mc::Vec3& wo, const mc::Vec3& n) {
    return 2.0 * glm::dot(wo, n) * n - wo;
}

mc::Vec3 phongBrdf(const mc::Material& m, const mc::Vec3& n, const mc::Vec3& wo,
                   const mc::Vec3& wi) {
    if (!(glm::dot(wi, n) > 0.0) || !(glm::dot(wo, n) > 0.0)) return mc::Vec3(0.0);
    const double cosAlpha = std::fmin(glm::dot(wi, reflect(wo, n)), 1.0);
    if (!(cosAlpha > 0.0)) return mc::Vec3(0.0);
    return m.specular * ((m.exponent + 2.0) * mc::kInv2Pi * std::pow(cosAlpha, m.exponent));
}

mc::Vec3 glossyReflection(const mc::SurfacePoint& x, const mc::Vec3& wo, const mc::Material& m,
                          int samples, int lightSamples, mc::Tracer& tracer, mc::Rng& rng) {
    if (samples < 1) return mc::Vec3(0.0);
    const mc::Scene& scene = tracer.scene();
    const mc::Frame lobe(reflect(wo, x.n));
    mc::Vec3 sum(0.0);
    for (int i = 0; i < samples; ++i) {
        const double u1 = rng.uniform(), u2 = rng.uniform();
        const mc::Vec3 local = squareToPhongLobe({u1, u2}, m.exponent);
        const double pdf = phongLobePdf(local, m.exponent);
        if (!(pdf > 0.0)) continue; // on the lobe's rim (u = 0 for the u^(1/(n+1)) variant)
        const mc::Vec3 wi = lobe.toWorld(local);
        const double cosI = glm::dot(wi, x.n);
        if (!(cosI > 0.0)) continue; // below the surface: no light arrives from there
        mc::Hit hit;
        if (!tracer.trace(mc::spawnRay(x.p, x.pError, x.n, wi), hit)) continue;
        mc::Vec3 li(0.0);
        if (scene.lightOf(hit.primitive)) li += scene.emitted(hit.primitive, hit.surface, -wi);
        const mc::Vec3 albedo = scene.materialOf(hit.primitive).diffuse;
        if (mc::maxComponent(albedo) > 0.0) {
            mc::SurfacePoint y = hit.surface;
            if (glm::dot(y.n, wi) > 0.0) y.n = -y.n; // the side the ray arrives on
            li += lab4::directLight(y, albedo, lightSamples, tracer, rng);
        }
        sum += phongBrdf(m, x.n, wo, wi) * li * (cosI / pdf);
    }
    return sum / double(samples);
}

} // namespace lab6
