#include "integrators.h"

#include "path_tracing.h"

namespace lab7 {

const char* strategyName(Strategy strategy) {
    switch (strategy) {
    case Strategy::Bsdf:
        return "bsdf";
    case Strategy::Nee:
        return "nee";
    default:
        return "mis";
    }
}

mc::Integrator makeIntegrator(Strategy strategy, const mc::Scene& scene, int maxDepth) {
    const auto lights = std::make_shared<const LightPower>(scene);
    using Estimator = mc::Vec3 (*)(const mc::Ray&, const PathContext&, mc::Tracer&, mc::Rng&);
    const Estimator estimate = strategy == Strategy::Bsdf  ? pathTraceBsdf
                               : strategy == Strategy::Nee ? pathTraceNee
                                                           : pathTraceMis;
    return [lights, estimate, maxDepth](const mc::Ray& ray, mc::Tracer& tracer, mc::Rng& rng) {
        return estimate(ray, PathContext{lights.get(), maxDepth}, tracer, rng);
    };
}

} // namespace lab7
