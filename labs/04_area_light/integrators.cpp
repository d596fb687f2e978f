#include "integrators.h"

#include "area_light.h"
#include "mc/frame.h"
#include "mc/hemisphere.h"
#include "stratify.h"

#include <cmath>

namespace lab4 {

const char* strategyName(Strategy strategy) {
    switch (strategy) {
    case Strategy::LightArea:
        return "light area";
    case Strategy::LightAreaIndependent:
        return "light area, independent";
    case Strategy::UniformHemisphere:
        return "uniform hemisphere";
    case Strategy::CosineHemisphere:
        return "cosine hemisphere";
    }
    return "?";
}

namespace {

// Direct light at x by sampling directions: only the rays that happen to hit a light count.
mc::Vec3 hemisphereEstimate(bool cosineWeighted, int samples, const mc::SurfacePoint& x,
                            const mc::Vec3& albedo, mc::Tracer& tracer, mc::Rng& rng) {
    const mc::Scene& scene = tracer.scene();
    const int k = samples > 1 ? int(std::sqrt(double(samples))) : 1;
    const mc::Frame frame(x.n);
    mc::Vec3 sum(0.0);
    for (const mc::Vec2& u : lab2::jittered2D(k, k, rng)) {
        const mc::Vec3 local =
            cosineWeighted ? mc::squareToCosineHemisphere(u) : mc::squareToUniformHemisphere(u);
        const double pdf =
            cosineWeighted ? mc::cosineHemispherePdf(local) : mc::uniformHemispherePdf(local);
        if (!(pdf > 0.0)) continue;
        const mc::Vec3 w = frame.toWorld(local);
        mc::Hit hit;
        if (!tracer.trace(mc::spawnRay(x.p, x.pError, x.n, w), hit)) continue;
        if (!scene.lightOf(hit.primitive)) continue;
        sum += scene.emitted(hit.primitive, hit.surface, -w) * (local.z / pdf);
    }
    return albedo * mc::kInvPi * sum / double(k * k);
}

} // namespace

mc::Vec3 shade(Strategy strategy, int samples, const mc::Ray& cameraRay, mc::Tracer& tracer,
               mc::Rng& rng) {
    mc::Hit hit;
    if (!tracer.traceCamera(cameraRay, hit)) return mc::Vec3(0.0);
    const mc::Scene& scene = tracer.scene();
    const mc::Vec3 wo = -cameraRay.d;
    if (scene.lightOf(hit.primitive)) return scene.emitted(hit.primitive, hit.surface, wo);

    mc::SurfacePoint x = hit.surface;
    if (glm::dot(x.n, wo) < 0.0) x.n = -x.n; // shade the side the camera sees
    const mc::Vec3 albedo = scene.materialOf(hit.primitive).diffuse;
    switch (strategy) {
    case Strategy::LightArea:
        return directLight(x, albedo, samples, tracer, rng);
    case Strategy::LightAreaIndependent: {
        mc::Vec3 sum(0.0);
        for (int i = 0; i < samples; ++i)
            sum += directLight(x, albedo, 1, tracer, rng);
        return sum / double(samples);
    }
    case Strategy::UniformHemisphere:
        return hemisphereEstimate(false, samples, x, albedo, tracer, rng);
    case Strategy::CosineHemisphere:
        return hemisphereEstimate(true, samples, x, albedo, tracer, rng);
    }
    return mc::Vec3(0.0);
}

mc::Integrator makeIntegrator(Strategy strategy, int samples) {
    return [strategy, samples](const mc::Ray& ray, mc::Tracer& tracer, mc::Rng& rng) {
        return shade(strategy, samples, ray, tracer, rng);
    };
}

} // namespace lab4
