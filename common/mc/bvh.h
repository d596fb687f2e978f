// Bounding volume hierarchy over a list of items (the scene's primitives): a binary tree built
// with the binned surface area heuristic, flattened into 32-byte nodes in depth-first order.
//
// The BVH knows only the items' boxes; the caller supplies the per-item ray test as a callback,
// so the traversal is inlined around it and no virtual call is made per item.
#pragma once

#include "mc/bounds.h"

#include <cstdint>
#include <vector>

namespace mc {

/// One node of the flattened tree: 32 bytes, two to a cache line. The box is stored in float,
/// rounded outwards (lo down, hi up), so it always contains the exact double box of its items.
struct BvhNode {
    float lo[3];
    float hi[3];
    /// Leaf: index of the first item in Bvh::items(). Interior: index of the second child (the
    /// first child is the next node, depth-first order).
    std::uint32_t offset;
    std::uint16_t count; ///< items in a leaf; 0 for an interior node
    std::uint8_t axis;   ///< interior: the split axis (0, 1, 2) the children were ordered along
    std::uint8_t pad;
};
static_assert(sizeof(BvhNode) == 32, "BvhNode should be 32 bytes");

class Bvh {
public:
    /// Scenes of at most this many items are not given a tree: every query loops over all items
    /// without a single box test, so such a scene pays no traversal overhead. The threshold is
    /// measured, not guessed (mclab-bench-rays, "direct loop vs tree"; docs/performance.md):
    /// an item test costs several box tests (every shape re-checks the ray, a sphere hit
    /// computes its (φ, θ)), so the tree is already ~10% faster for 2 items and 1.5x for 3.
    /// Only a single item, where a box test could save nothing, loops.
    static constexpr std::uint32_t kDirectLoopMaxItems = 1;
    /// Items a leaf may hold at most when the SAH prefers a leaf to a split.
    static constexpr std::uint32_t kMaxLeafItems = 8;
    /// Depth bound: the traversal stack is a fixed array of this size. The build falls back to
    /// median splits below depth kMaxDepth - 32, so it never goes deeper (median splits reach
    /// a single item within 32 levels for any item count that fits in 32 bits).
    static constexpr int kMaxDepth = 64;

    /// Build over items 0..bounds.size()-1 with the given finite bounds (any count, including 0;
    /// boxes may be degenerate: zero-size, flat, all identical). Replaces any previous build.
    /// At most `directLoopMaxItems` items get no tree (tests pass 0 to force one).
    void build(const std::vector<Bounds3>& bounds,
               std::uint32_t directLoopMaxItems = kDirectLoopMaxItems);

    /// Visit the items whose boxes `ray` may enter before tMax, nearer boxes first.
    /// `test(item, tMax)` returns the item's hit distance if it is hit in (0, tMax), else a value
    /// ≥ tMax; tMax shrinks as hits are found. Returns the nearest hit distance (or the original
    /// tMax when nothing is hit); `hitItem` receives the item (unchanged when nothing is hit).
    /// `ray` must be traceable (see ray.h).
    template <class Test>
    double closestHit(const Ray& ray, double tMax, Test&& test, std::uint32_t& hitItem) const;

    /// Whether any item blocks `ray` in (0, ray.tMax): `blocks(item)` is the item's any-hit test.
    /// Stops at the first blocker. `ray` must be traceable.
    template <class Blocks>
    bool anyHit(const Ray& ray, Blocks&& blocks) const;

    /// Nodes of the tree (0 when there is no tree: no items, or a direct-loop scene).
    std::uint32_t nodeCount() const { return std::uint32_t(nodes_.size()); }
    /// Levels of the tree: 1 for a single leaf, 0 without a tree.
    int depth() const { return depth_; }
    /// Number of items the BVH was built over.
    std::uint32_t itemCount() const { return std::uint32_t(items_.size()); }
    /// Whether queries loop over all items instead of walking a tree.
    bool usesDirectLoop() const { return nodes_.empty(); }
    const std::vector<BvhNode>& nodes() const { return nodes_; }
    /// The items in leaf order (each leaf's items are contiguous here).
    const std::vector<std::uint32_t>& items() const { return items_; }

private:
    /// Relative widening of tMax in box tests: far above the rounding of any item's t (a few
    /// ulps), far below any distance that matters for the number of boxes visited.
    static constexpr double kTMaxSlack = 1.0 + 0x1p-30;

    /// Per-ray constants of the slab test, computed once per query.
    struct RayBoxTest {
        Vec3 o, invDir;
        int dirIsNeg[3];

        explicit RayBoxTest(const Ray& ray)
            : o(ray.o), invDir(1.0 / ray.d.x, 1.0 / ray.d.y, 1.0 / ray.d.z),
              // From 1/d, not d: a -0.0 component gives -inf and must count as negative.
              dirIsNeg{invDir.x < 0.0, invDir.y < 0.0, invDir.z < 0.0} {}

        /// Whether the ray enters the node's box within [0, tMax]. Same conservative test as
        /// Bounds3::hit (far distances widened by 2·gamma(3)), with the slab ends picked by the
        /// direction's sign instead of a swap. tMax itself is widened by kTMaxSlack: the items'
        /// own tests round their t too, and an item whose computed t is just below tMax (a
        /// coplanar neighbour of the current hit, a hit at the segment's end) must be visited,
        /// or the BVH would give another answer than a loop over all items.
        bool hits(const BvhNode& node, double tMax) const {
            double t0 = 0.0, t1 = tMax * kTMaxSlack;
            for (int a = 0; a < 3; ++a) {
                double lo = dirIsNeg[a] ? node.hi[a] : node.lo[a];
                double hi = dirIsNeg[a] ? node.lo[a] : node.hi[a];
                double tNear = (lo - o[a]) * invDir[a];
                double tFar = (hi - o[a]) * invDir[a] * (1.0 + 2.0 * gamma(3));
                // NaN (0 · inf on a slab boundary) leaves t0, t1 unchanged.
                t0 = tNear > t0 ? tNear : t0;
                t1 = tFar < t1 ? tFar : t1;
            }
            return t0 <= t1;
        }
    };

    std::vector<BvhNode> nodes_;
    std::vector<std::uint32_t> items_;
    int depth_ = 0;
};

template <class Test>
double Bvh::closestHit(const Ray& ray, double tMax, Test&& test, std::uint32_t& hitItem) const {
    if (nodes_.empty()) {
        for (std::uint32_t item : items_) {
            double t = test(item, tMax);
            if (t < tMax) {
                tMax = t;
                hitItem = item;
            }
        }
        return tMax;
    }
    const RayBoxTest box(ray);
    std::uint32_t stack[kMaxDepth];
    int top = 0;
    std::uint32_t node = 0;
    for (;;) {
        const BvhNode& n = nodes_[node];
        if (box.hits(n, tMax)) {
            if (n.count > 0) {
                for (std::uint32_t i = n.offset, end = n.offset + n.count; i < end; ++i) {
                    double t = test(items_[i], tMax);
                    if (t < tMax) {
                        tMax = t;
                        hitItem = items_[i];
                    }
                }
            } else if (box.dirIsNeg[n.axis]) {
                // The second child lies further along the axis: nearer for a negative direction.
                stack[top++] = node + 1;
                node = n.offset;
                continue;
            } else {
                stack[top++] = n.offset;
                node = node + 1;
                continue;
            }
        }
        if (top == 0) break;
        node = stack[--top];
    }
    return tMax;
}

template <class Blocks>
bool Bvh::anyHit(const Ray& ray, Blocks&& blocks) const {
    if (nodes_.empty()) {
        for (std::uint32_t item : items_)
            if (blocks(item)) return true;
        return false;
    }
    const RayBoxTest box(ray);
    std::uint32_t stack[kMaxDepth];
    int top = 0;
    std::uint32_t node = 0;
    for (;;) {
        const BvhNode& n = nodes_[node];
        if (box.hits(n, ray.tMax)) {
            if (n.count > 0) {
                for (std::uint32_t i = n.offset, end = n.offset + n.count; i < end; ++i)
                    if (blocks(items_[i])) return true;
            } else {
                // Any order finds a blocker; near-first tends to find it sooner.
                bool secondFirst = box.dirIsNeg[n.axis];
                stack[top++] = secondFirst ? node + 1 : n.offset;
                node = secondFirst ? n.offset : node + 1;
                continue;
            }
        }
        if (top == 0) break;
        node = stack[--top];
    }
    return false;
}

} // namespace mc
