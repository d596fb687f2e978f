// Lab 5: write the functions below. Their contracts are in sphere_light.h.
#include "sphere_light.h"

#include "mc/frame.h"
#include "mc/hemisphere.h"
#include "mc/not_implemented.h"

#include <cmath>

namespace lab5 {

mc::Vec3 sphereLightNaive(const mc::SurfacePoint& x, const mc::Vec3& albedo, int samples,
                          mc::Tracer& tracer, mc::Rng& rng) {
    // TODO: for each sphere light of tracer.scene().lights (skip the others):
    //   - `samples` directions mc::squareToUniformHemisphere(u) in mc::Frame(x.n), pdf 1/(2π);
    //   - trace each; if the closest hit is this light (hit.primitive == light.primitive), add
    //     tracer.scene().emitted(hit.primitive, hit.surface, −ω) · cos θ / pdf;
    //   - that light's estimate is the sum divided by `samples`;
    // then multiply the lights' total by albedo / π.
    (void)x;
    (void)albedo;
    (void)samples;
    (void)tracer;
    (void)rng;
    throw mc::NotImplemented("lab5::sphereLightNaive");
}

mc::Vec3 sphereLightArea(const mc::SurfacePoint& x, const mc::Vec3& albedo, int samples,
                         mc::Tracer& tracer, mc::Rng& rng) {
    // TODO: for each sphere light (centre c, radius R = scene.spheres[light.shapeIndex]):
    //   - points y = c + R·n_y with n_y uniform on the unit sphere (z = 1 − 2u.x, φ = 2π u.y);
    //   - cos θ = x.n·(y − x)/r, cos θ′ = n_y·(x − y)/r; skip the sample unless both are > 0;
    //   - if tracer.unoccluded(mc::spawnRayTo(x.p, x.pError, x.n, y)), add
    //     Lₑ · cos θ · cos θ′ / r² · 4πR²; divide the sum by `samples`.
    (void)x;
    (void)albedo;
    (void)samples;
    (void)tracer;
    (void)rng;
    throw mc::NotImplemented("lab5::sphereLightArea");
}

mc::Vec3 sphereLightCone(const mc::SurfacePoint& x, const mc::Vec3& albedo, int samples,
                         mc::Tracer& tracer, mc::Rng& rng) {
    // TODO: for each sphere light, d = |c − x.p|; if d ≤ R, use sphereLightArea's sampling.
    // Otherwise cos θmax = coneCosThetaMax(R, d), directions squareToCone(u, cos θmax) in
    // mc::Frame((c − x.p)/d); for each with cos θ = x.n·ω > 0, trace it and, when it reaches
    // this light, add Lₑ · cos θ / conePdf(cos θmax).
    (void)x;
    (void)albedo;
    (void)samples;
    (void)tracer;
    (void)rng;
    throw mc::NotImplemented("lab5::sphereLightCone");
}

mc::Vec3 squareToCone(mc::Vec2 u, double cosThetaMax) {
    (void)u;
    (void)cosThetaMax;
    throw mc::NotImplemented("lab5::squareToCone");
}

double conePdf(double cosThetaMax) {
    (void)cosThetaMax;
    throw mc::NotImplemented("lab5::conePdf");
}

double coneCosThetaMax(double radius, double distance) {
    // Careful: √(1 − (R/d)²) loses 1 − cos θmax to cancellation when R/d is small.
    (void)radius;
    (void)distance;
    throw mc::NotImplemented("lab5::coneCosThetaMax");
}

} // namespace lab5
