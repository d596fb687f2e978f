#include "mc/light_reach.h"
#include "mc/render.h"
#include "mclab_catch.h"

#include <cstring>

using namespace mc;

namespace {

// A floor, two spheres and a quad light 2 units up; `lightFacesDown` false turns it to the sky.
Scene smallScene(bool lightFacesDown, int width = 48, int height = 32) {
    Scene s;
    s.camera = Camera(Vec3(0, 1.5, 5), Vec3(0, 0.5, 0), Vec3(0, 1, 0), 45.0, width, height);
    s.materials.push_back(Material{"grey", Vec3(0.6), Vec3(0.0), 1.0});
    s.add(Quad{Vec3(-5, 0, 5), Vec3(10, 0, 0), Vec3(0, 0, -10)}, 0);
    s.add(Sphere{Vec3(-0.7, 0.5, 0), 0.5}, 0);
    s.add(Sphere{Vec3(0.8, 0.4, 0.3), 0.4}, 0);
    // edge1 × edge2 is the emitting side: (1,0,0) × (0,0,1) = -y, down.
    Quad light = lightFacesDown ? Quad{Vec3(-0.5, 2, -0.5), Vec3(1, 0, 0), Vec3(0, 0, 1)}
                                : Quad{Vec3(-0.5, 2, -0.5), Vec3(0, 0, 1), Vec3(1, 0, 0)};
    s.makeLight(s.add(light, kNone), Vec3(5.0));
    s.build();
    return s;
}

// Lights the hit point from a random point of each light it may reach: one shadow ray each.
Vec3 shadowedIntegrator(const Ray& ray, Tracer& tracer, Rng& rng) {
    Hit hit;
    if (!tracer.traceCamera(ray, hit)) return Vec3(0.0);
    const Scene& scene = tracer.scene();
    if (scene.lightOf(hit.primitive)) return scene.emitted(hit.primitive, hit.surface, -ray.d);
    SurfacePoint x = hit.surface;
    if (glm::dot(x.n, ray.d) > 0.0) x.n = -x.n;
    Vec3 L(0.0);
    for (const Light& light : scene.lights) {
        if (!lightMayReach(scene, light, x.p, x.n)) continue;
        const Quad& q = scene.quads[light.shapeIndex];
        SurfacePoint y{q.pointAt(rng.uniform(), rng.uniform()), Vec3(1e-12), q.normal()};
        if (tracer.visible(x, y))
            L += light.radiance * std::fabs(glm::dot(x.n, glm::normalize(y.p - x.p)));
    }
    return L;
}

bool sameBits(const Image& a, const Image& b) {
    return a.width() == b.width() && a.height() == b.height() &&
           std::memcmp(a.data().data(), b.data().data(), a.data().size() * sizeof(float)) == 0;
}

RenderOptions quiet(int spp, int threads) {
    RenderOptions o;
    o.samplesPerPixel = spp;
    o.threads = threads;
    o.seed = 17;
    o.progress = RenderOptions::Progress::Never;
    return o;
}

} // namespace

TEST_CASE("render: each pixel is the mean of its own samples' estimates, with their variance",
          "[render]") {
    Scene s = smallScene(true, 5, 4);
    auto uniformEstimate = [](const Ray&, Tracer&, Rng& rng) {
        return Vec3(rng.uniform(), 0.0, 1.0);
    };
    const int spp = 9;
    RenderResult r = render(s, uniformEstimate, quiet(spp, 2));
    for (int y = 0; y < 4; ++y) {
        for (int x = 0; x < 5; ++x) {
            // Recompute pixel (x, y) by hand: the renderer draws the jitter (2 numbers) first.
            double sum = 0, sumSq = 0;
            for (int k = 0; k < spp; ++k) {
                Rng rng = Rng::forPixelSample(17, std::uint64_t(y * 5 + x), std::uint64_t(k));
                rng.uniform(), rng.uniform();
                double v = rng.uniform();
                sum += v, sumSq += v * v;
            }
            double mean = sum / spp, var = (sumSq - spp * mean * mean) / (spp - 1);
            CHECK(r.mean.at(x, y).x == Approx(mean).epsilon(1e-6));
            CHECK(r.variance.at(x, y).x == Approx(var).epsilon(1e-5));
            CHECK(r.mean.at(x, y).z == 1.0f);
            CHECK(r.variance.at(x, y).z == 0.0f);
        }
    }
    CHECK(r.stats.rays.total() == 0); // this estimator traced nothing
}

TEST_CASE("render: the image is bit-identical on 1, 2 and 8 threads", "[render]") {
    Scene s = smallScene(true);
    RenderResult one = render(s, shadowedIntegrator, quiet(4, 1));
    RenderResult two = render(s, shadowedIntegrator, quiet(4, 2));
    RenderResult eight = render(s, shadowedIntegrator, quiet(4, 8));
    CHECK(maxComponent(one.mean.at(24, 20)) > 0.0); // the render is not trivially black
    CHECK(sameBits(one.mean, two.mean));
    CHECK(sameBits(one.mean, eight.mean));
    CHECK(sameBits(one.variance, eight.variance));
    CHECK(one.stats.rays.cameraRays == eight.stats.rays.cameraRays);
    CHECK(one.stats.rays.shadowRays == eight.stats.rays.shadowRays);
    // Another seed, another image.
    RenderOptions other = quiet(4, 2);
    other.seed = 18;
    CHECK_FALSE(sameBits(one.mean, render(s, shadowedIntegrator, other).mean));
}

TEST_CASE("render statistics: a light facing away costs no shadow ray", "[render][stats]") {
    const int w = 48, h = 32, spp = 2;
    RenderResult facing = render(smallScene(true), shadowedIntegrator, quiet(spp, 2));
    RenderResult away = render(smallScene(false), shadowedIntegrator, quiet(spp, 2));
    CHECK(facing.stats.rays.cameraRays == std::uint64_t(w * h * spp));
    CHECK(away.stats.rays.cameraRays == std::uint64_t(w * h * spp));
    CHECK(facing.stats.rays.shadowRays > std::uint64_t(w * h)); // most pixels see the floor
    CHECK(away.stats.rays.shadowRays == 0);
    CHECK(away.stats.rays.otherRays == 0);
}

TEST_CASE("render: NaN and Inf estimates are counted, located, and kept out of the image",
          "[render]") {
    Scene s = smallScene(true, 8, 6);
    auto broken = [](const Ray& ray, Tracer&, Rng&) {
        // Poisoned in the pixels whose ray points right of centre and up.
        return ray.d.x > 0.05 && ray.d.y > 0.0 ? Vec3(std::nan(""), 1.0 / 0.0, 0.0) : Vec3(0.25);
    };
    RenderResult r = render(s, broken, quiet(3, 2));
    CHECK(r.nonFiniteSamples > 0);
    CHECK(r.firstNonFinite.x >= 4);
    CHECK(r.firstNonFinite.y >= 0);
    CHECK_FALSE(findNonFinite(r.mean).has_value());
    CHECK_FALSE(findNonFinite(r.variance).has_value());
}

TEST_CASE("render: an integrator's exception reaches the caller, from any thread count",
          "[render]") {
    Scene scene = smallScene(true, 32, 16);
    // Throws at about 1% of the samples, so the other workers are mid-render when it happens
    // (the chance that no sample throws is below e^-20).
    Integrator throwsOnce = [](const Ray& ray, Tracer& tracer, Rng& rng) {
        Hit hit;
        if (tracer.traceCamera(ray, hit) && rng.uniform() < 0.01)
            throw std::runtime_error("not implemented");
        return Vec3(0.5);
    };
    for (int threads : {1, 2, 4})
        CHECK_THROWS_WITH(render(scene, throwsOnce, quiet(8, threads)), "not implemented");
}
