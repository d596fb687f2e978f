#include "mc/bvh_detail.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace mc {

namespace {

constexpr int kBins = 16;
/// SAH costs relative to one item test. A node visit (one box test plus the stack work) costs
/// about as much as a triangle test in this tracer.
constexpr double kTraversalCost = 1.0;
constexpr double kItemCost = 1.0;

struct BuildItem {
    Bounds3 box;
    Vec3 centroid;
    std::uint32_t index;
};

/// The nearest float ≤ x (x finite or ±inf).
float floatDown(double x) {
    auto f = static_cast<float>(x);
    return double(f) > x ? std::nextafter(f, -std::numeric_limits<float>::infinity()) : f;
}
/// The nearest float ≥ x.
float floatUp(double x) {
    auto f = static_cast<float>(x);
    return double(f) < x ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
}

struct Split {
    int axis = -1; ///< -1: no split found
    int bin = 0;   ///< items with bin index < bin go to the first child
    double cost = kInfinity;
};

class Builder {
public:
    Builder(std::vector<BuildItem>& items, std::vector<BvhNode>& nodes)
        : items_(items), nodes_(nodes) {}

    int maxDepth() const { return maxDepth_; }

    /// Builds the subtree over items_[begin, end) at the given depth (root: 1); returns its node.
    std::uint32_t build(std::uint32_t begin, std::uint32_t end, int depth) {
        maxDepth_ = std::max(maxDepth_, depth);
        Bounds3 box, centroids;
        for (std::uint32_t i = begin; i < end; ++i) {
            box.extend(items_[i].box);
            centroids.extend(items_[i].centroid);
        }
        auto nodeIndex = std::uint32_t(nodes_.size());
        nodes_.push_back(makeNode(box));
        const std::uint32_t n = end - begin;
        if (n == 1) return makeLeaf(nodeIndex, begin, n);

        // Near the depth bound, median splits only: they finish within 32 more levels.
        const bool sahAllowed = depth < bvh_detail::kMaxDepth - 32;
        Split split = sahAllowed ? findSahSplit(begin, end, box, centroids) : Split{};
        const double leafCost = kItemCost * double(n) * box.surfaceArea();
        if (n <= bvh_detail::kMaxLeafItems && (split.axis < 0 || leafCost <= split.cost))
            return makeLeaf(nodeIndex, begin, n);

        std::uint32_t mid;
        int axis;
        if (split.axis >= 0) {
            axis = split.axis;
            BinMap map(centroids, axis);
            BuildItem* m =
                std::partition(&items_[begin], &items_[0] + end, [&](const BuildItem& it) {
                    return map.bin(it.centroid[axis]) < split.bin;
                });
            mid = std::uint32_t(m - &items_[0]);
        } else {
            // All centroids equal (or too deep for SAH): halve by count along the widest axis.
            axis = centroids.longestAxis();
            mid = begin + n / 2;
            std::nth_element(&items_[begin], &items_[mid], &items_[0] + end,
                             [axis](const BuildItem& a, const BuildItem& b) {
                                 return a.centroid[axis] < b.centroid[axis];
                             });
        }
        build(begin, mid, depth + 1);
        std::uint32_t second = build(mid, end, depth + 1);
        BvhNode& node = nodes_[nodeIndex]; // after the recursion: nodes_ may have moved
        node.offset = second;
        node.count = 0;
        node.axis = std::uint8_t(axis);
        return nodeIndex;
    }

private:
    /// Maps a centroid coordinate to one of kBins equal bins spanning the centroid bounds.
    struct BinMap {
        double lo, scale;
        BinMap(const Bounds3& centroids, int axis)
            : lo(centroids.lo[axis]),
              scale(double(kBins) / (centroids.hi[axis] - centroids.lo[axis])) {}
        int bin(double c) const { return std::min(kBins - 1, int((c - lo) * scale)); }
    };

    Split findSahSplit(std::uint32_t begin, std::uint32_t end, const Bounds3& box,
                       const Bounds3& centroids) const {
        Split best;
        for (int axis = 0; axis < 3; ++axis) {
            // A flat centroid range cannot be split along this axis (and would divide by 0).
            if (!(centroids.hi[axis] > centroids.lo[axis])) continue;
            BinMap map(centroids, axis);
            std::array<Bounds3, kBins> binBox;
            std::array<std::uint32_t, kBins> binCount{};
            for (std::uint32_t i = begin; i < end; ++i) {
                int b = map.bin(items_[i].centroid[axis]);
                binBox[b].extend(items_[i].box);
                ++binCount[b];
            }
            // rightCost[b]: area · count of bins b..kBins-1, swept from the right.
            std::array<double, kBins> rightCost{};
            Bounds3 acc;
            std::uint32_t count = 0;
            for (int b = kBins - 1; b > 0; --b) {
                acc.extend(binBox[b]);
                count += binCount[b];
                rightCost[b] = acc.surfaceArea() * double(count);
            }
            acc = Bounds3();
            count = 0;
            for (int b = 1; b < kBins; ++b) {
                acc.extend(binBox[b - 1]);
                count += binCount[b - 1];
                // Both sides are non-empty: bin 0 holds the lowest centroid, the last bin the
                // highest.
                if (count == 0 || count == end - begin) continue;
                double cost = kTraversalCost * box.surfaceArea() +
                              kItemCost * (acc.surfaceArea() * double(count) + rightCost[b]);
                if (cost < best.cost) best = Split{axis, b, cost};
            }
        }
        return best;
    }

    static BvhNode makeNode(const Bounds3& box) {
        BvhNode node{};
        for (int a = 0; a < 3; ++a) {
            node.lo[a] = floatDown(box.lo[a]);
            node.hi[a] = floatUp(box.hi[a]);
        }
        return node;
    }

    std::uint32_t makeLeaf(std::uint32_t nodeIndex, std::uint32_t begin, std::uint32_t n) {
        nodes_[nodeIndex].offset = begin;
        nodes_[nodeIndex].count = std::uint16_t(n);
        return nodeIndex;
    }

    std::vector<BuildItem>& items_;
    std::vector<BvhNode>& nodes_;
    int maxDepth_ = 0;
};

} // namespace

const char* bvhLayoutName(BvhLayout layout) {
    switch (layout) {
    case BvhLayout::Automatic:
        return "automatic";
    case BvhLayout::DirectLoop:
        return "direct loop";
    case BvhLayout::Flat:
        return "flat";
    case BvhLayout::Tree:
        return "tree";
    }
    return "?";
}

const char* bvhIsaName(BvhIsa isa) {
    switch (isa) {
    case BvhIsa::Automatic:
        return "automatic";
    case BvhIsa::Sse2:
        return "SSE2";
    case BvhIsa::Avx2:
        return "AVX2";
    }
    return "?";
}

Bvh::Bvh() = default;
Bvh::Bvh(const Bvh&) = default;
Bvh::Bvh(Bvh&&) noexcept = default;
Bvh& Bvh::operator=(const Bvh&) = default;
Bvh& Bvh::operator=(Bvh&&) noexcept = default;
Bvh::~Bvh() = default;

std::uint32_t Bvh::nodeCount() const {
    return std::uint32_t(nodes_.size());
}

int Bvh::depth() const {
    return depth_;
}

std::size_t Bvh::memoryBytes() const {
    return nodes_.size() * sizeof(BvhNode) + wide4_.size() * sizeof(Bvh4Node) +
           wide8_.size() * sizeof(Bvh8Node) + flat_.size() * sizeof(BvhFlatGroup) +
           items_.size() * sizeof(std::uint32_t);
}

void Bvh::build(const std::vector<Bounds3>& bounds, BvhLayout layout, BvhIsa isa) {
    const std::size_t n = bounds.size();
    if (layout == BvhLayout::Flat && n > kFlatCapacity)
        throw std::invalid_argument("Bvh: the flat layout holds at most " +
                                    std::to_string(kFlatCapacity) + " items, not " +
                                    std::to_string(n));
    if (isa == BvhIsa::Avx2 && !avx2Supported())
        throw std::invalid_argument("Bvh: BvhIsa::Avx2 needs an x86-64 CPU with AVX2");
    if (isa == BvhIsa::Automatic) isa = avx2Supported() ? BvhIsa::Avx2 : BvhIsa::Sse2;
    if (layout == BvhLayout::Automatic)
        layout = n <= kDirectLoopMaxItems ? BvhLayout::DirectLoop
                 : n <= kFlatMaxItems     ? BvhLayout::Flat
                                          : BvhLayout::Tree;
    if (n == 0) layout = BvhLayout::DirectLoop;
    layout_ = layout;
    isa_ = isa;
    nodes_.clear();
    wide4_.clear();
    wide8_.clear();
    flat_.clear();
    rootLeafItems_ = 0;
    depth_ = 0;
    items_.resize(n);
    for (std::uint32_t i = 0; i < n; ++i)
        items_[i] = i;
    if (layout == BvhLayout::Flat) bvh_detail::Internals::buildFlat(*this, bounds);
    if (layout == BvhLayout::Tree) bvh_detail::Internals::buildTree(*this, bounds);
}

#if MC_BVH_AVX2
namespace {
constexpr std::array<std::array<std::uint8_t, 8>, 256> makePushLanes() {
    std::array<std::array<std::uint8_t, 8>, 256> table{};
    for (int lanes = 0; lanes < 256; ++lanes) {
        int count = 0;
        for (int k = 0; k < 8 && count < 7; ++k)
            if (lanes >> k & 1) table[lanes][count++] = std::uint8_t(k);
        table[lanes][7] = std::uint8_t(count);
    }
    return table;
}
} // namespace
alignas(64) const std::array<std::array<std::uint8_t, 8>, 256> bvh_detail::kPushLanes =
    makePushLanes();
#endif

bool Bvh::avx2Supported() {
#if MC_BVH_AVX2
    // Also checks that the OS saves the AVX registers (XGETBV), not only the CPUID bit.
    static const bool supported = __builtin_cpu_supports("avx2");
    return supported;
#else
    return false;
#endif
}

void bvh_detail::Internals::buildTree(Bvh& bvh, const std::vector<Bounds3>& bounds) {
    std::vector<BuildItem> work(bounds.size());
    for (std::uint32_t i = 0; i < work.size(); ++i)
        work[i] = {bounds[i], bounds[i].centroid(), i};
    bvh.nodes_.reserve(2 * work.size());
    Builder builder(work, bvh.nodes_);
    builder.build(0, std::uint32_t(work.size()), 1);
    bvh.depth_ = builder.maxDepth();
    bvh.nodes_.shrink_to_fit();
    for (std::uint32_t i = 0; i < work.size(); ++i)
        bvh.items_[i] = work[i].index;
    buildWide(bvh);
}

namespace {

double floatBoxArea(const BvhNode& n) {
    double dx = double(n.hi[0]) - n.lo[0], dy = double(n.hi[1]) - n.lo[1],
           dz = double(n.hi[2]) - n.lo[2];
    return dx * dy + dy * dz + dz * dx;
}

template <int Width>
void setLane(BvhWideNode<Width>& wide, int k, const BvhNode& box, std::uint32_t child,
             std::uint32_t count) {
    for (int a = 0; a < 3; ++a) {
        wide.box[a][0][k] = box.lo[a];
        wide.box[a][1][k] = box.hi[a];
    }
    wide.child[k] = child;
    wide.count[k] = count;
}

template <int Width>
BvhWideNode<Width> emptyWideNode() {
    BvhWideNode<Width> n{};
    for (int a = 0; a < 3; ++a)
        for (int k = 0; k < Width; ++k) {
            n.box[a][0][k] = std::numeric_limits<float>::infinity();
            n.box[a][1][k] = -std::numeric_limits<float>::infinity();
        }
    return n;
}

/// Appends the Width-wide node of the subtree at interior `binaryNode` (and, after it, its
/// descendants' nodes, depth first) to `wide`; returns its index.
template <int Width>
std::uint32_t collapse(const std::vector<BvhNode>& nodes, std::uint32_t binaryNode,
                       std::vector<BvhWideNode<Width>>& wide) {
    // Up to Width descendants: open the largest interior one until there are Width or only
    // leaves are left, so the big boxes (the ones most rays enter) are tested together.
    std::uint32_t kids[Width] = {binaryNode + 1, nodes[binaryNode].offset};
    int kidCount = 2;
    while (kidCount < Width) {
        int open = -1;
        for (int k = 0; k < kidCount; ++k)
            if (nodes[kids[k]].count == 0 &&
                (open < 0 || floatBoxArea(nodes[kids[k]]) > floatBoxArea(nodes[kids[open]])))
                open = k;
        if (open < 0) break;
        const std::uint32_t opened = kids[open];
        kids[open] = opened + 1;
        kids[kidCount++] = nodes[opened].offset;
    }
    const auto index = std::uint32_t(wide.size());
    wide.push_back(emptyWideNode<Width>());
    for (int k = 0; k < kidCount; ++k) {
        const BvhNode& kid = nodes[kids[k]];
        // collapse() grows `wide`: index it afresh after the recursion.
        std::uint32_t child = kid.count == 0 ? collapse(nodes, kids[k], wide) : kid.offset;
        setLane(wide[index], k, kid, child, kid.count);
    }
    return index;
}

} // namespace

void bvh_detail::Internals::buildWide(Bvh& bvh) {
    const BvhNode& root = bvh.nodes_[0];
    if (root.count != 0) {
        // A leaf root: its own box in lane 0 of the only 4-wide node, for enterRoot.
        bvh.wide4_.assign(1, emptyWideNode<4>());
        setLane(bvh.wide4_[0], 0, root, root.offset, root.count);
        bvh.rootLeafItems_ = root.count;
        return;
    }
    bvh.wide4_.reserve(bvh.nodes_.size() / 2 + 1);
    collapse(bvh.nodes_, 0, bvh.wide4_);
    bvh.wide4_.shrink_to_fit();
    if (bvh.isa_ == BvhIsa::Avx2) {
        collapse(bvh.nodes_, 0, bvh.wide8_);
        bvh.wide8_.shrink_to_fit();
    }
}

void bvh_detail::Internals::buildFlat(Bvh& bvh, const std::vector<Bounds3>& bounds) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    bvh.flat_.assign((bounds.size() + 3) / 4, BvhFlatGroup{});
    for (std::size_t i = 0; i < 4 * bvh.flat_.size(); ++i) {
        BvhFlatGroup& group = bvh.flat_[i / 4];
        const int lane = int(i % 4);
        if (i >= bounds.size()) { // the unused lanes of the last group
            for (int a = 0; a < 3; ++a) {
                group.box[a][0][lane] = inf;
                group.box[a][1][lane] = -inf;
            }
            continue;
        }
        const Bounds3& b = bounds[i];
        const double pad =
            bvh_detail::kFlatBoxPad * maxComponent(glm::max(absVec(b.lo), absVec(b.hi)));
        for (int a = 0; a < 3; ++a) {
            group.box[a][0][lane] = b.lo[a] - pad;
            group.box[a][1][lane] = b.hi[a] + pad;
        }
    }
}

} // namespace mc
