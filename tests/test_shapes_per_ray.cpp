// Scene queries compute the ray-only parts of the triangle and sphere tests (TriangleRay,
// SphereRayDirection) once per ray and share them between all the shapes the ray is tested
// against. That must not change a single bit: each query is compared here with a loop over
// the shapes' own public tests, which compute those parts afresh for every shape.
#include "mc/rng.h"
#include "mc/scene.h"

#include <catch2/catch.hpp>

using namespace mc;

namespace {

Vec3 uniformIn(Rng& rng, const Vec3& lo, const Vec3& hi) {
    return lo + Vec3(rng.uniform(), rng.uniform(), rng.uniform()) * (hi - lo);
}

/// Triangles and spheres packed into a cube of side `scale` centred at `center`, with a quad
/// and a disc through it, so that most rays are tested against several shapes of each kind.
Scene clusteredScene(double scale, const Vec3& center, std::uint64_t seed) {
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
    s.build();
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
        ok = hit.primitive == e.primitive && hit.t == e.hit.t && hit.uv.x == e.hit.uv.x &&
             hit.uv.y == e.hit.uv.y && sameBits(hit.surface.p, sp.p) &&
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
