// Lab 5 catalogue: area samples not converted to solid angle: Lₑ·cos θ·4πR², without cos θ′/r².
#include "sphere_light.h"

#include "mc/frame.h"
#include "mc/hemisphere.h"

#include <cmath>

namespace lab5 {

namespace {

// u = (first draw, second draw), in that order.
mc::Vec2 nextSquare(mc::Rng& rng) {
    const double a = rng.uniform();
    const double b = rng.uniform();
    return {a, b};
}

// Radiance the closest hit of `ray` brings from light `light` (its outside only), else 0.
mc::Vec3 lightAlong(const mc::Ray& ray, const mc::Light& light, mc::Tracer& tracer) {
    mc::Hit hit;
    if (!tracer.trace(ray, hit) || hit.primitive != light.primitive) return mc::Vec3(0.0);
    return tracer.scene().emitted(hit.primitive, hit.surface, -ray.d);
}

// Σ over `samples` points uniform on the sphere's surface of cos θ·cos θ′/r² · 4πR², divided
// by `samples`: the irradiance per unit radiance.
double areaEstimate(const mc::SurfacePoint& x, const mc::Sphere& sphere, int samples,
                    mc::Tracer& tracer, mc::Rng& rng) {
    const double area = sphere.area();
    double sum = 0.0;
    for (int i = 0; i < samples; ++i) {
        const mc::Vec2 u = nextSquare(rng);
        // Uniform on the unit sphere: z = 1 − 2u.x, φ = 2π u.y; sin θ from (1 − z)(1 + z).
        const double z = 1.0 - 2.0 * u.x;
        const double sinTheta = std::sqrt(std::fmax(0.0, (1.0 - z) * (1.0 + z)));
        const double phi = mc::kTwoPi * u.y;
        const mc::Vec3 ny(sinTheta * std::cos(phi), sinTheta * std::sin(phi), z);
        const mc::Vec3 y = sphere.center + sphere.radius * ny;
        const mc::Vec3 d = y - x.p;
        const double r2 = glm::dot(d, d);
        if (!(r2 > 0.0)) continue; // y = x: no direction
        // Both cosines times r; the signs decide: below x's horizon, or y on the far half.
        const double cosR = glm::dot(x.n, d), cosLightR = -glm::dot(ny, d);
        if (!(cosR > 0.0) || !(cosLightR > 0.0)) continue;
        const double g = cosR / std::sqrt(r2); // cos θ alone: cos θ′/r² is missing
        if (!std::isfinite(g)) continue;       // y within ~1e-154 of x
        if (!tracer.unoccluded(mc::spawnRayTo(x.p, x.pError, x.n, y))) continue;
        sum += g;
    }
    return sum * area / double(samples);
}

template <class PerLight>
mc::Vec3 sumOverSphereLights(const mc::Vec3& albedo, mc::Tracer& tracer, PerLight perLight) {
    mc::Vec3 total(0.0);
    for (const mc::Light& light : tracer.scene().lights) {
        if (light.shape != mc::ShapeKind::Sphere) continue; // lab 4's lights
        const mc::Vec3 e = perLight(light, tracer.scene().spheres[light.shapeIndex]);
        if (mc::isFinite(e)) total += e;
    }
    return albedo * mc::kInvPi * total;
}

} // namespace

mc::Vec3 sphereLightNaive(const mc::SurfacePoint& x, const mc::Vec3& albedo, int samples,
                          mc::Tracer& tracer, mc::Rng& rng) {
    if (samples < 1) return mc::Vec3(0.0);
    const mc::Frame frame(x.n);
    return sumOverSphereLights(albedo, tracer, [&](const mc::Light& light, const mc::Sphere&) {
        mc::Vec3 sum(0.0);
        for (int i = 0; i < samples; ++i) {
            const mc::Vec3 local = mc::squareToUniformHemisphere(nextSquare(rng));
            const mc::Vec3 w = frame.toWorld(local);
            sum += lightAlong(mc::spawnRay(x.p, x.pError, x.n, w), light, tracer) *
                   (local.z * mc::kTwoPi);
        }
        return sum / double(samples);
    });
}

mc::Vec3 sphereLightArea(const mc::SurfacePoint& x, const mc::Vec3& albedo, int samples,
                         mc::Tracer& tracer, mc::Rng& rng) {
    if (samples < 1) return mc::Vec3(0.0);
    return sumOverSphereLights(
        albedo, tracer, [&](const mc::Light& light, const mc::Sphere& sphere) {
            return light.radiance * areaEstimate(x, sphere, samples, tracer, rng);
        });
}

mc::Vec3 sphereLightCone(const mc::SurfacePoint& x, const mc::Vec3& albedo, int samples,
                         mc::Tracer& tracer, mc::Rng& rng) {
    if (samples < 1) return mc::Vec3(0.0);
    return sumOverSphereLights(
        albedo, tracer, [&](const mc::Light& light, const mc::Sphere& sphere) {
            const mc::Vec3 toCentre = sphere.center - x.p;
            const double d = glm::length(toCentre);
            const double cosThetaMax = d > sphere.radius ? coneCosThetaMax(sphere.radius, d) : 1.0;
            // On or inside the sphere there is no cone; a sphere so small that its cone rounds to a
            // single direction (R/d below ~1e-8) has none a double can hold either.
            if (!(cosThetaMax < 1.0))
                return light.radiance * areaEstimate(x, sphere, samples, tracer, rng);
            const mc::Frame frame(toCentre / d);
            const double pdf = conePdf(cosThetaMax);
            mc::Vec3 sum(0.0);
            for (int i = 0; i < samples; ++i) {
                const mc::Vec3 w = frame.toWorld(squareToCone(nextSquare(rng), cosThetaMax));
                const double cosTheta = glm::dot(x.n, w);
                if (!(cosTheta > 0.0)) continue; // below x's horizon: no light, no ray
                sum += lightAlong(mc::spawnRay(x.p, x.pError, x.n, w), light, tracer) *
                       (cosTheta / pdf);
            }
            return sum / double(samples);
        });
}

mc::Vec3 squareToCone(mc::Vec2 u, double cosThetaMax) {
    // 1 − cos θ directly, so a narrow cone keeps its precision; sin²θ = (1 − cos θ)(1 + cos θ).
    const double oneMinusCos = u.x * (1.0 - cosThetaMax);
    const double cosTheta = 1.0 - oneMinusCos;
    const double sinTheta = std::sqrt(std::fmax(0.0, oneMinusCos * (2.0 - oneMinusCos)));
    const double phi = mc::kTwoPi * u.y;
    return {sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta};
}

double conePdf(double cosThetaMax) {
    return mc::kInv2Pi / (1.0 - cosThetaMax);
}

double coneCosThetaMax(double radius, double distance) {
    const double s = radius / distance; // sin θmax
    if (!(s < 1.0)) return 0.0;         // tangent: the cone is the hemisphere toward the centre
    if (s < 0.5) {
        // 1 − cos θmax = sin²θmax / (1 + cos θmax): no cancellation for a small, far sphere.
        const double s2 = s * s;
        return 1.0 - s2 / (1.0 + std::sqrt(1.0 - s2));
    }
    // cos²θmax = (d − R)(d + R)/d²: d − R is exact (Sterbenz) when R ≥ d/2, unlike 1 − s².
    return std::sqrt((distance - radius) * (distance + radius)) / distance;
}

} // namespace lab5
