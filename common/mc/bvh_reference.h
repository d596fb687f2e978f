// The reference walk of a Bvh: the answers its fast walks (bvh_detail.h) must give, computed the
// plain way. It walks the binary tree as the build made it, before the collapse into wide nodes:
// depth first with a stack, one box at a time, in double. Without a tree (DirectLoop, Flat) it
// tests every item in item order. No box is skipped for lying beyond a hit found so far, and
// nothing is sorted, so only the box test decides which items are tested. For tests: slow.
#pragma once

#include "mc/bvh_detail.h"

#include <vector>

namespace mc {

/// Whether `ray` may meet `node`'s box in [0, tMax]: Bounds3::hit on the node's float box,
/// grown by kFlatBoxPad of its largest coordinate, as the Flat layout grows its boxes (a
/// shape's own test may report a hit a few ulps outside its exact box).
inline bool referenceReachesNode(const BvhNode& node, const Ray& ray, const Vec3& invDir,
                                 double tMax) {
    const Vec3 lo(node.lo[0], node.lo[1], node.lo[2]), hi(node.hi[0], node.hi[1], node.hi[2]);
    const Vec3 pad(bvh_detail::kFlatBoxPad * maxComponent(glm::max(absVec(lo), absVec(hi))));
    return Bounds3(lo - pad, hi + pad).hit(ray, invDir, tMax * bvh_detail::kTMaxSlack);
}

/// Calls visit(item) for each item in a leaf whose box, and whose ancestors' boxes, the ray may
/// meet before tMax (every item without a tree), until visit returns true. Returns whether it
/// did.
template <class Visit>
bool referenceVisitItems(const Bvh& bvh, const Ray& ray, double tMax, Visit&& visit) {
    const std::vector<BvhNode>& nodes = bvh_detail::Internals::nodes(bvh);
    const std::vector<std::uint32_t>& items = bvh.items();
    if (nodes.empty()) {
        for (std::uint32_t item : items)
            if (visit(item)) return true;
        return false;
    }
    const Vec3 invDir(1.0 / ray.d.x, 1.0 / ray.d.y, 1.0 / ray.d.z);
    std::vector<std::uint32_t> stack{0};
    while (!stack.empty()) {
        const std::uint32_t index = stack.back();
        stack.pop_back();
        const BvhNode& node = nodes[index];
        if (!referenceReachesNode(node, ray, invDir, tMax)) continue;
        if (node.count == 0) { // interior: the first child is the next node, visited first
            stack.push_back(node.offset);
            stack.push_back(index + 1);
            continue;
        }
        for (std::uint32_t i = node.offset; i < node.offset + node.count; ++i)
            if (visit(items[i])) return true;
    }
    return false;
}

/// Bvh::closestHit by the reference walk: the same contract; on a tie, the first tied item
/// visited.
template <class Test>
double closestHitReference(const Bvh& bvh, const Ray& ray, double tMax, Test&& test,
                           std::uint32_t& hitItem) {
    referenceVisitItems(bvh, ray, tMax, [&](std::uint32_t item) {
        const double t = test(item, tMax);
        if (t < tMax) {
            tMax = t;
            hitItem = item;
        }
        return false;
    });
    return tMax;
}

/// Bvh::anyHit by the reference walk.
template <class Blocks>
bool anyHitReference(const Bvh& bvh, const Ray& ray, Blocks&& blocks) {
    return referenceVisitItems(bvh, ray, ray.tMax, blocks);
}

} // namespace mc
