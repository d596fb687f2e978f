// Lab 7: write the functions below. Their contracts are in path_tracing.h; the handout,
// docs/labs/07_path_tracing.md, walks through them in order.
#include "path_tracing.h"

#include "bsdf.h"
#include "mc/frame.h"
#include "mc/not_implemented.h"
#include "sampling.h"     // lab 3: disc and triangle points
#include "sphere_light.h" // lab 5: the cone a sphere subtends

namespace lab7 {

bool sampleLight(const mc::Scene& scene, const LightPower& lights, const mc::SurfacePoint& x,
                 double uLight, mc::Vec2 u, LightSample& sample) {
    // TODO: pick a light by power, a point on it, and its pdf in solid angle (pmf included).
    (void)scene;
    (void)lights;
    (void)x;
    (void)uLight;
    (void)u;
    (void)sample;
    throw mc::NotImplemented("lab7::sampleLight");
}

double lightPdf(const mc::Scene& scene, const LightPower& lights, const mc::Vec3& x,
                std::uint32_t primitive, const mc::SurfacePoint& y) {
    // TODO: the density sampleLight() gives the direction from x to y, per steradian.
    (void)scene;
    (void)lights;
    (void)x;
    (void)primitive;
    (void)y;
    throw mc::NotImplemented("lab7::lightPdf");
}

double powerHeuristic(double pdfA, double pdfB) {
    // TODO: pdfA² / (pdfA² + pdfB²), without overflow.
    (void)pdfA;
    (void)pdfB;
    throw mc::NotImplemented("lab7::powerHeuristic");
}

mc::Vec3 pathTraceBsdf(const mc::Ray& cameraRay, const PathContext& context, mc::Tracer& tracer,
                       mc::Rng& rng) {
    // TODO: emission at every vertex; bounce with bsdfSample(); Russian roulette.
    (void)cameraRay;
    (void)context;
    (void)tracer;
    (void)rng;
    throw mc::NotImplemented("lab7::pathTraceBsdf");
}

mc::Vec3 pathTraceNee(const mc::Ray& cameraRay, const PathContext& context, mc::Tracer& tracer,
                      mc::Rng& rng) {
    // TODO: one sampleLight() sample at each vertex; emission on the camera ray only.
    (void)cameraRay;
    (void)context;
    (void)tracer;
    (void)rng;
    throw mc::NotImplemented("lab7::pathTraceNee");
}

mc::Vec3 pathTraceMis(const mc::Ray& cameraRay, const PathContext& context, mc::Tracer& tracer,
                      mc::Rng& rng) {
    // TODO: both, each weighted by powerHeuristic().
    (void)cameraRay;
    (void)context;
    (void)tracer;
    (void)rng;
    throw mc::NotImplemented("lab7::pathTraceMis");
}

} // namespace lab7
