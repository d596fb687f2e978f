// Lab 7, reference solution.
#include "path_tracing.h"

#include "bsdf.h"
#include "integrators.h" // lab7::Strategy
#include "mc/frame.h"
#include "sampling.h"     // lab 3: disc and triangle points
#include "sphere_light.h" // lab 5: the cone a sphere subtends

#include <algorithm>
#include <cmath>

namespace lab7 {

namespace {

constexpr int kRouletteDepth = 3;

// The shading point of a hit: its normal on the side the ray arrives from.
mc::SurfacePoint facing(const mc::Hit& hit, const mc::Vec3& wo) {
    mc::SurfacePoint x = hit.surface;
    if (glm::dot(x.n, wo) < 0.0) x.n = -x.n;
    return x;
}

bool reflects(const mc::Material& m) {
    return mc::maxComponent(m.diffuse) > 0.0 || m.isGlossy();
}

mc::Vec2 uniform2(mc::Rng& rng) {
    const double a = rng.uniform();
    return {a, rng.uniform()};
}

// Russian roulette after a bounce from vertex `depth`: false when the path ends.
bool survives(int depth, mc::Vec3& beta, mc::Rng& rng) {
    if (depth < kRouletteDepth) return true;
    const double q = std::min(1.0, mc::maxComponent(beta));
    if (!(q > 0.0) || rng.uniform() >= q) return false;
    beta /= q;
    return true;
}

// A point y uniform by area on a planar light, and the light's front normal.
mc::Vec3 planarLightPoint(const mc::Scene& scene, const mc::Light& light, mc::Vec2 u,
                          mc::Vec3& normal) {
    switch (light.shape) {
    case mc::ShapeKind::Quad: {
        const mc::Quad& q = scene.quads[light.shapeIndex];
        normal = q.normal();
        return q.pointAt(u.x, u.y);
    }
    case mc::ShapeKind::Disc: {
        const mc::Disc& d = scene.discs[light.shapeIndex];
        normal = d.normal;
        const mc::Vec2 p = lab3::squareToDiscConcentric(u) * d.radius;
        return d.center + mc::Frame(d.normal).toWorld({p.x, p.y, 0.0});
    }
    default: {
        const mc::Triangle& t = scene.triangles[light.shapeIndex];
        normal = t.normal();
        return lab3::sampleTrianglePoint(t.p0, t.p1, t.p2, u);
    }
    }
}

// The solid-angle density at x of a point y uniform by area on a light of area `area`.
double areaToSolidAngle(double area, const mc::Vec3& x, const mc::Vec3& y, const mc::Vec3& ny) {
    const mc::Vec3 d = y - x;
    const double r2 = glm::dot(d, d);
    if (!(r2 > 0.0)) return 0.0;
    const double cosLight = std::fabs(glm::dot(ny, d)) / std::sqrt(r2);
    if (!(cosLight > 0.0)) return 0.0;
    return r2 / (area * cosLight);
}

// One light sample at x, times `weight(sample)` (1 for NEE, the MIS weight): the NEE term.
template <class Weight>
mc::Vec3 lightTerm(const mc::SurfacePoint& x, const mc::Vec3& wo, const mc::Material& m,
                   const PathContext& context, mc::Tracer& tracer, mc::Rng& rng, Weight weight) {
    const double uLight = rng.uniform();
    const mc::Vec2 u = uniform2(rng);
    LightSample s;
    if (!sampleLight(tracer.scene(), *context.lights, x, uLight, u, s)) return mc::Vec3(0.0);
    if (!(mc::maxComponent(s.radiance) > 0.0)) return mc::Vec3(0.0);
    const double cosI = glm::dot(s.wi, x.n);
    if (!(cosI > 0.0)) return mc::Vec3(0.0);
    const mc::Vec3 f = bsdfEval(m, x.n, wo, s.wi);
    if (!(mc::maxComponent(f) > 0.0) ||
        !tracer.unoccluded(mc::spawnRayTo(x.p, x.pError, x.n, s.y.p)))
        return mc::Vec3(0.0);
    return f * s.radiance * (cosI / s.pdf * weight(s));
}

// The three estimators share one loop; they differ in what each vertex adds.
mc::Vec3 pathTrace(Strategy strategy, const mc::Ray& cameraRay, const PathContext& context,
                   mc::Tracer& tracer, mc::Rng& rng) {
    const mc::Scene& scene = tracer.scene();
    mc::Hit hit;
    if (!tracer.traceCamera(cameraRay, hit)) return mc::Vec3(0.0);
    mc::Vec3 wo = -glm::normalize(cameraRay.d);
    mc::Vec3 radiance(0.0), beta(1.0);
    if (scene.lightOf(hit.primitive)) radiance += scene.emitted(hit.primitive, hit.surface, wo);

    for (int depth = 0; depth < context.maxDepth; ++depth) {
        const mc::Material& m = scene.materialOf(hit.primitive);
        if (!reflects(m)) break;
        const mc::SurfacePoint x = facing(hit, wo);

        if (strategy == Strategy::Nee)
            radiance += beta * lightTerm(x, wo, m, context, tracer, rng,
                                         [](const LightSample&) { return 1.0; });
        if (strategy == Strategy::Mis)
            radiance += beta * lightTerm(x, wo, m, context, tracer, rng, [&](const LightSample& s) {
                            return powerHeuristic(s.pdf, bsdfPdf(m, x.n, wo, s.wi));
                        });

        const double uChoice = rng.uniform();
        const mc::Vec2 u = uniform2(rng);
        BsdfSample s;
        if (!bsdfSample(m, x.n, wo, uChoice, u, s)) break;
        beta *= s.weight;
        if (!survives(depth, beta, rng)) break;
        if (!tracer.trace(mc::spawnRay(x.p, x.pError, x.n, s.wi), hit)) break;
        wo = -s.wi;

        if (strategy == Strategy::Nee || !scene.lightOf(hit.primitive)) continue;
        const mc::Vec3 le = scene.emitted(hit.primitive, hit.surface, wo);
        double w = 1.0;
        if (strategy == Strategy::Mis)
            w = powerHeuristic(s.pdf,
                               lightPdf(scene, *context.lights, x.p, hit.primitive, hit.surface));
        radiance += beta * le * w;
    }
    return radiance;
}

} // namespace

bool sampleLight(const mc::Scene& scene, const LightPower& lights, const mc::SurfacePoint& x,
                 double uLight, mc::Vec2 u, LightSample& sample) {
    if (lights.count() == 0) return false;
    const std::uint32_t l = lights.pick(uLight);
    const mc::Light& light = scene.lights[l];
    double pdf = 0.0;
    if (light.shape == mc::ShapeKind::Sphere) {
        const mc::Sphere& sphere = scene.spheres[light.shapeIndex];
        const mc::Vec3 toCentre = sphere.center - x.p;
        const double d = glm::length(toCentre);
        if (!(d > sphere.radius)) return false;
        const double cosThetaMax = lab5::coneCosThetaMax(sphere.radius, d);
        const mc::Vec3 w = mc::Frame(toCentre / d).toWorld(lab5::squareToCone(u, cosThetaMax));
        const mc::Ray ray{x.p, w, mc::kInfinity};
        mc::ShapeHit shapeHit;
        if (!sphere.intersect(ray, mc::kInfinity, shapeHit)) return false; // grazes the rim
        sample.y = sphere.surfaceAt(ray, shapeHit);
        pdf = lab5::conePdf(cosThetaMax);
    } else {
        mc::Vec3 normal;
        sample.y.p = planarLightPoint(scene, light, u, normal);
        sample.y.pError = mc::Vec3(0.0);
        sample.y.n = normal;
        pdf = areaToSolidAngle(scene.primitiveArea(light.primitive), x.p, sample.y.p, normal);
    }
    const mc::Vec3 d = sample.y.p - x.p;
    sample.distance = glm::length(d);
    if (!(sample.distance > 0.0) || !(pdf > 0.0) || !std::isfinite(pdf)) return false;
    sample.wi = d / sample.distance;
    sample.radiance = scene.emitted(light.primitive, sample.y, -sample.wi);
    sample.pdf = lights.pmf(l) * pdf;
    sample.light = l;
    return sample.pdf > 0.0;
}

double lightPdf(const mc::Scene& scene, const LightPower& lights, const mc::Vec3& x,
                std::uint32_t primitive, const mc::SurfacePoint& y) {
    const std::int32_t l = scene.primitives[primitive].light;
    if (l == mc::kNone) return 0.0;
    const mc::Light& light = scene.lights[std::size_t(l)];
    const double pmf = lights.pmf(std::uint32_t(l));
    if (light.shape == mc::ShapeKind::Sphere) {
        const mc::Sphere& sphere = scene.spheres[light.shapeIndex];
        const double d = glm::length(sphere.center - x);
        if (!(d > sphere.radius)) return 0.0;
        return pmf * lab5::conePdf(lab5::coneCosThetaMax(sphere.radius, d));
    }
    return pmf * areaToSolidAngle(scene.primitiveArea(primitive), x, y.p, y.n);
}

double powerHeuristic(double pdfA, double pdfB) {
    if (!(pdfA > 0.0)) return 0.0;
    const double ratio = pdfB / pdfA; // p_a² / (p_a² + p_b²) without squaring large densities
    return 1.0 / (1.0 + ratio * ratio);
}

mc::Vec3 pathTraceBsdf(const mc::Ray& cameraRay, const PathContext& context, mc::Tracer& tracer,
                       mc::Rng& rng) {
    return pathTrace(Strategy::Bsdf, cameraRay, context, tracer, rng);
}

mc::Vec3 pathTraceNee(const mc::Ray& cameraRay, const PathContext& context, mc::Tracer& tracer,
                      mc::Rng& rng) {
    return pathTrace(Strategy::Nee, cameraRay, context, tracer, rng);
}

mc::Vec3 pathTraceMis(const mc::Ray& cameraRay, const PathContext& context, mc::Tracer& tracer,
                      mc::Rng& rng) {
    return pathTrace(Strategy::Mis, cameraRay, context, tracer, rng);
}

} // namespace lab7
