#include "integrators.h"

#include "sphere_light.h"

namespace lab5 {

const char* strategyName(Strategy strategy) {
    switch (strategy) {
    case Strategy::Naive:
        return "naive hemisphere";
    case Strategy::Area:
        return "sphere area";
    case Strategy::Cone:
        return "cone (explicit)";
    }
    return "?";
}

const char* strategyTag(Strategy strategy) {
    switch (strategy) {
    case Strategy::Naive:
        return "naive";
    case Strategy::Area:
        return "area";
    case Strategy::Cone:
        return "cone";
    }
    return "?";
}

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
    case Strategy::Naive:
        return sphereLightNaive(x, albedo, samples, tracer, rng);
    case Strategy::Area:
        return sphereLightArea(x, albedo, samples, tracer, rng);
    case Strategy::Cone:
        return sphereLightCone(x, albedo, samples, tracer, rng);
    }
    return mc::Vec3(0.0);
}

mc::Integrator makeIntegrator(Strategy strategy, int samples) {
    return [strategy, samples](const mc::Ray& ray, mc::Tracer& tracer, mc::Rng& rng) {
        return shade(strategy, samples, ray, tracer, rng);
    };
}

} // namespace lab5
