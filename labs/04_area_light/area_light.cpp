// Lab 4: write directLight() below. Its contract is in area_light.h.
#include "area_light.h"

#include "mc/not_implemented.h"
#include "sampling.h" // lab 3: squareToDiscConcentric, sampleTrianglePoint, trianglePointPdf
#include "stratify.h" // lab 2: jittered2D

namespace lab4 {

mc::Vec3 directLight(const mc::SurfacePoint& x, const mc::Vec3& albedo, int lightSamples,
                     mc::Tracer& tracer, mc::Rng& rng) {
    // TODO: for each quad, disc and triangle light of tracer.scene().lights:
    //   - k = √lightSamples; points u from lab2::jittered2D(k, k, rng);
    //   - map each u to a point y on the light (area A, normal n_y);
    //   - r² = |y − x.p|², ω′ = (y − x.p)/r, cos θ = x.n·ω′, cos θ′ = −n_y·ω′;
    //   - if both cosines are positive and tracer.unoccluded(mc::spawnRayTo(...)), add
    //     Lₑ · cos θ · cos θ′ / r² · A;
    //   - that light's estimate is the sum divided by k²;
    // then multiply the lights' total by albedo / π.
    (void)x;
    (void)albedo;
    (void)lightSamples;
    (void)tracer;
    (void)rng;
    throw mc::NotImplemented("lab4::directLight");
}

} // namespace lab4
