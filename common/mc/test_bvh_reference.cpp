// Every fast BVH walk against the reference walk (bvh_reference.h): closest hit and any-hit of
// each layout and instruction set must give the reference's answers on random rays over random
// scenes of 1, 5 to 9 (the Flat layout, which every lab scene gets) and thousands of items,
// at scales 1e-6 to 1e6: axis-aligned rays, rays from a surface, grazing rays, degenerate boxes.
#include "mc/bvh_reference.h"
#include "mc/rng.h"
#include "mc/scene.h"
#include "mclab_catch.h"

#include <cmath>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

using namespace mc;

namespace {

Vec3 uniformIn(Rng& rng, const Vec3& lo, const Vec3& hi) {
    return lo + Vec3(rng.uniform(), rng.uniform(), rng.uniform()) * (hi - lo);
}

Vec3 randomDirection(Rng& rng) {
    for (;;) {
        const Vec3 v = uniformIn(rng, Vec3(-1.0), Vec3(1.0));
        const double len2 = glm::dot(v, v);
        if (len2 > 1e-4 && len2 <= 1.0) return v / std::sqrt(len2);
    }
}

/// A direction along a random axis, either way, its other components +0 or -0.
Vec3 axisDirection(Rng& rng) {
    Vec3 d(rng.uniform() < 0.5 ? 0.0 : -0.0, rng.uniform() < 0.5 ? 0.0 : -0.0,
           rng.uniform() < 0.5 ? 0.0 : -0.0);
    d[int(rng.uniformInt(3))] = rng.uniform() < 0.5 ? 1.0 : -1.0;
    return d;
}

/// What a walk answers for one ray: closest hit (t, item) and any-hit.
struct Answer {
    double t = kInfinity;
    std::uint32_t item = 0;
    bool blocked = false;
};

/// Why `walk` disagrees with `reference` on one ray, or "" when it agrees: the same closest
/// distance bit for bit (tMax when nothing is hit), an item whose own test gives exactly that
/// distance (`itemT`: the item's test with the ray's full limit; on a tie any tied item is
/// right), and the same any-hit answer.
std::string disagreement(const Answer& reference, const Answer& walk, double tMax,
                         const std::function<double(std::uint32_t)>& itemT) {
    std::ostringstream why;
    why.precision(17);
    if (walk.t != reference.t)
        why << "closest hit t " << walk.t << ", reference " << reference.t << "; ";
    else if (walk.t < tMax && itemT(walk.item) != walk.t)
        why << "item " << walk.item << " is not hit at t " << walk.t << " (its t "
            << itemT(walk.item) << ", reference item " << reference.item << "); ";
    if (walk.blocked != reference.blocked)
        why << "any-hit " << walk.blocked << ", reference " << reference.blocked;
    return why.str();
}

/// The items and their ray tests: a scene's primitives, or plain boxes.
struct Items {
    std::vector<Bounds3> bounds;
    /// The item's hit distance in (0, limit), or limit.
    std::function<double(std::uint32_t, const Ray&, double)> hitT;
};

Items sceneItems(const Scene& scene) {
    Items items;
    for (std::uint32_t i = 0; i < scene.primitives.size(); ++i)
        items.bounds.push_back(scene.primitiveBounds(i));
    items.hitT = [&scene](std::uint32_t i, const Ray& ray, double limit) {
        ShapeHit h;
        return scene.intersectPrimitive(i, ray, limit, h) ? h.t : limit;
    };
    return items;
}

/// A box as an item: hit where the ray enters it (or leaves it, from inside), by the exact
/// slab test; a zero-extent box only by a ray through it. Axes along which d is ±0 only
/// require the origin within the slab, boundary included.
double boxHitT(const Bounds3& b, const Ray& ray, double limit) {
    double t0 = -kInfinity, t1 = kInfinity;
    for (int a = 0; a < 3; ++a) {
        if (ray.d[a] == 0.0) {
            if (ray.o[a] < b.lo[a] || ray.o[a] > b.hi[a]) return limit;
            continue;
        }
        double tNear = (b.lo[a] - ray.o[a]) / ray.d[a], tFar = (b.hi[a] - ray.o[a]) / ray.d[a];
        if (tNear > tFar) std::swap(tNear, tFar);
        t0 = std::max(t0, tNear);
        t1 = std::min(t1, tFar);
    }
    const double t = t0 > 0.0 ? t0 : t1;
    return t0 <= t1 && t > 0.0 && t < limit ? t : limit;
}

/// A walk under test: its answer for `ray` over `bvh`, built over `items`.
using Walk = std::function<Answer(const Bvh&, const Items&, const Ray&)>;

Answer fastWalk(const Bvh& bvh, const Items& items, const Ray& ray) {
    Answer a;
    a.t = bvh.closestHit(
        ray, ray.tMax, [&](std::uint32_t i, double limit) { return items.hitT(i, ray, limit); },
        a.item);
    a.blocked =
        bvh.anyHit(ray, [&](std::uint32_t i) { return items.hitT(i, ray, ray.tMax) < ray.tMax; });
    return a;
}

Answer referenceWalk(const Bvh& bvh, const Items& items, const Ray& ray) {
    Answer a;
    a.t = closestHitReference(
        bvh, ray, ray.tMax,
        [&](std::uint32_t i, double limit) { return items.hitT(i, ray, limit); }, a.item);
    a.blocked = anyHitReference(
        bvh, ray, [&](std::uint32_t i) { return items.hitT(i, ray, ray.tMax) < ray.tMax; });
    return a;
}

/// A loop over all items, in item order: the reference walk's own reference.
Answer loopOverItems(const Bvh&, const Items& items, const Ray& ray) {
    Answer a;
    a.t = ray.tMax;
    for (std::uint32_t i = 0; i < items.bounds.size(); ++i) {
        const double t = items.hitT(i, ray, a.t);
        if (t < a.t) a.t = t, a.item = i;
        a.blocked = a.blocked || items.hitT(i, ray, ray.tMax) < ray.tMax;
    }
    return a;
}

/// How many of `rays` `walk` answers otherwise than the reference walk over the same BVH (the
/// first few reasons go to `report`).
int disagreements(const Bvh& bvh, const Items& items, const std::vector<Ray>& rays,
                  const Walk& walk, std::string& report) {
    int count = 0;
    for (const Ray& ray : rays) {
        const std::string why =
            disagreement(referenceWalk(bvh, items, ray), walk(bvh, items, ray), ray.tMax,
                         [&](std::uint32_t i) { return items.hitT(i, ray, ray.tMax); });
        if (why.empty()) continue;
        if (++count <= 3) {
            std::ostringstream line;
            line.precision(17);
            line << "o (" << ray.o.x << ", " << ray.o.y << ", " << ray.o.z << ") d (" << ray.d.x
                 << ", " << ray.d.y << ", " << ray.d.z << ") tMax " << ray.tMax << ": " << why
                 << "\n";
            report += line.str();
        }
    }
    return count;
}

/// n random shapes of all four kinds in [-10, 10]^3 · scale, some axis-aligned (flat boxes),
/// a few exact copies of another (ties).
Scene randomScene(std::uint32_t n, double scale, std::uint64_t seed) {
    Rng rng(seed);
    Scene scene;
    const double size = 20.0 * scale / std::cbrt(double(n));
    for (std::uint32_t i = 0; i < n; ++i) {
        if (i > 0 && rng.uniform() < 0.05) { // a copy of an earlier shape
            const Primitive& p = scene.primitives[rng.uniformInt(i)];
            if (p.kind == ShapeKind::Sphere) scene.add(scene.spheres[p.index], kNone);
            if (p.kind == ShapeKind::Triangle) scene.add(scene.triangles[p.index], kNone);
            if (p.kind == ShapeKind::Quad) scene.add(scene.quads[p.index], kNone);
            if (p.kind == ShapeKind::Disc) scene.add(scene.discs[p.index], kNone);
            continue;
        }
        const Vec3 p = uniformIn(rng, Vec3(-10.0 * scale), Vec3(10.0 * scale));
        const bool axisAligned = rng.uniform() < 0.4;
        auto edge = [&] {
            return (axisAligned ? axisDirection(rng) : randomDirection(rng)) * size *
                   (0.2 + rng.uniform());
        };
        Vec3 e1 = edge(), e2 = edge();
        if (glm::length(glm::cross(e1, e2)) < 1e-3 * glm::length(e1) * glm::length(e2))
            e2 = glm::length(e2) *
                 glm::normalize(
                     glm::cross(e1, axisAligned ? axisDirection(rng) : randomDirection(rng)));
        if (!(glm::length(e2) > 0.0)) e2 = Vec3(-e1.y, e1.x, e1.z) + Vec3(0.0, 0.0, size);
        const double r = size * (0.05 + 0.5 * rng.uniform());
        switch (rng.uniformInt(4)) {
        case 0:
            scene.add(Sphere{p, r}, kNone);
            break;
        case 1:
            scene.add(Triangle{p, p + e1, p + e2}, kNone);
            break;
        case 2:
            scene.add(Quad{p, e1, e2}, kNone);
            break;
        default:
            scene.add(Disc{p, axisAligned ? axisDirection(rng) : randomDirection(rng), r}, kNone);
            break;
        }
    }
    scene.build();
    return scene;
}

/// Random rays over a scene of `items`: from inside and from outside the scene's box; along an
/// axis, from a box's corner or face (on the slab planes exactly); from a hit point on a
/// surface, with and without the offset off it; grazing a sphere or in a shape's plane; as
/// segments between two surface points. Untraceable ones are left out.
std::vector<Ray> randomRays(const Scene& scene, const Items& items, int count, Rng& rng) {
    Bounds3 box;
    for (const Bounds3& b : items.bounds)
        box.extend(b);
    const double radius = 0.5 * glm::length(box.diagonal());
    const Vec3 c = box.centroid();
    auto someBox = [&]() -> const Bounds3& {
        return items.bounds[rng.uniformInt(std::uint32_t(items.bounds.size()))];
    };
    // A surface point: where a ray from outside towards a random box hits the scene.
    auto surfacePoint = [&](SurfacePoint& sp) {
        const Ray probe{c + 3.0 * radius * randomDirection(rng),
                        uniformIn(rng, someBox().lo, someBox().hi), kInfinity};
        Hit hit;
        const Ray aimed{probe.o, probe.d - probe.o, kInfinity};
        if (scene.primitives.empty() || !scene.intersect(aimed, hit)) return false;
        sp = hit.surface;
        return true;
    };
    std::vector<Ray> rays;
    while (int(rays.size()) < count) {
        Ray ray{uniformIn(rng, box.lo, box.hi), randomDirection(rng), kInfinity};
        SurfacePoint sp, sp2;
        switch (rng.uniformInt(8)) {
        case 0: // from outside, towards the scene
            ray.o = c + 3.0 * radius * randomDirection(rng);
            ray.d = uniformIn(rng, box.lo, box.hi) - ray.o;
            break;
        case 1: // along an axis, from inside
            ray.d = axisDirection(rng);
            break;
        case 2: { // along an axis from a box's corner or a face: on its slab planes
            const Bounds3& b = someBox();
            ray.o = uniformIn(rng, b.lo, b.hi);
            for (int a = 0; a < 3; ++a)
                if (rng.uniform() < 0.6) ray.o[a] = rng.uniform() < 0.5 ? b.lo[a] : b.hi[a];
            ray.d = rng.uniform() < 0.7 ? axisDirection(rng) : randomDirection(rng);
            break;
        }
        case 3: // from a surface point, offset off the surface or exactly on it
            if (!surfacePoint(sp)) continue;
            ray = rng.uniform() < 0.5 ? spawnRay(sp.p, sp.pError, sp.n, randomDirection(rng))
                                      : Ray{sp.p, randomDirection(rng), kInfinity};
            break;
        case 4: // a shadow segment between two surface points
            if (!surfacePoint(sp) || !surfacePoint(sp2)) continue;
            ray = spawnRayBetween(sp.p, sp.pError, sp.n, sp2.p, sp2.pError, sp2.n);
            break;
        case 5: { // tangent to a sphere
            if (scene.spheres.empty()) continue;
            const Sphere& s = scene.spheres[rng.uniformInt(std::uint32_t(scene.spheres.size()))];
            const Vec3 n = randomDirection(rng);
            const Vec3 t = glm::normalize(glm::cross(n, randomDirection(rng)));
            ray = Ray{s.center + s.radius * n - 2.0 * s.radius * t, t, kInfinity};
            break;
        }
        case 6: // in the plane of a surface point: grazing its shape if it is flat
            if (!surfacePoint(sp)) continue;
            ray.o = sp.p;
            ray.d = glm::cross(sp.n, randomDirection(rng));
            ray.o -= 2.0 * radius * ray.d;
            break;
        default: // from inside, a segment of random length
            ray.tMax = rng.uniform() * 2.0 * radius / glm::length(ray.d);
            break;
        }
        if (rng.uniform() < 0.25 && ray.tMax == kInfinity) ray.tMax = rng.uniform() * 4.0;
        if (isTraceable(ray)) rays.push_back(ray);
    }
    return rays;
}

/// The layouts and instruction sets a BVH over n items is built in.
std::vector<std::pair<BvhLayout, BvhIsa>> configsFor(std::size_t n) {
    std::vector<BvhIsa> isas{BvhIsa::Sse2};
    if (Bvh::avx2Supported()) isas.push_back(BvhIsa::Avx2);
    std::vector<std::pair<BvhLayout, BvhIsa>> configs;
    for (BvhIsa isa : isas) {
        if (n <= Bvh::kFlatCapacity) configs.push_back({BvhLayout::Flat, isa});
        configs.push_back({BvhLayout::Tree, isa});
    }
    if (n <= Bvh::kFlatCapacity) configs.push_back({BvhLayout::DirectLoop, BvhIsa::Sse2});
    return configs;
}

/// Checks every configuration's fast walks, and the reference walk itself (against a loop
/// over all items), on `rays`.
void checkAllWalks(const Items& items, const std::vector<Ray>& rays) {
    // Some of the rays must hit and some miss (2% each at least), or agreement says little.
    Bvh plain;
    plain.build(items.bounds, BvhLayout::DirectLoop);
    std::size_t hits = 0, blocked = 0;
    for (const Ray& ray : rays) {
        const Answer a = referenceWalk(plain, items, ray);
        hits += a.t < ray.tMax;
        blocked += a.blocked;
    }
    INFO(hits << " and " << blocked << " of " << rays.size() << " rays hit and are blocked");
    CHECK(hits >= rays.size() / 50);
    CHECK(hits <= rays.size() - rays.size() / 50);
    CHECK(blocked >= rays.size() / 50);
    for (const auto& [layout, isa] : configsFor(items.bounds.size())) {
        Bvh bvh;
        bvh.build(items.bounds, layout, isa);
        INFO(bvhLayoutName(layout) << ", " << bvhIsaName(isa) << ", " << rays.size() << " rays");
        std::string report;
        CHECK(disagreements(bvh, items, rays, fastWalk, report) == 0);
        CHECK(disagreements(bvh, items, rays, loopOverItems, report) == 0);
        INFO(report);
        CHECK(report.empty());
    }
}

/// The items under binary node `node` of `bvh`'s tree.
std::vector<std::uint32_t> itemsUnder(const Bvh& bvh, std::uint32_t node) {
    const std::vector<BvhNode>& nodes = bvh_detail::Internals::nodes(bvh);
    if (nodes[node].count != 0)
        return {bvh.items().begin() + nodes[node].offset,
                bvh.items().begin() + nodes[node].offset + nodes[node].count};
    std::vector<std::uint32_t> first = itemsUnder(bvh, node + 1);
    const std::vector<std::uint32_t> second = itemsUnder(bvh, nodes[node].offset);
    first.insert(first.end(), second.begin(), second.end());
    return first;
}

} // namespace

TEST_CASE("Every BVH walk agrees with the reference walk on random scenes", "[bvh]") {
    for (double scale : {1e-6, 1.0, 1e6}) {
        for (std::uint32_t n : {1u, 5u, 6u, 7u, 8u, 9u, 3000u}) {
            DYNAMIC_SECTION(n << " shapes at scale " << scale) {
                const Scene scene =
                    randomScene(n, scale, 100 * n + std::uint64_t(std::log10(scale) + 7));
                if (n >= 5 && n <= 9) CHECK(scene.bvh().layout() == BvhLayout::Flat);
                const Items items = sceneItems(scene);
                Rng rng(n + 17);
                checkAllWalks(items, randomRays(scene, items, n > 100 ? 1500 : 3000, rng));
            }
        }
    }
}

TEST_CASE("Every BVH walk agrees with the reference walk on degenerate boxes", "[bvh]") {
    // Boxes on an integer lattice: points, segments and flat boxes (zero extent along one to
    // three axes) among unit cubes, hit by rays along the lattice lines, which pass through
    // points and run inside flat boxes exactly.
    for (std::uint32_t n : {1u, 7u, 2000u}) {
        DYNAMIC_SECTION(n << " boxes") {
            Rng rng(n);
            const double side = std::ceil(std::cbrt(double(n)));
            auto latticePoint = [&] {
                return Vec3(std::floor(rng.uniform() * side), std::floor(rng.uniform() * side),
                            std::floor(rng.uniform() * side));
            };
            Items items;
            for (std::uint32_t i = 0; i < n; ++i) {
                const Vec3 lo = latticePoint();
                Vec3 hi = lo;
                for (int a = 0; a < 3; ++a)
                    if (rng.uniform() < 0.4) hi[a] += 1.0;
                items.bounds.emplace_back(lo, hi);
            }
            items.hitT = [&items](std::uint32_t i, const Ray& ray, double limit) {
                return boxHitT(items.bounds[i], ray, limit);
            };
            std::vector<Ray> rays;
            for (int r = 0; r < 4000; ++r) {
                // From outside along a lattice line, towards the lattice (mostly).
                Ray ray{latticePoint() + Vec3(rng.uniform() < 0.3 ? 0.5 : 0.0), axisDirection(rng),
                        kInfinity};
                const int axis = int(rng.uniformInt(3));
                const bool below = rng.uniform() < 0.5;
                ray.o[axis] = below ? -3.0 : side + 3.0;
                if (rng.uniform() < 0.8) {
                    ray.d = Vec3(rng.uniform() < 0.5 ? 0.0 : -0.0);
                    ray.d[axis] = below ? 1.0 : -1.0;
                }
                if (rng.uniform() < 0.3) ray.d += 1e-3 * randomDirection(rng); // nearly along
                if (rng.uniform() < 0.3) ray.tMax = 1.0 + rng.uniformInt(std::uint32_t(side) + 4);
                rays.push_back(ray);
            }
            checkAllWalks(items, rays);
        }
    }
}

TEST_CASE("The comparison with the reference walk fails a wrong answer", "[bvh]") {
    const auto itemT = [](std::uint32_t item) { return item == 3 || item == 4 ? 2.0 : 7.0; };
    const Answer reference{2.0, 3, true};
    CHECK(disagreement(reference, reference, kInfinity, itemT).empty());
    CHECK(disagreement(reference, {2.0, 4, true}, kInfinity, itemT).empty()); // a tied item
    CHECK_FALSE(disagreement(reference, {7.0, 5, true}, kInfinity, itemT).empty());
    CHECK_FALSE(disagreement(reference, {2.0, 5, true}, kInfinity, itemT).empty());
    CHECK_FALSE(disagreement(reference, {2.0, 3, false}, kInfinity, itemT).empty());
    CHECK_FALSE(disagreement({kInfinity, 0, false}, {2.0, 3, true}, kInfinity, itemT).empty());

    // A walk that skips the root's second child: found out on random rays.
    const Scene scene = randomScene(500, 1.0, 3);
    const Items items = sceneItems(scene);
    Rng rng(4);
    const std::vector<Ray> rays = randomRays(scene, items, 500, rng);
    Bvh bvh;
    bvh.build(items.bounds, BvhLayout::Tree);
    std::vector<bool> skipped(items.bounds.size(), false);
    for (std::uint32_t item : itemsUnder(bvh, bvh_detail::Internals::nodes(bvh)[0].offset))
        skipped[item] = true;
    const Walk skipsChild = [&](const Bvh& b, const Items& all, const Ray& ray) {
        Items some = all;
        some.hitT = [&](std::uint32_t i, const Ray& r, double limit) {
            return skipped[i] ? limit : all.hitT(i, r, limit);
        };
        return fastWalk(b, some, ray);
    };
    std::string report;
    CHECK(disagreements(bvh, items, rays, fastWalk, report) == 0);
    CHECK(disagreements(bvh, items, rays, skipsChild, report) > 50);
}

TEST_CASE("A copied BVH answers as its original did, after the original is rebuilt", "[bvh]") {
    // bvh.h: a copy is deep and independent (Scene holds its Bvh by value and is copied).
    const Scene scene = randomScene(100, 1.0, 5); // few enough for every layout
    const Items items = sceneItems(scene);
    Rng rng(6);
    const std::vector<Ray> rays = randomRays(scene, items, 500, rng);
    for (const auto& [layout, isa] : configsFor(items.bounds.size())) {
        INFO(bvhLayoutName(layout) << ", " << bvhIsaName(isa));
        Bvh original;
        original.build(items.bounds, layout, isa);
        std::vector<Answer> before;
        for (const Ray& ray : rays)
            before.push_back(fastWalk(original, items, ray));
        Bvh copy(original), assigned;
        assigned = original;
        original.build({}); // frees the arrays the copies must not share
        Bvh moved(std::move(assigned));
        int differences = 0;
        for (std::size_t r = 0; r < rays.size(); ++r)
            for (const Bvh* bvh : {&copy, &moved}) {
                const Answer a = fastWalk(*bvh, items, rays[r]);
                differences += a.t != before[r].t || a.item != before[r].item ||
                               a.blocked != before[r].blocked;
            }
        CHECK(differences == 0);
        CHECK(copy.layout() == layout);
        CHECK(copy.memoryBytes() == moved.memoryBytes());
        CHECK(original.itemCount() == 0);
    }
}
