// Scene queries compute the ray-only parts of the triangle and sphere tests (TriangleRay,
// SphereRayDirection) once per ray and share them between all the shapes the ray is tested
// against; they use each quad's QuadTestData computed at build(); and they compute a sphere's or
// disc's uv for the nearest hit only. None of that may change a single bit: each query is
// compared here with a loop over the shapes' own public tests, which compute everything afresh
// for every shape, in each BVH layout.
#include "mc/rng.h"
#include "mc/scene.h"
#include "mclab_catch.h"

using namespace mc;

namespace {

Vec3 uniformIn(Rng& rng, const Vec3& lo, const Vec3& hi) {
    // Drawn in a fixed order (a constructor's arguments have none): the same rays with every
    // compiler. z first, as g++ evaluated the arguments.
    const double z = rng.uniform(), y = rng.uniform(), x = rng.uniform();
    return lo + Vec3(x, y, z) * (hi - lo);
}

/// Triangles and spheres packed into a cube of side `scale` centred at `center`, with a quad
/// and a disc through it, so that most rays are tested against several shapes of each kind.
Scene clusteredScene(double scale, const Vec3& center, std::uint64_t seed,
                     BvhLayout layout = BvhLayout::Automatic) {
    Rng rng(seed);
    Scene s;
    const Vec3 lo = center - Vec3(0.5 * scale), hi = center + Vec3(0.5 * scale);
    for (int i = 0; i < 40; ++i) {
        Vec3 p = uniformIn(rng, lo, hi);
        Vec3 e1 = 0.3 * scale * uniformIn(rng, Vec3(-1.0), Vec3(1.0));
        Vec3 e2 = 0.3 * scale * uniformIn(rng, Vec3(-1.0), Vec3(1.0));
        if (glm::length(glm::cross(e1, e2)) < 1e-3 * scale * scale) continue;
        s.add(Triangle{p, p + e1, p + e2}, kNone);
        s.add(Sphere{uniformIn(rng, lo, hi), scale * (0.02 + 0.1 * rng.uniform())}, kNone);
    }
    s.add(Quad{lo, Vec3(scale, 0.0, 0.0), Vec3(0.0, scale, 0.3 * scale)}, kNone);
    s.add(Disc{center, glm::normalize(Vec3(0.2, 1.0, -0.4)), 0.4 * scale}, kNone);
    s.build(layout);
    return s;
}

/// A lab-sized room of `scale`: ground, wall and light quads, two spheres, two triangles, two
/// discs and a tilted quad (11 primitives, the flat layout's range).
Scene roomScene(double scale, BvhLayout layout, BvhIsa isa) {
    Scene s;
    const Vec3 o(0.0);
    s.add(Quad{o + scale * Vec3(-5, 0, -5), scale * Vec3(0, 0, 10), scale * Vec3(10, 0, 0)}, kNone);
    s.add(Quad{o + scale * Vec3(-3, 0, -3), scale * Vec3(6, 0, 0), scale * Vec3(0, 3, 0)}, kNone);
    s.add(Quad{scale * Vec3(-0.75, 3.5, -0.75), scale * Vec3(1.5, 0, 0), scale * Vec3(0, 0, 1.5)},
          kNone);
    s.add(Sphere{scale * Vec3(-1.2, 0.6, 0.0), scale * 0.6}, kNone);
    s.add(Sphere{scale * Vec3(1.4, 0.8, -0.6), scale * 0.8}, kNone);
    s.add(Triangle{scale * Vec3(-2.5, 0, 1.5), scale * Vec3(-1.5, 0, 1.5),
                   scale * Vec3(-2.0, 1.2, 1.2)},
          kNone);
    s.add(Triangle{scale * Vec3(0.5, 0.01, -2), scale * Vec3(1.5, 0.01, -2),
                   scale * Vec3(1.0, 1.5, -2.2)},
          kNone);
    s.add(Disc{scale * Vec3(-0.5, 0.01, 2.0), Vec3(0, 1, 0), scale * 0.5}, kNone);
    s.add(Disc{scale * Vec3(0.0, 1.8, -2.9), glm::normalize(Vec3(0.1, 0.2, 1)), scale * 0.6},
          kNone);
    s.add(Quad{scale * Vec3(2.2, 0, 0.8), scale * Vec3(0, 0.2, 1), scale * Vec3(0.1, 1.2, 0)},
          kNone);
    s.add(Sphere{scale * Vec3(0.3, 0.4, 0.8), scale * 0.4}, kNone);
    s.build(layout, isa);
    return s;
}

struct Expected {
    bool found = false;
    std::uint32_t primitive = 0;
    ShapeHit hit;
    int atT = 0; ///< primitives hit at exactly that t
};

Expected loopOverShapes(const Scene& s, const Ray& ray) {
    Expected best;
    for (std::uint32_t i = 0; i < s.primitives.size(); ++i) {
        ShapeHit h;
        if (!s.intersectPrimitive(i, ray, ray.tMax, h)) continue;
        if (!best.found || h.t < best.hit.t)
            best = Expected{true, i, h, 1};
        else if (h.t == best.hit.t)
            ++best.atT;
    }
    return best;
}

bool sameBits(const Vec3& a, const Vec3& b) {
    return a.x == b.x && a.y == b.y && a.z == b.z;
}

/// Checks one ray; returns false (after reporting it) when the scene's answer differs.
bool checkRay(const Scene& s, const Ray& ray) {
    const Expected e = loopOverShapes(s, ray);
    Hit hit;
    const bool found = s.intersect(ray, hit);
    bool ok = found == e.found && s.occluded(ray) == e.found;
    if (ok && found && e.atT == 1) {
        const SurfacePoint sp = s.surfaceAt(e.primitive, ray, e.hit);
        const Vec2 uv = s.uvAt(hit);
        ok = hit.primitive == e.primitive && hit.t == e.hit.t && uv.x == e.hit.uv.x &&
             uv.y == e.hit.uv.y && sameBits(hit.surface.p, sp.p) &&
             sameBits(hit.surface.pError, sp.pError) && sameBits(hit.surface.n, sp.n);
    }
    if (!ok) {
        INFO("ray o = (" << ray.o.x << ", " << ray.o.y << ", " << ray.o.z << ") d = (" << ray.d.x
                         << ", " << ray.d.y << ", " << ray.d.z << ") tMax = " << ray.tMax);
        INFO("loop: found " << e.found << " primitive " << e.primitive << " t " << e.hit.t);
        INFO("scene: found " << found << " primitive " << hit.primitive << " t " << hit.t);
        CHECK(ok);
    }
    return ok;
}

} // namespace

TEST_CASE("Scene queries sharing per-ray shape data equal each shape's own test, bit for bit",
          "[shapes][scene]") {
    for (double scale : {1e-6, 1.0, 1e6}) {
        const Vec3 center = scale * Vec3(3.0, -2.0, 5.0);
        const Scene s = clusteredScene(scale, center, std::uint64_t(scale * 1e6) + 1);
        Rng rng(17);
        const Vec3 lo = center - Vec3(0.6 * scale), hi = center + Vec3(0.6 * scale);
        int failures = 0, hits = 0, shadowRays = 0;
        for (int r = 0; r < 3000 && failures < 3; ++r) {
            Ray ray;
            ray.o = uniformIn(rng, lo, hi);
            if (r % 4 == 3) {
                // Axis-parallel, with ±0.0 components: the shear's and the direction's
                // divisions meet zeros and infinities here.
                ray.d = Vec3(-0.0, 0.0, -0.0);
                ray.d[int(rng.uniformInt(3))] = rng.uniform() < 0.5 ? 2.0 : -0.5;
            } else {
                ray.d = uniformIn(rng, Vec3(-1.0), Vec3(1.0)) * (r % 2 ? 1e-3 : 1e3);
            }
            ray.tMax = r % 3 == 0 ? scale * rng.uniform() : kInfinity;
            if (!checkRay(s, ray)) ++failures;
            // A shadow segment between two surface points, as a renderer's light test makes
            // it: it starts on one shape and stops just short of another.
            Hit first, second;
            Ray back{uniformIn(rng, lo, hi), uniformIn(rng, Vec3(-1.0), Vec3(1.0)), kInfinity};
            if (s.intersect(ray, first) && s.intersect(back, second)) {
                ++hits;
                const Ray shadow =
                    spawnRayBetween(first.surface.p, first.surface.pError, first.surface.n,
                                    second.surface.p, second.surface.pError, second.surface.n);
                if (isTraceable(shadow)) {
                    ++shadowRays;
                    if (!checkRay(s, shadow)) ++failures;
                }
            }
        }
        INFO("scale " << scale);
        CHECK(failures == 0);
        CHECK(hits > 300); // the rays did meet the shapes
        CHECK(shadowRays > 300);
    }
}

TEST_CASE("Scene queries equal each shape's own test in every BVH layout, bit for bit",
          "[shapes][scene]") {
    std::vector<std::pair<BvhLayout, BvhIsa>> configs = {{BvhLayout::DirectLoop, BvhIsa::Sse2},
                                                         {BvhLayout::Flat, BvhIsa::Sse2},
                                                         {BvhLayout::Tree, BvhIsa::Sse2}};
    if (Bvh::avx2Supported()) {
        configs.push_back({BvhLayout::Flat, BvhIsa::Avx2});
        configs.push_back({BvhLayout::Tree, BvhIsa::Avx2});
    }
    for (const auto& [layout, isa] : configs) {
        for (double scale : {1e-6, 1.0, 1e6}) {
            const Scene s = roomScene(scale, layout, isa);
            REQUIRE(s.bvh().layout() == layout);
            REQUIRE(s.bvh().isa() == isa);
            Rng rng(23);
            const Vec3 lo = scale * Vec3(-5.0, -0.5, -5.0), hi = scale * Vec3(5.0, 4.0, 5.0);
            int failures = 0, hits = 0, shadowRays = 0;
            for (int r = 0; r < 3000 && failures < 3; ++r) {
                Ray ray{uniformIn(rng, lo, hi), uniformIn(rng, Vec3(-1.0), Vec3(1.0)), kInfinity};
                if (r % 5 == 4) { // axis-parallel, with ±0.0 components
                    ray.d = Vec3(-0.0, 0.0, -0.0);
                    ray.d[int(rng.uniformInt(3))] = rng.uniform() < 0.5 ? 1.0 : -1.0;
                }
                if (!checkRay(s, ray)) ++failures;
                // From the hit toward a point on the light quad, as a light sample's shadow ray.
                Hit first;
                if (!s.intersect(ray, first)) continue;
                ++hits;
                const Quad& light = s.quads[2];
                const Vec3 target = light.pointAt(rng.uniform(), rng.uniform());
                const Ray shadow =
                    spawnRayBetween(first.surface.p, first.surface.pError, first.surface.n, target,
                                    Vec3(1e-15 * scale), light.normal());
                if (!isTraceable(shadow)) continue;
                ++shadowRays;
                if (!checkRay(s, shadow)) ++failures;
            }
            INFO("layout " << bvhLayoutName(layout) << ", " << bvhIsaName(isa) << ", scale "
                           << scale);
            CHECK(failures == 0);
            CHECK(hits > 1000);
            CHECK(shadowRays > 1000);
        }
    }
}
