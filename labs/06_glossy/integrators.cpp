#include "integrators.h"

#include "area_light.h"
#include "glossy.h"

namespace lab6 {

mc::Vec3 shade(int samples, const mc::Ray& cameraRay, mc::Tracer& tracer, mc::Rng& rng) {
    mc::Hit hit;
    if (!tracer.traceCamera(cameraRay, hit)) return mc::Vec3(0.0);
    const mc::Scene& scene = tracer.scene();
    const mc::Vec3 wo = -cameraRay.d;
    if (scene.lightOf(hit.primitive)) return scene.emitted(hit.primitive, hit.surface, wo);

    mc::SurfacePoint x = hit.surface;
    if (glm::dot(x.n, wo) < 0.0) x.n = -x.n; // shade the side the camera sees
    const mc::Material& m = scene.materialOf(hit.primitive);
    mc::Vec3 l = lab4::directLight(x, m.diffuse, samples, tracer, rng);
    if (m.isGlossy()) l += glossyReflection(x, wo, m, samples, 1, tracer, rng);
    return l;
}

mc::Integrator makeIntegrator(int samples) {
    return [samples](const mc::Ray& ray, mc::Tracer& tracer, mc::Rng& rng) {
        return shade(samples, ray, tracer, rng);
    };
}

} // namespace lab6
