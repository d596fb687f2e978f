// Bounding volume hierarchy over a list of items (a scene's primitives): which items a ray may
// hit, found from their boxes. The BVH knows only the boxes; the caller passes the per-item ray
// test as a callback, which the walk inlines (no virtual call per item).
//
// Small scenes get no tree (BvhLayout): up to kDirectLoopMaxItems items every query tests every
// item; up to kFlatMaxItems it tests all boxes first, in SIMD, then the items whose boxes the ray
// enters. Every lab scene (scenes/*.json: 5 to 23 primitives, lights included) takes that Flat
// path. Larger scenes get a binned-SAH tree, walked 4 or 8 boxes per step.
//
// The queries are defined in bvh_detail.h (node layouts, SIMD walks), which only the BVH's own
// source, Scene's queries and the BVH's tests include; bvh_reference.h is the plain walk of the
// binary tree that the fast walks must agree with.
#pragma once

#include "mc/bounds.h"
#include "mc/ray.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace mc {

/// How a Bvh arranges its items. Every layout gives the same answers, but for ties (below).
enum class BvhLayout {
    Automatic,  ///< by item count: DirectLoop, then Flat, then Tree (thresholds in Bvh)
    DirectLoop, ///< no boxes: every query tests every item, in item order
    Flat,       ///< all boxes tested, then the entered items (closest hit: nearest entry first)
    Tree,       ///< the binned-SAH tree
};
const char* bvhLayoutName(BvhLayout layout);

/// Which instructions the queries run. Both give the same answers bit for bit, ties included.
enum class BvhIsa {
    Automatic, ///< Avx2 where the CPU has it (Bvh::avx2Supported), else Sse2
    Sse2,      ///< SSE2 (the same arithmetic in scalar code where the build has no SSE2)
    Avx2,      ///< wider box tests (any-hit walks an 8-wide tree); x86-64 with AVX2 only
};
const char* bvhIsaName(BvhIsa isa);

struct BvhNode;
template <int Width>
struct BvhWideNode;
struct BvhFlatGroup;
namespace bvh_detail {
struct Internals;
}

class Bvh {
public:
    /// Automatic layout: DirectLoop up to this many items, Flat up to kFlatMaxItems, else Tree
    /// (measured: docs/performance.md).
    static constexpr std::uint32_t kDirectLoopMaxItems = 2;
    static constexpr std::uint32_t kFlatMaxItems = 32;
    /// The most items a forced Flat layout holds.
    static constexpr std::uint32_t kFlatCapacity = 128;

    /// Builds over items 0..bounds.size()-1 with finite bounds (any count, 0 included; boxes
    /// may be degenerate: empty of volume, flat, points, all identical), replacing any earlier
    /// build. `layout` and `isa` force a layout and an instruction set; with no items the layout
    /// is DirectLoop. Throws std::invalid_argument for Flat over more than kFlatCapacity items
    /// and for Avx2 where avx2Supported() is false.
    void build(const std::vector<Bounds3>& bounds, BvhLayout layout = BvhLayout::Automatic,
               BvhIsa isa = BvhIsa::Automatic);

    /// The nearest hit along `ray` before `tMax` (ray.tMax is not read; tMax may be infinite).
    /// `test(item, limit)` returns the item's hit distance when the item is hit in (0, limit),
    /// else a value ≥ limit; it is called at most once per item, with limit the nearest hit so
    /// far. Returns the least distance a test returned, or tMax when none was below it, and sets
    /// `hitItem` to that item (unchanged without a hit). For a test that reports hits only in
    /// its item's box (or a few ulps outside: the boxes are widened for rounding), that is a
    /// loop's answer over all items, bit for bit: an item is skipped only when the ray misses
    /// its box, or enters it beyond a hit already found. Ties: when several items return the
    /// least distance, `hitItem` is one of them; which one depends on the layout, not on the
    /// instruction set. A direction component of ±0 (a ray parallel to a box's planes) is
    /// exact: the box is entered when the origin lies in its slab, boundary included. The box
    /// tests make no NaN from a traceable ray (isTraceable), which `ray` must be.
    template <class Test>
    double closestHit(const Ray& ray, double tMax, Test&& test, std::uint32_t& hitItem) const;

    /// Whether some item blocks `ray` in (0, ray.tMax): `blocks(item)` is the item's any-hit
    /// test, called at most once per item, for items whose boxes the ray enters, in no promised
    /// order, until one returns true. For a test true only in its item's box (as above), that
    /// is a loop's answer over all items. `ray` must be traceable.
    template <class Blocks>
    bool anyHit(const Ray& ray, Blocks&& blocks) const;

    /// closestHit() and anyHit() with an item's position in items() in place of the item, for a
    /// caller that keeps per-item data in that order (a leaf's items are contiguous there).
    template <class Test>
    double closestHitByPosition(const Ray& ray, double tMax, Test&& test,
                                std::uint32_t& hitPosition) const;
    template <class Blocks>
    bool anyHitByPosition(const Ray& ray, Blocks&& blocks) const;

    BvhLayout layout() const { return layout_; } ///< the layout built (never Automatic)
    BvhIsa isa() const { return isa_; }          ///< the queries' instruction set (not Automatic)
    static bool avx2Supported();                 ///< this build on this CPU can run Avx2
    std::uint32_t itemCount() const { return std::uint32_t(items_.size()); }
    /// The items in leaf order (each leaf's contiguous); item order without a tree.
    const std::vector<std::uint32_t>& items() const { return items_; }
    std::uint32_t nodeCount() const; ///< nodes of the binary tree (0 without a tree)
    int depth() const;               ///< levels of the tree: 1 for a single leaf, 0 without one
    /// Bytes of the arrays the queries read: the binary tree, its 4- and 8-wide copies, the
    /// flat boxes and items().
    std::size_t memoryBytes() const;

    /// Queries are const and keep their state on the stack: any number of threads may query one
    /// Bvh at once, but not while build() runs. A copy is deep and independent.
    Bvh();
    Bvh(const Bvh&);
    Bvh(Bvh&&) noexcept;
    Bvh& operator=(const Bvh&);
    Bvh& operator=(Bvh&&) noexcept;
    ~Bvh();

private:
    friend struct bvh_detail::Internals; // the build and the walks (bvh_detail.h)
    BvhLayout layout_ = BvhLayout::DirectLoop;
    BvhIsa isa_ = BvhIsa::Sse2;
    std::vector<BvhNode> nodes_;        ///< Tree: the binary tree, depth first
    std::vector<BvhWideNode<4>> wide4_; ///< Tree: the 4-wide tree the queries walk
    std::vector<BvhWideNode<8>> wide8_; ///< Tree, Avx2, interior root: any-hit's 8-wide tree
    std::vector<BvhFlatGroup> flat_;    ///< Flat: the boxes, four to a group
    std::vector<std::uint32_t> items_;
    std::uint32_t rootLeafItems_ = 0; ///< Tree: the root's item count when it is a leaf, else 0
    int depth_ = 0;
};

} // namespace mc
