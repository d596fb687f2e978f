// The BVH against brute force: every query must give exactly what a loop over all primitives
// gives, on random, degenerate and tiny scenes, for rays from inside and outside the scene.
#include "mc/bvh_detail.h"
#include "mc/rng.h"
#include "mc/scene.h"
#include "mc/scene_file.h"
#include "mclab_catch.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

using namespace mc;

namespace {

Vec3 uniformIn(Rng& rng, const Vec3& lo, const Vec3& hi) {
    return lo + Vec3(rng.uniform(), rng.uniform(), rng.uniform()) * (hi - lo);
}

Vec3 randomDirection(Rng& rng) {
    for (;;) {
        Vec3 v = uniformIn(rng, Vec3(-1.0), Vec3(1.0));
        double len2 = glm::dot(v, v);
        if (len2 > 1e-4 && len2 <= 1.0) return v / std::sqrt(len2);
    }
}

enum class Layout { Volume, Plane };

/// n random primitives of all four kinds in [-10, 10]^3 (or on the plane z = 0), sized so that
/// they overlap a little whatever n is.
Scene randomScene(std::uint32_t n, std::uint64_t seed, Layout layout = Layout::Volume) {
    Rng rng(seed);
    Scene scene;
    const double size = 20.0 / std::cbrt(double(std::max<std::uint32_t>(n, 1)));
    const Vec3 lo(-10.0), hi(10.0);
    auto point = [&] {
        Vec3 p = uniformIn(rng, lo, hi);
        if (layout == Layout::Plane) p.z = 0.0;
        return p;
    };
    auto edge = [&] {
        Vec3 e = randomDirection(rng) * size * (0.1 + rng.uniform());
        if (layout == Layout::Plane) e.z = 0.0;
        return e;
    };
    for (std::uint32_t i = 0; i < n; ++i) {
        // Spheres are not flat, so a plane scene gets triangles, quads and discs only.
        std::uint32_t kind = layout == Layout::Plane ? 1 + rng.uniformInt(3) : rng.uniformInt(4);
        Vec3 p = point();
        double r = size * (0.05 + 0.5 * rng.uniform());
        if (kind == 0) {
            scene.add(Sphere{p, r}, kNone);
        } else if (kind == 1) {
            Vec3 e1 = edge(), e2 = edge();
            if (glm::length(glm::cross(e1, e2)) < 1e-6 * size * size) e2 = Vec3(-e1.y, e1.x, 0.0);
            scene.add(Triangle{p, p + e1, p + e2}, kNone);
        } else if (kind == 2) {
            Vec3 e1 = edge(), e2 = edge();
            if (glm::length(glm::cross(e1, e2)) < 1e-6 * size * size) e2 = Vec3(-e1.y, e1.x, 0.0);
            scene.add(Quad{p, e1, e2}, kNone);
        } else {
            Vec3 normal = layout == Layout::Plane ? Vec3(0, 0, rng.uniform() < 0.5 ? 1 : -1)
                                                  : randomDirection(rng);
            scene.add(Disc{p, normal, r}, kNone);
        }
    }
    scene.build();
    return scene;
}

/// The scene's box, or the unit box for an empty scene.
Bounds3 sceneBounds(const Scene& scene) {
    Bounds3 b;
    for (std::uint32_t i = 0; i < scene.primitives.size(); ++i)
        b.extend(scene.primitiveBounds(i));
    return b.isEmpty() ? Bounds3(Vec3(-1.0), Vec3(1.0)) : b;
}

/// A random ray: from inside the scene's box in a random direction, from outside aimed at a
/// point inside, axis-parallel (1/d infinite, including -0.0 components), or grazing the plane
/// z = 0; with an infinite or a random finite tMax.
Ray randomRay(Rng& rng, const Bounds3& box) {
    Vec3 c = box.centroid();
    double radius = 0.5 * glm::length(box.diagonal()) + 1e-3;
    Ray ray;
    switch (rng.uniformInt(5)) {
    case 0:
    case 1: // from inside
        ray.o = uniformIn(rng, box.lo, box.hi);
        ray.d = randomDirection(rng);
        break;
    case 2: // from outside, towards the scene
        ray.o = c + 3.0 * radius * randomDirection(rng);
        ray.d = glm::normalize(uniformIn(rng, box.lo, box.hi) - ray.o);
        break;
    case 3: { // axis-parallel, from inside
        ray.o = uniformIn(rng, box.lo, box.hi);
        int axis = int(rng.uniformInt(3));
        ray.d = Vec3(-0.0, 0.0, -0.0);
        ray.d[axis] = rng.uniform() < 0.5 ? 1.0 : -1.0;
        break;
    }
    default: // in the plane z = 0 (grazing a plane scene), from inside or outside
        ray.o = uniformIn(rng, box.lo - Vec3(radius), box.hi + Vec3(radius));
        ray.o.z = 0.0;
        ray.d = randomDirection(rng);
        ray.d.z = 0.0;
        if (glm::length(ray.d) < 1e-3) ray.d = Vec3(1.0, 0.0, 0.0);
        break;
    }
    ray.tMax = rng.uniform() < 0.5 ? kInfinity : rng.uniform() * 2.0 * radius;
    return ray;
}

struct BruteForce {
    bool found = false;
    double t = kInfinity;
    std::uint32_t primitive = 0;
    int primitivesAtT = 0; ///< how many primitives are hit at exactly t (ties: identical shapes)
};

BruteForce bruteForce(const Scene& scene, const Ray& ray) {
    BruteForce best;
    for (std::uint32_t i = 0; i < scene.primitives.size(); ++i) {
        ShapeHit h;
        if (!scene.intersectPrimitive(i, ray, ray.tMax, h)) continue;
        if (h.t < best.t)
            best = BruteForce{true, h.t, i, 1};
        else if (h.t == best.t)
            ++best.primitivesAtT;
    }
    return best;
}

/// The layout Bvh::build picks for n items.
BvhLayout automaticLayout(std::size_t n) {
    if (n <= Bvh::kDirectLoopMaxItems) return BvhLayout::DirectLoop;
    return n <= Bvh::kFlatMaxItems ? BvhLayout::Flat : BvhLayout::Tree;
}

/// The instruction set Bvh::build picks on this machine.
BvhIsa automaticIsa() {
    return Bvh::avx2Supported() ? BvhIsa::Avx2 : BvhIsa::Sse2;
}

/// The instruction sets this machine runs: SSE2, and AVX2 where the CPU has it.
std::vector<BvhIsa> isas() {
    if (!Bvh::avx2Supported()) return {BvhIsa::Sse2};
    return {BvhIsa::Sse2, BvhIsa::Avx2};
}

/// A layout and the instruction set its queries run with.
struct Config {
    BvhLayout layout;
    BvhIsa isa;
};

/// The configurations a BVH over n items is checked in: every layout where Flat is allowed, a
/// tree only for more items (a forced direct loop is the brute-force loop itself, and slow
/// there); Flat and Tree in each instruction set (the direct loop has one form).
std::vector<Config> configsFor(std::size_t n) {
    std::vector<Config> configs;
    if (n <= Bvh::kFlatCapacity) {
        configs.push_back({BvhLayout::DirectLoop, BvhIsa::Sse2});
        for (BvhIsa isa : isas())
            configs.push_back({BvhLayout::Flat, isa});
    }
    for (BvhIsa isa : isas())
        configs.push_back({BvhLayout::Tree, isa});
    return configs;
}

/// A BVH over `bounds` forced to `config`.
Bvh buildBvh(const std::vector<Bounds3>& bounds, Config config) {
    Bvh bvh;
    bvh.build(bounds, config.layout, config.isa);
    return bvh;
}

/// Checks Scene::intersect / occluded and `tree` (a BVH over the scene's primitive boxes, in
/// primitive order) against brute force for `rays` random rays.
void checkAgainstBruteForce(const Scene& scene, const Bvh& tree, int rays, std::uint64_t seed) {
    Rng rng(seed);
    const Bounds3 box = sceneBounds(scene);
    int mismatches = 0;
    for (int r = 0; r < rays; ++r) {
        Ray ray = randomRay(rng, box);
        BruteForce expected = bruteForce(scene, ray);

        Hit hit;
        bool found = scene.intersect(ray, hit);
        bool blocked = scene.occluded(ray);

        ShapeHit scratch;
        std::uint32_t treeItem = 0;
        double treeT = tree.closestHit(
            ray, ray.tMax,
            [&](std::uint32_t item, double tMax) {
                return scene.intersectPrimitive(item, ray, tMax, scratch) ? scratch.t : tMax;
            },
            treeItem);
        bool treeBlocked = tree.anyHit(ray, [&](std::uint32_t item) {
            return scene.intersectPrimitive(item, ray, ray.tMax, scratch);
        });

        bool ok = found == expected.found && blocked == expected.found &&
                  treeBlocked == expected.found && (treeT < ray.tMax) == expected.found;
        if (ok && expected.found) {
            ShapeHit own;
            ok = hit.t == expected.t && treeT == expected.t &&
                 scene.intersectPrimitive(hit.primitive, ray, ray.tMax, own) && own.t == expected.t;
            // With a tie (identical shapes) any of the tied primitives is right.
            if (expected.primitivesAtT == 1)
                ok = ok && hit.primitive == expected.primitive && treeItem == expected.primitive;
        }
        if (!ok && ++mismatches <= 3) {
            INFO("ray o = (" << ray.o.x << ", " << ray.o.y << ", " << ray.o.z << ") d = ("
                             << ray.d.x << ", " << ray.d.y << ", " << ray.d.z
                             << ") tMax = " << ray.tMax);
            INFO("brute force: found " << expected.found << " t " << expected.t << " primitive "
                                       << expected.primitive << " (" << expected.primitivesAtT
                                       << " primitives at that t)");
            INFO("scene: found " << found << " t " << hit.t << " primitive " << hit.primitive
                                 << " occluded " << blocked);
            INFO("forced layout: t " << treeT << " item " << treeItem << " blocked "
                                     << treeBlocked);
            CHECK(ok);
        }
    }
    CHECK(mismatches == 0);
}

/// Checks Scene::intersect / occluded, and BVHs forced to each layout (a tree even for a few
/// items), against brute force for `rays` random rays.
void checkAgainstBruteForce(const Scene& scene, int rays, std::uint64_t seed) {
    std::vector<Bounds3> bounds(scene.primitives.size());
    for (std::uint32_t i = 0; i < bounds.size(); ++i)
        bounds[i] = scene.primitiveBounds(i);
    for (Config config : configsFor(bounds.size())) {
        const Bvh forced = buildBvh(bounds, config);
        INFO("forced layout: " << bvhLayoutName(config.layout) << ", " << bvhIsaName(config.isa));
        checkAgainstBruteForce(scene, forced, rays, seed);
    }
}

/// Structural invariants of a built tree: every item once, boxes nested, leaves small, depth
/// and node count as recorded.
void checkStructure(const Bvh& bvh, const std::vector<Bounds3>& bounds) {
    REQUIRE(bvh.itemCount() == bounds.size());
    std::vector<int> seen(bounds.size(), 0);
    for (std::uint32_t item : bvh.items()) {
        REQUIRE(item < bounds.size());
        ++seen[item];
    }
    CHECK(std::all_of(seen.begin(), seen.end(), [](int s) { return s == 1; }));
    if (bvh.layout() != BvhLayout::Tree) {
        CHECK(bvh.nodeCount() == 0);
        CHECK(bvh.depth() == 0);
        return;
    }

    const auto& nodes = bvh_detail::Internals::nodes(bvh);
    CHECK(nodes.size() <= 2 * bounds.size() - 1);
    auto contains = [](const BvhNode& n, const Bounds3& b) {
        for (int a = 0; a < 3; ++a)
            if (!(double(n.lo[a]) <= b.lo[a] && b.hi[a] <= double(n.hi[a]))) return false;
        return true;
    };
    // Depth-first walk from the root, checking each node against its parent.
    struct Entry {
        std::uint32_t node;
        int depth;
    };
    std::vector<Entry> stack{{0, 1}};
    std::uint32_t visited = 0, leafItems = 0;
    int maxDepth = 0;
    while (!stack.empty()) {
        Entry e = stack.back();
        stack.pop_back();
        REQUIRE(e.node < nodes.size());
        ++visited;
        maxDepth = std::max(maxDepth, e.depth);
        const BvhNode& n = nodes[e.node];
        if (n.count > 0) {
            CHECK(n.count <= bvh_detail::kMaxLeafItems);
            REQUIRE(n.offset + n.count <= bvh.items().size());
            for (std::uint32_t i = n.offset; i < n.offset + n.count; ++i)
                CHECK(contains(n, bounds[bvh.items()[i]]));
            leafItems += n.count;
        } else {
            REQUIRE(n.offset > e.node + 1);
            for (std::uint32_t child : {e.node + 1, n.offset}) {
                REQUIRE(child < nodes.size());
                const BvhNode& c = nodes[child];
                CHECK(contains(
                    n, Bounds3(Vec3(c.lo[0], c.lo[1], c.lo[2]), Vec3(c.hi[0], c.hi[1], c.hi[2]))));
                stack.push_back({child, e.depth + 1});
            }
        }
    }
    CHECK(visited == nodes.size());
    CHECK(leafItems == bounds.size());
    CHECK(maxDepth == bvh.depth());
    CHECK(bvh.depth() <= bvh_detail::kMaxDepth);
}

/// How many items whose boxes `ray` enters (by the exact slab test, Bounds3::hit) the BVH's
/// closest-hit or any-hit traversal does not visit: must be 0.
int culledBoxes(const Bvh& bvh, const std::vector<Bounds3>& bounds, const Ray& ray) {
    const Vec3 invDir(1.0 / ray.d.x, 1.0 / ray.d.y, 1.0 / ray.d.z);
    std::set<std::uint32_t> visited, visitedAny;
    std::uint32_t item = 0;
    bvh.closestHit(
        ray, ray.tMax, [&](std::uint32_t i, double tMax) { return visited.insert(i), tMax; }, item);
    bvh.anyHit(ray, [&](std::uint32_t i) { return visitedAny.insert(i), false; });
    int culled = 0;
    for (std::uint32_t i = 0; i < bounds.size(); ++i)
        if (bounds[i].hit(ray, invDir, ray.tMax) && (!visited.count(i) || !visitedAny.count(i)))
            ++culled;
    return culled;
}

std::vector<Bounds3> sceneBoxes(const Scene& scene) {
    std::vector<Bounds3> bounds(scene.primitives.size());
    for (std::uint32_t i = 0; i < bounds.size(); ++i)
        bounds[i] = scene.primitiveBounds(i);
    return bounds;
}

} // namespace

TEST_CASE("BVH closest hit and any-hit equal brute force on random scenes", "[bvh]") {
    for (std::uint32_t n : {1u, 2u, 3u, 4u, 10u, 32u, 33u, 100u, 1000u, 20000u}) {
        DYNAMIC_SECTION(n << " primitives") {
            Scene scene = randomScene(n, 1000 + n);
            CHECK(scene.bvh().layout() == automaticLayout(n));
            CHECK(scene.bvh().isa() == automaticIsa());
            checkStructure(scene.bvh(), sceneBoxes(scene));
            checkAgainstBruteForce(scene, n >= 20000 ? 2000 : 4000, 7 + n);
        }
    }
}

TEST_CASE("BVH equals brute force on a scene lying in one plane", "[bvh]") {
    Scene scene = randomScene(3000, 42, Layout::Plane);
    checkStructure(scene.bvh(), sceneBoxes(scene));
    checkAgainstBruteForce(scene, 4000, 43);
}

TEST_CASE("BVH equals brute force on many identical primitives", "[bvh]") {
    Scene scene;
    for (int i = 0; i < 500; ++i)
        scene.add(Triangle{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)}, kNone);
    for (int i = 0; i < 500; ++i)
        scene.add(Sphere{Vec3(0.5, 0.5, 2.0), 0.5}, kNone);
    for (int i = 0; i < 200; ++i)
        scene.add(Disc{Vec3(2, 2, 0), Vec3(0, 0, 1), 0.25}, kNone);
    scene.build();
    checkStructure(scene.bvh(), sceneBoxes(scene));
    // Identical centroids cannot be split by the SAH; median splits keep the tree shallow.
    CHECK(scene.bvh().depth() <= 16);
    checkAgainstBruteForce(scene, 4000, 44);
}

TEST_CASE("BVH of an empty scene: no hit, nothing blocks", "[bvh]") {
    Scene scene;
    scene.build();
    CHECK(scene.bvh().itemCount() == 0);
    CHECK(scene.bvh().nodeCount() == 0);
    Hit hit;
    Ray ray{Vec3(0.0), Vec3(0, 0, 1), kInfinity};
    CHECK_FALSE(scene.intersect(ray, hit));
    CHECK_FALSE(scene.occluded(ray));

    Bvh forced;
    forced.build({}, BvhLayout::Tree);
    CHECK(forced.layout() == BvhLayout::DirectLoop); // nothing to arrange
    CHECK(forced.nodeCount() == 0);
    std::uint32_t item = 99;
    int calls = 0;
    double t = forced.closestHit(
        ray, 5.0, [&](std::uint32_t, double tMax) { return ++calls, tMax; }, item);
    CHECK(t == 5.0);
    CHECK(item == 99);
    CHECK(calls == 0);
    CHECK_FALSE(forced.anyHit(ray, [&](std::uint32_t) { return ++calls, true; }));
    checkAgainstBruteForce(scene, 100, 45);
}

TEST_CASE("BVH never culls an item whose box the ray enters, for degenerate boxes", "[bvh]") {
    // Zero-size boxes (points), flat boxes and identical boxes, at scales 1e-6 and 1e6. The
    // callback sees the items the traversal visits; every item whose own box passes the exact
    // slab test (Bounds3::hit) must be among them.
    for (double scale : {1e-6, 1.0, 1e6}) {
        Rng rng(std::uint64_t(scale * 1e6) + 3);
        std::vector<Bounds3> bounds;
        for (int i = 0; i < 300; ++i) {
            Vec3 p = scale * uniformIn(rng, Vec3(-1.0), Vec3(1.0));
            bounds.emplace_back(p, p); // a point
            Vec3 q = scale * uniformIn(rng, Vec3(-1.0), Vec3(1.0));
            bounds.emplace_back(Vec3(q.x, q.y, 0.0),
                                Vec3(q.x + 0.1 * scale, q.y + 0.1 * scale, 0.0));
            bounds.emplace_back(Vec3(-0.01 * scale), Vec3(0.01 * scale)); // identical
        }
        // A tree, and the flat layout over boxes of each kind: 42 points, 42 flat boxes, 42
        // identical ones (the first 126 boxes) and the first point twice more; in each
        // instruction set.
        std::vector<Bounds3> flatBounds(bounds.begin(), bounds.begin() + 126);
        flatBounds.push_back(bounds[0]);
        flatBounds.push_back(bounds[0]);
        std::vector<Bvh> trees, flats;
        for (BvhIsa isa : isas()) {
            trees.push_back(buildBvh(bounds, {BvhLayout::Tree, isa}));
            flats.push_back(buildBvh(flatBounds, {BvhLayout::Flat, isa}));
            checkStructure(trees.back(), bounds);
            checkStructure(flats.back(), flatBounds);
        }
        Bounds3 box(Vec3(-scale), Vec3(scale));
        for (int r = 0; r < 2000; ++r) {
            Ray ray = randomRay(rng, box);
            if (r % 3 == 0) { // aimed exactly at a point box
                const Bounds3& target = bounds[3 * rng.uniformInt(300)];
                ray.d = target.lo - ray.o;
                ray.tMax = kInfinity;
                if (ray.d == Vec3(0.0)) continue;
            }
            INFO("scale " << scale << " ray " << r);
            for (std::size_t k = 0; k < trees.size(); ++k) {
                INFO(bvhIsaName(trees[k].isa()));
                REQUIRE(culledBoxes(trees[k], bounds, ray) == 0);
                REQUIRE(culledBoxes(flats[k], flatBounds, ray) == 0);
            }
        }
    }
}

TEST_CASE("BVH never culls a box the ray enters: extreme directions, far origins, slab planes",
          "[bvh]") {
    // The traversal tests boxes in float. Directions whose components span 1e-30..1e30 (the
    // float test rescales them), exact zeros and -0.0, origins up to 1e30 away, origins exactly
    // on box planes (the 0·inf case) and segments ending within 1e-9 of a box: every item
    // whose box passes the double slab test (Bounds3::hit) must be visited.
    Rng rng(77);
    std::vector<Bounds3> bounds;
    for (int i = 0; i < 400; ++i) {
        Vec3 p = uniformIn(rng, Vec3(-1.0), Vec3(1.0));
        Vec3 size = 0.05 * Vec3(rng.uniform(), rng.uniform(), rng.uniform());
        if (i % 4 == 0) size[i % 3] = 0.0; // flat boxes
        bounds.emplace_back(p, p + size);
    }
    // A tree, and the flat layout's box tests on the first kFlatCapacity boxes, in each
    // instruction set.
    const std::vector<Bounds3> flatBounds(bounds.begin(), bounds.begin() + Bvh::kFlatCapacity);
    std::vector<Bvh> trees, flats;
    for (BvhIsa isa : isas()) {
        trees.push_back(buildBvh(bounds, {BvhLayout::Tree, isa}));
        flats.push_back(buildBvh(flatBounds, {BvhLayout::Flat, isa}));
    }
    const double magnitudes[] = {0.0, -0.0, 1e-30, 1e-12, 1.0, 1e12, 1e30};
    for (int r = 0; r < 6000; ++r) {
        Ray ray;
        ray.o = uniformIn(rng, Vec3(-1.5), Vec3(1.5));
        ray.d = randomDirection(rng);
        switch (r % 5) {
        case 0: // one component rescaled, the others kept
            ray.d[r % 3] *= magnitudes[rng.uniformInt(7)];
            break;
        case 1: // the origin on a plane of some box, the ray parallel to that plane
        {
            const Bounds3& b = bounds[rng.uniformInt(std::uint32_t(bounds.size()))];
            int a = int(rng.uniformInt(3));
            ray.o[a] = rng.uniform() < 0.5 ? b.lo[a] : b.hi[a];
            ray.d[a] = rng.uniform() < 0.5 ? 0.0 : -0.0;
            break;
        }
        case 2: // far away, aimed at the scene
            ray.o = randomDirection(rng) * (rng.uniform() < 0.5 ? 1e6 : 1e30);
            ray.d = uniformIn(rng, Vec3(-1.0), Vec3(1.0)) - ray.o;
            break;
        case 3: // a segment ending just short of (or just past) a box's near corner
        {
            const Bounds3& b = bounds[rng.uniformInt(std::uint32_t(bounds.size()))];
            ray.d = b.lo - ray.o;
            ray.tMax = 1.0 + (rng.uniform() - 0.5) * 2e-9;
            break;
        }
        default: // scaled as a whole
            ray.d *= magnitudes[2 + rng.uniformInt(5)];
            break;
        }
        if (!isTraceable(ray)) continue;
        INFO("ray " << r << " o = (" << ray.o.x << ", " << ray.o.y << ", " << ray.o.z << ") d = ("
                    << ray.d.x << ", " << ray.d.y << ", " << ray.d.z << ") tMax " << ray.tMax);
        for (std::size_t k = 0; k < trees.size(); ++k) {
            INFO(bvhIsaName(trees[k].isa()));
            REQUIRE(culledBoxes(trees[k], bounds, ray) == 0);
            REQUIRE(culledBoxes(flats[k], flatBounds, ray) == 0);
        }
    }
}

TEST_CASE("BVH any-hit stops at the first blocker", "[bvh]") {
    std::vector<Bounds3> bounds;
    for (int i = 0; i < 1000; ++i)
        bounds.emplace_back(Vec3(i, 0, 0), Vec3(i + 1, 1, 1));
    Ray ray{Vec3(-1, 0.5, 0.5), Vec3(1, 0, 0), kInfinity};
    for (BvhIsa isa : isas()) {
        const Bvh tree = buildBvh(bounds, {BvhLayout::Tree, isa});
        INFO(bvhIsaName(isa));
        int calls = 0;
        CHECK(tree.anyHit(ray, [&](std::uint32_t) { return ++calls, true; }));
        CHECK(calls == 1);
    }
    Bvh bvh;
    bvh.build(bounds);
    REQUIRE(bvh.layout() == BvhLayout::Tree);
    int calls = 0;
    // Closest hit visits the nearer child first: with hits at the item's entry distance, the
    // first item tested along +x is among the first leaf's, so few items are tested.
    calls = 0;
    std::uint32_t item = 0;
    double t = bvh.closestHit(
        ray, kInfinity,
        [&](std::uint32_t i, double tMax) {
            ++calls;
            double entry = bounds[i].lo.x - ray.o.x;
            return entry < tMax ? entry : tMax;
        },
        item);
    CHECK(item == 0);
    CHECK(t == 1.0);
    CHECK(calls <= int(bvh_detail::kMaxLeafItems) * 2);
}

TEST_CASE("BVH records node count and depth", "[bvh]") {
    std::vector<Bounds3> bounds;
    for (int i = 0; i < 4096; ++i)
        bounds.emplace_back(Vec3(i, 0, 0), Vec3(i + 0.5, 1, 1));
    Bvh bvh;
    bvh.build(bounds);
    checkStructure(bvh, bounds);
    CHECK(bvh.nodeCount() >= 2 * 4096 / bvh_detail::kMaxLeafItems - 1);
    CHECK(bvh.depth() >= 10); // at least log2(4096 / 8) + 1
    CHECK(bvh.depth() <= 24); // uniform boxes: close to balanced
    // The binary tree, its 4-wide copy and the item order at least; with AVX2 the 8-wide copy
    // on top.
    const std::size_t sse2Bytes = buildBvh(bounds, {BvhLayout::Tree, BvhIsa::Sse2}).memoryBytes();
    CHECK(sse2Bytes >= bvh.nodeCount() * sizeof(BvhNode) + 4096 * sizeof(std::uint32_t) +
                           (bvh.nodeCount() / 2) / 3 * sizeof(Bvh4Node));
    if (Bvh::avx2Supported())
        CHECK(buildBvh(bounds, {BvhLayout::Tree, BvhIsa::Avx2}).memoryBytes() >
              sse2Bytes + (bvh.nodeCount() / 2) / 7 * sizeof(Bvh8Node));
    Bvh single;
    single.build({Bounds3(Vec3(0.0), Vec3(1.0))}, BvhLayout::Tree);
    CHECK(single.nodeCount() == 1);
    CHECK(single.depth() == 1);
    checkStructure(single, {Bounds3(Vec3(0.0), Vec3(1.0))});
}

TEST_CASE("BVH queries by leaf position visit and return what the item queries do", "[bvh]") {
    // Scene's queries use the position form (their shape data is stored in leaf order); it must
    // be the item form with positions in place of items: same visits in the same order, the
    // same t and the same hit, in each layout.
    for (std::uint32_t n : {3u, 4u, 12u, 33u, 1000u}) {
        DYNAMIC_SECTION(n << " primitives") {
            const Scene scene = randomScene(n, 500 + n);
            const Bvh& bvh = scene.bvh();
            REQUIRE(bvh.layout() == automaticLayout(n));
            Rng rng(77 + n);
            const Bounds3 box = sceneBounds(scene);
            int mismatches = 0;
            for (int r = 0; r < 2000; ++r) {
                const Ray ray = randomRay(rng, box);
                ShapeHit scratch;
                auto hitT = [&](std::uint32_t item, double tMax) {
                    return scene.intersectPrimitive(item, ray, tMax, scratch) ? scratch.t : tMax;
                };
                std::vector<std::uint32_t> byItem, byPosition;
                std::uint32_t item = 12345, position = 12345;
                const double tItem = bvh.closestHit(
                    ray, ray.tMax,
                    [&](std::uint32_t i, double tMax) {
                        return byItem.push_back(i), hitT(i, tMax);
                    },
                    item);
                const double tPosition = bvh.closestHitByPosition(
                    ray, ray.tMax,
                    [&](std::uint32_t p, double tMax) {
                        REQUIRE(p < bvh.itemCount());
                        byPosition.push_back(bvh.items()[p]);
                        return hitT(bvh.items()[p], tMax);
                    },
                    position);
                bool ok = tItem == tPosition && byItem == byPosition;
                if (tItem < ray.tMax)
                    ok = ok && position < bvh.itemCount() && bvh.items()[position] == item;
                else
                    ok = ok && item == 12345 && position == 12345; // untouched without a hit

                byItem.clear(), byPosition.clear();
                const bool blockedItem = bvh.anyHit(ray, [&](std::uint32_t i) {
                    byItem.push_back(i);
                    return scene.intersectPrimitive(i, ray, ray.tMax, scratch);
                });
                const bool blockedPosition = bvh.anyHitByPosition(ray, [&](std::uint32_t p) {
                    byPosition.push_back(bvh.items()[p]);
                    return scene.intersectPrimitive(bvh.items()[p], ray, ray.tMax, scratch);
                });
                ok = ok && blockedItem == blockedPosition && byItem == byPosition;
                if (!ok) ++mismatches;
            }
            CHECK(mismatches == 0);
        }
    }
}

TEST_CASE("BVH layout and instruction set: picked by item count and CPU, forced on request, "
          "Flat bounded",
          "[bvh]") {
    for (std::uint32_t n : {0u, 1u, 2u, 3u, 4u, 32u, 33u, 128u, 129u}) {
        std::vector<Bounds3> bounds;
        for (std::uint32_t i = 0; i < n; ++i)
            bounds.emplace_back(Vec3(i, 0, 0), Vec3(i + 0.5, 1, 1));
        Bvh bvh;
        bvh.build(bounds);
        CHECK(bvh.layout() == automaticLayout(n));
        CHECK(bvh.isa() == automaticIsa());
        bvh.build(bounds, BvhLayout::Automatic, BvhIsa::Sse2);
        CHECK(bvh.isa() == BvhIsa::Sse2);
        if (Bvh::avx2Supported()) {
            bvh.build(bounds, BvhLayout::Automatic, BvhIsa::Avx2);
            CHECK(bvh.isa() == BvhIsa::Avx2);
        } else {
            CHECK_THROWS_WITH(bvh.build(bounds, BvhLayout::Automatic, BvhIsa::Avx2),
                              Catch::Contains("AVX2"));
        }
        if (n == 0) continue;
        bvh.build(bounds, BvhLayout::Tree);
        CHECK(bvh.layout() == BvhLayout::Tree);
        CHECK(bvh.nodeCount() > 0);
        bvh.build(bounds, BvhLayout::DirectLoop);
        CHECK(bvh.layout() == BvhLayout::DirectLoop);
        CHECK(bvh.nodeCount() == 0);
        if (n <= Bvh::kFlatCapacity) {
            bvh.build(bounds, BvhLayout::Flat);
            CHECK(bvh.layout() == BvhLayout::Flat);
        } else {
            CHECK_THROWS_WITH(bvh.build(bounds, BvhLayout::Flat),
                              Catch::Contains("at most 128 items, not 129"));
        }
    }
}

TEST_CASE("Flat layout: closest hit tests the nearest box first, any-hit stops at a blocker",
          "[bvh]") {
    // Twelve unit boxes along +x, given far to near: the ray enters them near to far.
    std::vector<Bounds3> bounds;
    for (int i = 11; i >= 0; --i)
        bounds.emplace_back(Vec3(i, 0, 0), Vec3(i + 1, 1, 1));
    for (BvhIsa isa : isas()) {
        INFO(bvhIsaName(isa));
        Bvh bvh;
        bvh.build(bounds, BvhLayout::Automatic, isa);
        REQUIRE(bvh.layout() == BvhLayout::Flat);
        const Ray ray{Vec3(-1, 0.5, 0.5), Vec3(1, 0, 0), kInfinity};
        std::vector<std::uint32_t> order;
        std::uint32_t item = 99;
        const double t = bvh.closestHit(
            ray, kInfinity,
            [&](std::uint32_t i, double tMax) {
                order.push_back(i);
                const double entry = bounds[i].lo.x - ray.o.x;
                return entry < tMax ? entry : tMax;
            },
            item);
        CHECK(t == 1.0);
        CHECK(item == 11);                              // the box at x = 0
        CHECK(order == std::vector<std::uint32_t>{11}); // all others start beyond the hit
        int calls = 0;
        CHECK(bvh.anyHit(ray, [&](std::uint32_t) { return ++calls, true; }));
        CHECK(calls == 1);
        // A segment that stops before the nearest box visits nothing.
        calls = 0;
        CHECK_FALSE(
            bvh.anyHit(Ray{ray.o, ray.d, 0.5}, [&](std::uint32_t) { return ++calls, true; }));
        CHECK(calls == 0);
    }
}

TEST_CASE("Every layout agrees with the shapes' own tests on rays grazing a box face", "[bvh]") {
    // A ray parallel to an axis, a few ulps above a sphere's top: the slab test along that axis
    // is all or nothing (1/d is infinite, so no slack on t helps), while the sphere's own test
    // may still report a tangent hit by rounding. The layouts' boxes must leave room for that.
    Rng rng(31);
    int grazingHits = 0;
    for (Config config : configsFor(3)) {
        int mismatches = 0;
        for (int trial = 0; trial < 3000; ++trial) {
            Scene scene;
            const Vec3 c = uniformIn(rng, Vec3(-2.0), Vec3(2.0));
            const double r = 0.05 + rng.uniform();
            scene.add(Sphere{c, r}, kNone);
            scene.add(Sphere{c + Vec3(10, 0, 0), 0.1}, kNone);
            scene.add(Sphere{c - Vec3(10, 0, 0), 0.1}, kNone);
            scene.build(config.layout, config.isa);
            double y = std::nextafter(std::nextafter(scene.primitiveBounds(0).hi.y, -kInfinity),
                                      -kInfinity);
            for (int k = -2; k <= 6; ++k, y = std::nextafter(y, kInfinity)) {
                const Ray ray{Vec3(c.x - 3.0, y, c.z), Vec3(1, 0, 0), kInfinity};
                ShapeHit own;
                const bool expected = scene.intersectPrimitive(0, ray, kInfinity, own);
                grazingHits += expected;
                Hit hit;
                const bool found = scene.intersect(ray, hit) && hit.primitive == 0;
                const bool blocked = scene.occluded(Ray{ray.o, ray.d, 6.0});
                if (found != expected || blocked != expected) ++mismatches;
            }
        }
        INFO("layout " << bvhLayoutName(config.layout) << ", " << bvhIsaName(config.isa));
        CHECK(mismatches == 0);
    }
    CHECK(grazingHits > 1000); // the rays do graze: many of them hit the sphere
}

TEST_CASE("Scene rebuilt after more shapes are added queries the new shapes", "[bvh]") {
    // build() refills the leaf-order shape data: a stale copy would miss the added sphere or
    // test the wrong shape at its position.
    Scene scene = randomScene(40, 901);
    const Ray ray{Vec3(0.0, 0.0, 50.0), Vec3(0.0, 0.0, -1.0), kInfinity};
    scene.add(Sphere{Vec3(0.0, 0.0, 30.0), 1.0}, kNone); // in front of everything else
    scene.build();
    Hit hit;
    REQUIRE(scene.intersect(ray, hit));
    CHECK(hit.primitive == scene.primitives.size() - 1);
    CHECK(hit.t == Approx(19.0));
    CHECK(scene.occluded(Ray{ray.o, ray.d, 25.0}));
    CHECK_FALSE(scene.occluded(Ray{ray.o, ray.d, 18.0}));
    checkAgainstBruteForce(scene, 500, 902);
}

TEST_CASE("Every scene file has 5 to 32 primitives and takes the Flat layout", "[bvh]") {
    // As bvh.h says: the lab scenes never walk a tree.
    int files = 0;
    for (const auto& entry : std::filesystem::directory_iterator(MCLAB_SOURCE_DIR "/scenes")) {
        if (entry.path().extension() != ".json") continue;
        ++files;
        const Scene scene = loadScene(entry.path().string());
        INFO(entry.path().filename().string() << ": " << scene.primitives.size() << " shapes");
        CHECK(scene.primitives.size() >= 5);
        CHECK(scene.primitives.size() <= Bvh::kFlatMaxItems); // the Cornell boxes: 16 to 23
        CHECK(scene.bvh().layout() == BvhLayout::Flat);
    }
    CHECK(files > 0); // the folder was found
}
