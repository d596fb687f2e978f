// The BVH's internals: the node layouts its build writes and the walks its queries run, which
// bvh.h declares (its contract). What each choice below gained, measured, is in
// docs/performance.md. Included only by the BVH's own source, Scene's queries (which
// instantiate the walks around the shapes' tests) and the BVH's tests: labs and the autograder
// see bvh.h alone (tests/bvh_detail_includes.sh checks).
//
// The build makes a binary tree with the binned surface area heuristic, flattened into 32-byte
// nodes in depth-first order. Queries walk a 4-wide copy of it (each node: up to four
// children's boxes, collapsed from two levels of the binary tree), so one 4-lane slab test
// decides four boxes and a ray takes about half as many dependent steps from root to leaf.
// With BvhIsa::Avx2, any-hit walks an 8-wide copy instead.
//
// The Flat layout tests all boxes in double precision, two or four per slab test, then the
// items whose boxes the ray enters: none of a tree walk's steps or stack, and none of the float
// test's per-ray set-up.
#pragma once

#include "mc/bvh.h"

#ifdef __SSE2__
#include <emmintrin.h>
#endif

// The AVX2 forms of the queries (BvhIsa::Avx2) are compiled on x86-64 whatever the build's
// target, and chosen at run time where the CPU has AVX2 (Bvh::avx2Supported). They have no
// fused multiply-add (target avx2, not fma), so each lane rounds as the SSE2 code does.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define MC_BVH_AVX2 1
#include <immintrin.h>
#define MC_TARGET_AVX2 __attribute__((target("avx2")))
#else
#define MC_BVH_AVX2 0
#endif

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>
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

/// What queries walk: up to Width children of one node, boxes in structure-of-arrays form
/// (box[axis][0: lo, 1: hi][child]), so a ray tests all of them with one Width-lane slab test
/// per axis. An unused lane has an empty box (lo = +inf, hi = -inf), which every ray misses.
template <int Width>
struct alignas(64) BvhWideNode {
    alignas(16) float box[3][2][Width];
    /// Child k: a node's index into the nodes of this width when count[k] == 0, else a leaf's
    /// first position in Bvh::items() and its item count (1 to bvh_detail::kMaxLeafItems).
    std::uint32_t child[Width];
    std::uint32_t count[Width];
};
using Bvh4Node = BvhWideNode<4>; ///< walked with SSE2 (or its scalar form) by every query
using Bvh8Node = BvhWideNode<8>; ///< walked with AVX2 by any-hit queries (BvhIsa::Avx2)
static_assert(sizeof(Bvh4Node) == 128, "Bvh4Node should be two cache lines");
static_assert(sizeof(Bvh8Node) == 256, "Bvh8Node should be four cache lines");

/// Four items' boxes of the Flat layout, box[axis][0: lo, 1: hi][lane], in double: the test
/// needs no per-ray rounding set-up, and it culls what float cannot tell apart (the light a
/// shadow segment stops 1e-7 short of). Each box is widened by kFlatBoxPad of its largest
/// coordinate, as a shape's own test may report a hit a few ulps outside its exact box (a
/// ray grazing a sphere's top parallel to an axis, where no slack on t can help); the tree
/// gets that margin from rounding its boxes out to float. An unused lane has an empty box
/// (lo = +inf, hi = -inf).
struct alignas(32) BvhFlatGroup {
    double box[3][2][4];
};

namespace bvh_detail {

/// Items a leaf may hold at most when the SAH prefers a leaf to a split.
constexpr std::uint32_t kMaxLeafItems = 8;
/// Depth bound: the traversal stack is a fixed array of this size. The build falls back to
/// median splits below depth kMaxDepth - 32, so it never goes deeper (median splits reach
/// a single item within 32 levels for any item count that fits in 32 bits).
constexpr int kMaxDepth = 64;
/// Relative widening of tMax in box tests: far above the rounding of any item's t (a few
/// ulps), far below any distance that matters for the number of boxes visited.
constexpr double kTMaxSlack = 1.0 + 0x1p-30;
/// Relative widening of a box's exit distance in the float slab test: each distance is
/// off by at most 3 float roundings (1/d to float, the difference, the product) ≈ 2e-7, so
/// a box whose true entry is at most its exit always passes; 2^-18 leaves a 20x margin.
constexpr float kFloatExitSlack = 1.0f + 0x1p-18f;
/// Relative widening of an exit distance computed in double: covers the rounding of its
/// three operations (1/d, the difference, the product), as Bounds3::hit.
constexpr double kDoubleExitSlack = 1.0 + 2.0 * gamma(3);
/// Widening of a Flat box, relative to its largest coordinate: far above a shape test's rounding
/// (a few ulps), far below a shadow segment's gap to its target (kShadowEpsilon).
constexpr double kFlatBoxPad = 0x1p-40;

/// The nearest float ≥ x (x finite or ±inf), and ≤ x; inline, as they run once per query.
inline float floatUp(double x) {
    // Branch-free (the rounding direction is random, so a branch would be mispredicted half
    // the time): one ulp towards +inf when the conversion rounded down. f + 0 turns -0 into +0,
    // whose next float up is the smallest subnormal; f < x rules out f = +inf.
    const float f = static_cast<float>(x) + 0.0f;
    std::int32_t bits;
    std::memcpy(&bits, &f, sizeof bits);
    const std::int32_t towardsUp = f < 0.0f ? -1 : 1;
    bits += double(f) < x ? towardsUp : 0;
    float up;
    std::memcpy(&up, &bits, sizeof bits);
    return up;
}

inline float floatDown(double x) {
    return -floatUp(-x);
}

/// Which of a box's planes along `axis` a ray enters by (0: lo, 1: hi) and leaves by, for
/// RayBoxTest::signs = `signs`.
constexpr int nearSide(int signs, int axis) {
    return (signs >> axis) & 1;
}

constexpr int farSide(int signs, int axis) {
    return 1 - nearSide(signs, axis);
}

/// Per-ray constants of the slab test, computed once per query. The test runs in float on
/// the float boxes, with every rounding pushed the conservative way: the origin is rounded
/// per axis towards the box for the entry plane and away for the exit plane, and the exit
/// distance is widened by kFloatExitSlack. Distances are in units of d / max|d_i|, so they
/// stay in float's normal range for any |d|. What is left uncovered is a ray passing
/// within ~1e-38 (float's subnormal range) of a box's corner, far below any scene's scale.
///
/// Float resolves distances only to ~1e-7 of the distance and of the origin's coordinates:
/// coarser than a shadow segment's gap to the surface it aims at (kShadowEpsilon) and than
/// a spawned ray's offset from the surface it leaves. So a leaf that the float test passes
/// with entry and exit (or limit) within that error of each other is re-tested in double
/// (refineLeaves) before its items are: the segment's target and the ray's own flat
/// primitive are then culled as a double test culls them.
struct RayBoxTest {
    alignas(16) float oNear[3][4], oFar[3][4], invDir[3][4];
    /// Bit a set when d_a is negative (-0.0 included): the entry plane along axis a is then
    /// the box's hi, else its lo. The traversal is compiled once per value (Signs below),
    /// so the planes are picked by constant offsets, with no per-ray index arithmetic.
    int signs = 0;
    /// How far the rounding of the origin to float can move an entry or exit distance
    /// (axes nearly parallel to the ray left out: they would make every box undecided).
    float originError = 0.0f;
    Vec3 o, invDirD;     ///< for the double re-test
    double tScale = 0.0; ///< max|d_i|: a t along the ray is tScale·t in the float test's units

    explicit RayBoxTest(const Ray& ray)
        : o(ray.o), invDirD(1.0 / ray.d.x, 1.0 / ray.d.y, 1.0 / ray.d.z) {
        // Plain comparisons, not std::fmax: a library call per ray shows in the timings.
        const Vec3 dAbs = absVec(ray.d);
        tScale = dAbs.x > dAbs.y ? dAbs.x : dAbs.y;
        tScale = dAbs.z > tScale ? dAbs.z : tScale;
#ifdef __SSE2__
        setUpSse2();
#else
        for (int a = 0; a < 3; ++a) {
            // From 1/d, not d: a -0.0 component gives -inf and must count as negative.
            const bool negative = invDirD[a] < 0.0;
            signs |= int(negative) << a;
            const auto inv = float(tScale * invDirD[a]); // may overflow to ±inf: harmless
            const float near = negative ? floatDown(ray.o[a]) : floatUp(ray.o[a]);
            const float far = negative ? floatUp(ray.o[a]) : floatDown(ray.o[a]);
            const float invAbs = std::fabs(inv);
            const float error = 0x1p-22f * std::fabs(float(ray.o[a])) * invAbs;
            if (invAbs <= 1024.0f && error > originError) originError = error;
            for (int k = 0; k < 4; ++k) {
                oNear[a][k] = near;
                oFar[a][k] = far;
                invDir[a][k] = inv;
            }
        }
#endif
    }

#ifdef __SSE2__
    /// The loop of the scalar constructor (the #else branch above) for the three axes at
    /// once, lane a for axis a (lane 3 is unused): the same values, bit for bit. The set-up
    /// is a large part of a short query's cost.
    void setUpSse2() {
        const __m128d oXY = _mm_loadu_pd(&o.x), oZ = _mm_set_sd(o.z);
        const __m128d minus0 = _mm_set1_pd(-0.0);
        const __m128 up = floatUp4(oXY, oZ);
        // floatDown(x) = -floatUp(-x), as in the scalar code (it decides the sign of zero).
        const __m128 down = _mm_xor_ps(floatUp4(_mm_xor_pd(oXY, minus0), _mm_xor_pd(oZ, minus0)),
                                       _mm_set1_ps(-0.0f));
        const __m128d invXY = _mm_loadu_pd(&invDirD.x), invZ = _mm_set_sd(invDirD.z);
        const __m128d zero = _mm_setzero_pd();
        const __m128 negative = packMasks(_mm_cmplt_pd(invXY, zero), _mm_cmplt_pd(invZ, zero));
        signs = _mm_movemask_ps(negative) & 7;
        const __m128d scale = _mm_set1_pd(tScale);
        const __m128 inv = _mm_movelh_ps(_mm_cvtpd_ps(_mm_mul_pd(scale, invXY)),
                                         _mm_cvtpd_ps(_mm_mul_pd(scale, invZ)));
        const __m128 near = _mm_or_ps(_mm_and_ps(negative, down), _mm_andnot_ps(negative, up));
        const __m128 far = _mm_or_ps(_mm_and_ps(negative, up), _mm_andnot_ps(negative, down));
        // The origin's rounding error, over the axes with |inv| ≤ 1024 (lane 3 gives 0).
        const __m128 absMask = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff));
        const __m128 oFloat = _mm_movelh_ps(_mm_cvtpd_ps(oXY), _mm_cvtpd_ps(oZ));
        const __m128 invAbs = _mm_and_ps(inv, absMask);
        const __m128 error = _mm_and_ps(
            _mm_mul_ps(_mm_mul_ps(_mm_set1_ps(0x1p-22f), _mm_and_ps(oFloat, absMask)), invAbs),
            _mm_cmple_ps(invAbs, _mm_set1_ps(1024.0f)));
        const __m128 maxYZX = _mm_max_ps(error, _mm_shuffle_ps(error, error, 0xc9));
        originError = _mm_cvtss_f32(
            _mm_max_ss(maxYZX, _mm_shuffle_ps(error, error, 0xd2))); // max of lanes 0, 1, 2
        broadcast(near, oNear);
        broadcast(far, oFar);
        broadcast(inv, invDir);
    }
    /// floatUp of (xy.x, xy.y, z.x) in lanes 0-2, as the scalar floatUp computes it.
    static __m128 floatUp4(__m128d xy, __m128d z) {
        const __m128 f =
            _mm_add_ps(_mm_movelh_ps(_mm_cvtpd_ps(xy), _mm_cvtpd_ps(z)), _mm_setzero_ps());
        const __m128 roundedDown = packMasks(_mm_cmplt_pd(_mm_cvtps_pd(f), xy),
                                             _mm_cmplt_pd(_mm_cvtps_pd(_mm_movehl_ps(f, f)), z));
        // One ulp towards +inf: bits - 1 for a negative f, bits + 1 otherwise.
        const __m128i towardsUp =
            _mm_or_si128(_mm_castps_si128(_mm_cmplt_ps(f, _mm_setzero_ps())), _mm_set1_epi32(1));
        const __m128i step = _mm_and_si128(_mm_castps_si128(roundedDown), towardsUp);
        return _mm_castsi128_ps(_mm_add_epi32(_mm_castps_si128(f), step));
    }
    /// Two pairs of 64-bit lane masks as four 32-bit lane masks.
    static __m128 packMasks(__m128d lo, __m128d hi) {
        return _mm_shuffle_ps(_mm_castpd_ps(lo), _mm_castpd_ps(hi), _MM_SHUFFLE(2, 0, 2, 0));
    }
    static void broadcast(__m128 v, float out[3][4]) {
        _mm_store_ps(out[0], _mm_shuffle_ps(v, v, 0x00));
        _mm_store_ps(out[1], _mm_shuffle_ps(v, v, 0x55));
        _mm_store_ps(out[2], _mm_shuffle_ps(v, v, 0xaa));
    }
#endif

    /// The float form of a ray-parameter limit: rounded up and widened by kTMaxSlack, as
    /// the items' own tests round their t too, and an item whose computed t is just below
    /// tMax (a coplanar neighbour of the current hit, a hit at the segment's end) must be
    /// visited, or the BVH would give another answer than a loop over all items.
    float limit(double tMax) const {
        return floatUp(tMax * tScale * kTMaxSlack);
    }

    /// Which children of `node` the ray enters within [0, tLimit] (tLimit from limit()):
    /// bit k for child k, whose approximate entry distance goes to tEntry[k]; bit k of
    /// `nearLimit` when child k's entry and exit are too close for float to tell. NaN (0·inf:
    /// on a slab plane, direction parallel to it) leaves the running entry and exit as they
    /// are. The signs of the distances are exact, so a box behind the origin stays culled.
    /// The SSE path and the scalar one compute the same values, so the traversal order,
    /// hence the hit reported on an exact tie, is the same on every machine.
    template <int Signs>
    int hits(const Bvh4Node& node, float tLimit, float tEntry[4], int& nearLimit) const {
#ifdef __SSE2__
        __m128 t0 = _mm_setzero_ps(), t1 = _mm_set1_ps(tLimit);
        for (int a = 0; a < 3; ++a) {
            const __m128 inv = _mm_load_ps(invDir[a]);
            const __m128 tNear = _mm_mul_ps(
                _mm_sub_ps(_mm_load_ps(node.box[a][nearSide(Signs, a)]), _mm_load_ps(oNear[a])),
                inv);
            const __m128 tFar = _mm_mul_ps(
                _mm_sub_ps(_mm_load_ps(node.box[a][farSide(Signs, a)]), _mm_load_ps(oFar[a])), inv);
            // maxps / minps return the second operand when either is NaN.
            t0 = _mm_max_ps(tNear, t0);
            t1 = _mm_min_ps(tFar, t1);
        }
        _mm_storeu_ps(tEntry, t0);
        const __m128 entryWidened =
            _mm_add_ps(_mm_mul_ps(t0, _mm_set1_ps(kFloatExitSlack * kFloatExitSlack)),
                       _mm_set1_ps(originError));
        nearLimit = _mm_movemask_ps(_mm_cmpge_ps(entryWidened, t1));
        return _mm_movemask_ps(_mm_cmple_ps(t0, _mm_mul_ps(t1, _mm_set1_ps(kFloatExitSlack))));
#else
        float t0[4] = {0.0f, 0.0f, 0.0f, 0.0f}, t1[4] = {tLimit, tLimit, tLimit, tLimit};
        for (int a = 0; a < 3; ++a) {
            for (int k = 0; k < 4; ++k) {
                float tNear = (node.box[a][nearSide(Signs, a)][k] - oNear[a][k]) * invDir[a][k];
                float tFar = (node.box[a][farSide(Signs, a)][k] - oFar[a][k]) * invDir[a][k];
                t0[k] = tNear > t0[k] ? tNear : t0[k]; // as maxps: t0 when tNear is NaN
                t1[k] = tFar < t1[k] ? tFar : t1[k];
            }
        }
        int mask = 0;
        nearLimit = 0;
        for (int k = 0; k < 4; ++k) {
            tEntry[k] = t0[k];
            if (t0[k] <= t1[k] * kFloatExitSlack) mask |= 1 << k;
            if (t0[k] * (kFloatExitSlack * kFloatExitSlack) + originError >= t1[k])
                nearLimit |= 1 << k;
        }
        return mask;
#endif
    }

    /// `mask` from hits() without the leaf children among `nearLimit` (entry and exit, by
    /// the float test, too close to tell) that a double test as Bounds3::hit shows the
    /// ray does not reach before tMax.
    template <int Signs>
    int refineLeaves(const Bvh4Node& node, int mask, int nearLimit, double tMax) const {
        for (int m = mask & nearLimit; m != 0; m &= m - 1) {
            const int k = __builtin_ctz(unsigned(m));
            if (node.count[k] != 0 && !reachesInDouble<Signs>(node, k, tMax)) mask &= ~(1 << k);
        }
        return mask;
    }
    template <int Signs>
    bool reachesInDouble(const Bvh4Node& node, int k, double tMax) const {
#ifdef __SSE2__
        constexpr int nearX = nearSide(Signs, 0), nearY = nearSide(Signs, 1),
                      nearZ = nearSide(Signs, 2);
        // The scalar loop below with x, y in two lanes: the same entry and exit, so the
        // same answer (a NaN distance is skipped in either: max/min return the running
        // value then).
        const auto boxXY = [&](int side0, int side1) {
            return _mm_cvtps_pd(_mm_unpacklo_ps(_mm_load_ss(&node.box[0][side0][k]),
                                                _mm_load_ss(&node.box[1][side1][k])));
        };
        const auto boxZ = [&](int side) {
            return _mm_cvtss_sd(_mm_setzero_pd(), _mm_load_ss(&node.box[2][side][k]));
        };
        const __m128d oXY = _mm_loadu_pd(&o.x), oZ = _mm_load_sd(&o.z);
        const __m128d invXY = _mm_loadu_pd(&invDirD.x), invZ = _mm_load_sd(&invDirD.z);
        const __m128d slack = _mm_set1_pd(kDoubleExitSlack);
        const __m128d zero = _mm_setzero_pd(), limit = _mm_set1_pd(tMax * kTMaxSlack);
        const __m128d tNearXY = _mm_mul_pd(_mm_sub_pd(boxXY(nearX, nearY), oXY), invXY);
        const __m128d tNearZ = _mm_mul_sd(_mm_sub_sd(boxZ(nearZ), oZ), invZ);
        const __m128d farXY =
            _mm_mul_pd(_mm_mul_pd(_mm_sub_pd(boxXY(1 - nearX, 1 - nearY), oXY), invXY), slack);
        const __m128d farZ = _mm_mul_sd(_mm_mul_sd(_mm_sub_sd(boxZ(1 - nearZ), oZ), invZ), slack);
        const __m128d t0XY = _mm_max_pd(tNearXY, zero), t1XY = _mm_min_pd(farXY, limit);
        const __m128d t0 =
            _mm_max_sd(t0XY, _mm_max_sd(_mm_unpackhi_pd(t0XY, t0XY), _mm_max_sd(tNearZ, zero)));
        const __m128d t1 =
            _mm_min_sd(t1XY, _mm_min_sd(_mm_unpackhi_pd(t1XY, t1XY), _mm_min_sd(farZ, limit)));
        return _mm_comile_sd(t0, t1) != 0;
#else
        double t0 = 0.0, t1 = tMax * kTMaxSlack;
        for (int a = 0; a < 3; ++a) {
            double tNear = (double(node.box[a][nearSide(Signs, a)][k]) - o[a]) * invDirD[a];
            double tFar =
                (double(node.box[a][farSide(Signs, a)][k]) - o[a]) * invDirD[a] * kDoubleExitSlack;
            t0 = tNear > t0 ? tNear : t0;
            t1 = tFar < t1 ? tFar : t1;
        }
        return t0 <= t1;
#endif
    }
};

/// A node as the traversal sees it: a 4-wide node, or a leaf's items.
struct NodeRef {
    std::uint32_t index; ///< 4-wide node index (count == 0) or first position in items_
    std::uint32_t count;
};
struct StackEntry {
    NodeRef node;
    float tEntry;
};

/// Each step pushes at most 3 children; a 4-wide level spans at least one binary level.
/// One entry more: any-hit writes all four lanes of a step, one past its last push.
constexpr int kStackSize = 3 * kMaxDepth + 1;
#if MC_BVH_AVX2
/// A RayBoxTest's constants broadcast to eight lanes, for the 8-wide walk: built once per
/// query, read from registers or the stack frame at each step, not rebuilt from the
/// RayBoxTest.
struct RayBoxTest8 {
    __m256 oNear[3], oFar[3], invDir[3], tLimit;
    MC_TARGET_AVX2 RayBoxTest8(const RayBoxTest& box, float limit) {
        for (int a = 0; a < 3; ++a) {
            oNear[a] = _mm256_set1_ps(box.oNear[a][0]);
            oFar[a] = _mm256_set1_ps(box.oFar[a][0]);
            invDir[a] = _mm256_set1_ps(box.invDir[a][0]);
        }
        tLimit = _mm256_set1_ps(limit);
    }
    /// RayBoxTest::hits() for the eight children of an 8-wide node (bit k for child k),
    /// with the same arithmetic in each lane, hence the same answer per box. Neither entry
    /// distances (any-hit needs no order) nor the near-limit mask: see anyHitWideSigned.
    template <int Signs>
    MC_TARGET_AVX2 int hits(const Bvh8Node& node) const {
        __m256 t0 = _mm256_setzero_ps(), t1 = tLimit;
        for (int a = 0; a < 3; ++a) {
            const __m256 tNear = _mm256_mul_ps(
                _mm256_sub_ps(_mm256_load_ps(node.box[a][nearSide(Signs, a)]), oNear[a]),
                invDir[a]);
            const __m256 tFar = _mm256_mul_ps(
                _mm256_sub_ps(_mm256_load_ps(node.box[a][farSide(Signs, a)]), oFar[a]), invDir[a]);
            // vmaxps / vminps return the second operand when either is NaN, as maxps.
            t0 = _mm256_max_ps(tNear, t0);
            t1 = _mm256_min_ps(tFar, t1);
        }
        return _mm256_movemask_ps(
            _mm256_cmp_ps(t0, _mm256_mul_ps(t1, _mm256_set1_ps(kFloatExitSlack)), _CMP_LE_OQ));
    }
};

/// Bit k set when child k of `node` is a leaf.
MC_TARGET_AVX2 inline int leafLanes(const Bvh8Node& node) {
    const __m256i count = _mm256_load_si256(reinterpret_cast<const __m256i*>(node.count));
    return ~_mm256_movemask_ps(
               _mm256_castsi256_ps(_mm256_cmpeq_epi32(count, _mm256_setzero_si256()))) &
           0xff;
}

/// Lanes in order and their count, for each set of lanes: see pushLanes.
extern const std::array<std::array<std::uint8_t, 8>, 256> kPushLanes;

/// Pushes the children of `node` in the lanes of `lanes` (at most 7 lanes) onto `stack`
/// in one store: kPushLanes[lanes] holds the lanes in order in bytes 0-6, their count in
/// byte 7. Eight entries are written from `top`, at most 7 of them pushed.
MC_TARGET_AVX2 inline void pushLanes(const Bvh8Node& node, int lanes, std::uint32_t* stack,
                                     int& top) {
    const __m256i children = _mm256_load_si256(reinterpret_cast<const __m256i*>(node.child));
    const __m256i order = _mm256_cvtepu8_epi32(
        _mm_loadl_epi64(reinterpret_cast<const __m128i*>(kPushLanes[lanes].data())));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(stack + top),
                        _mm256_permutevar8x32_epi32(children, order));
    top += kPushLanes[lanes][7];
}

/// A step pushes at most 7 children; an 8-wide level spans at least one binary level.
/// One entry more for the write past the last push.
constexpr int kWideStackSize = 7 * kMaxDepth + 1;
#endif

/// The double slab test of the Flat layout, per ray: the origin and 1/d.
struct FlatRay {
    Vec3 o, invDir;
    int entrySide[3]; ///< per axis, the plane (0: lo, 1: hi) the ray enters a box by
    explicit FlatRay(const Ray& ray)
        : o(ray.o), invDir(1.0 / ray.d.x, 1.0 / ray.d.y, 1.0 / ray.d.z) {
        for (int a = 0; a < 3; ++a)
            entrySide[a] = int(invDir[a] < 0.0); // from 1/d: -0.0 counts as negative
    }
    /// RayBoxTest::signs for this ray.
    int signs() const { return entrySide[0] | entrySide[1] << 1 | entrySide[2] << 2; }
    /// Which of the group's boxes the ray enters within [0, limit]: bit k for lane k, whose
    /// entry distance goes to tEntry[k]; `entry(axis)` gives the plane the ray enters by.
    /// The exit is widened by the rounding of its three operations (as Bounds3::hit); NaN
    /// (0·inf on a slab plane) leaves the running entry and exit as they are. Closest hit
    /// passes the planes of a compiled sign pattern, any-hit entrySide: where a direction's
    /// sign pattern varies from ray to ray, that costs fewer instructions than a jump to
    /// one of eight compiled forms.
    template <class EntrySide>
    int hits(const BvhFlatGroup& group, double limit, double tEntry[4], EntrySide entry) const {
        const int low = slab2(group, 0, limit, tEntry, entry);
        return low | slab2(group, 2, limit, tEntry + 2, entry) << 2;
    }
    /// hits() for lanes `first` and first + 1 (bits 0 and 1).
    template <class EntrySide>
    int slab2(const BvhFlatGroup& group, int first, double limit, double tEntry[2],
              EntrySide entry) const;
    /// The entry planes of sign pattern Signs.
    template <int Signs>
    struct Planes {
        constexpr int operator()(int axis) const { return nearSide(Signs, axis); }
    };
    /// The entry planes of this ray, by value: a query's loop keeps them in registers.
    struct RayPlanes {
        int side[3];
        int operator()(int axis) const { return side[axis]; }
    };
    RayPlanes planes() const { return {{entrySide[0], entrySide[1], entrySide[2]}}; }
};

#if MC_BVH_AVX2
/// A FlatRay's origin and 1/d broadcast to four lanes, for the AVX2 queries: built once
/// per query, read from registers or the stack frame at each group, not rebuilt from the
/// FlatRay.
struct FlatRayAvx2 {
    __m256d o[3], invDir[3];
    MC_TARGET_AVX2 explicit FlatRayAvx2(const FlatRay& ray) {
        for (int a = 0; a < 3; ++a) {
            o[a] = _mm256_set1_pd(ray.o[a]);
            invDir[a] = _mm256_set1_pd(ray.invDir[a]);
        }
    }
    /// FlatRay::hits() with the four lanes in one register: the same operations per lane,
    /// hence the same bits.
    template <class EntrySide>
    MC_TARGET_AVX2 int hits(const BvhFlatGroup& group, double limit, double tEntry[4],
                            EntrySide entry) const;
};
#endif

/// The boxes a closest-hit query over the Flat layout enters, kept sorted by entry distance.
struct FlatCandidates {
    struct Candidate {
        double tEntry;
        std::uint32_t position;
    };
    Candidate candidate[Bvh::kFlatCapacity];
    int count = 0;
    /// Inserts lanes `mask` of group g (entry distances tEntry) after any equal entry.
    void add(std::uint32_t g, int mask, const double tEntry[4]) {
        for (; mask != 0; mask &= mask - 1) {
            const int k = __builtin_ctz(unsigned(mask));
            int j = count++;
            for (; j > 0 && candidate[j - 1].tEntry > tEntry[k]; --j)
                candidate[j] = candidate[j - 1];
            candidate[j] = {tEntry[k], 4 * g + std::uint32_t(k)};
        }
    }
    /// Tests them nearest entry first, as closestHit() does: a box entered beyond the
    /// nearest hit so far holds no nearer one.
    template <class Test>
    double testNearestFirst(double tMax, Test& test, std::uint32_t& hitPosition) const {
        for (int j = 0; j < count && candidate[j].tEntry <= tMax * kTMaxSlack; ++j) {
            const double t = test(candidate[j].position, tMax);
            if (t < tMax) {
                tMax = t;
                hitPosition = candidate[j].position;
            }
        }
        return tMax;
    }
};

/// f(std::integral_constant<int, signs>{}): a run-time sign pattern to a compile-time one.
template <class F>
auto withSigns(int signs, F&& f) {
    using std::integral_constant;
    switch (signs) {
    case 0:
        return f(integral_constant<int, 0>{});
    case 1:
        return f(integral_constant<int, 1>{});
    case 2:
        return f(integral_constant<int, 2>{});
    case 3:
        return f(integral_constant<int, 3>{});
    case 4:
        return f(integral_constant<int, 4>{});
    case 5:
        return f(integral_constant<int, 5>{});
    case 6:
        return f(integral_constant<int, 6>{});
    default:
        return f(integral_constant<int, 7>{});
    }
}

template <class EntrySide>
int FlatRay::slab2(const BvhFlatGroup& group, int first, double limit, double tEntry[2],
                   EntrySide entry) const {
#ifdef __SSE2__
    __m128d t0 = _mm_setzero_pd(), t1 = _mm_set1_pd(limit);
    for (int a = 0; a < 3; ++a) {
        const __m128d origin = _mm_set1_pd(o[a]), inv = _mm_set1_pd(invDir[a]);
        const __m128d tNear =
            _mm_mul_pd(_mm_sub_pd(_mm_load_pd(&group.box[a][entry(a)][first]), origin), inv);
        const __m128d tFar = _mm_mul_pd(
            _mm_mul_pd(_mm_sub_pd(_mm_load_pd(&group.box[a][1 - entry(a)][first]), origin), inv),
            _mm_set1_pd(kDoubleExitSlack));
        // maxpd / minpd return the second operand when either is NaN.
        t0 = _mm_max_pd(tNear, t0);
        t1 = _mm_min_pd(tFar, t1);
    }
    _mm_storeu_pd(tEntry, t0);
    return _mm_movemask_pd(_mm_cmple_pd(t0, t1));
#else
    int mask = 0;
    for (int k = 0; k < 2; ++k) {
        double t0 = 0.0, t1 = limit;
        for (int a = 0; a < 3; ++a) {
            const double tNear = (group.box[a][entry(a)][first + k] - o[a]) * invDir[a];
            const double tFar =
                (group.box[a][1 - entry(a)][first + k] - o[a]) * invDir[a] * kDoubleExitSlack;
            t0 = tNear > t0 ? tNear : t0; // as maxpd: t0 when tNear is NaN
            t1 = tFar < t1 ? tFar : t1;
        }
        tEntry[k] = t0;
        if (t0 <= t1) mask |= 1 << k;
    }
    return mask;
#endif
}

#if MC_BVH_AVX2
template <class EntrySide>
int FlatRayAvx2::hits(const BvhFlatGroup& group, double limit, double tEntry[4],
                      EntrySide entry) const {
    __m256d t0 = _mm256_setzero_pd(), t1 = _mm256_set1_pd(limit);
    for (int a = 0; a < 3; ++a) {
        const __m256d tNear =
            _mm256_mul_pd(_mm256_sub_pd(_mm256_load_pd(group.box[a][entry(a)]), o[a]), invDir[a]);
        const __m256d tFar = _mm256_mul_pd(
            _mm256_mul_pd(_mm256_sub_pd(_mm256_load_pd(group.box[a][1 - entry(a)]), o[a]),
                          invDir[a]),
            _mm256_set1_pd(kDoubleExitSlack));
        // vmaxpd / vminpd return the second operand when either is NaN, as maxpd.
        t0 = _mm256_max_pd(tNear, t0);
        t1 = _mm256_min_pd(tFar, t1);
    }
    _mm256_storeu_pd(tEntry, t0);
    return _mm256_movemask_pd(_mm256_cmp_pd(t0, t1, _CMP_LE_OQ));
}

/// What the build and the walks see of a Bvh (its friend): its arrays, and the walks over them.
struct Internals {
    /// The binary tree, depth first (empty without a tree): what the reference walk
    /// (bvh_reference.h) and the structure tests read.
    static const std::vector<BvhNode>& nodes(const Bvh& bvh) { return bvh.nodes_; }

    /// Tests a root that is a leaf against its box, which the build puts in lane 0 of
    /// wide4_[0], the only 4-wide node then (the others hold children's boxes). An interior
    /// root's box is not tested: queries start at its 4-wide node, whose
    /// children lie inside it, so testing theirs culls every ray the root's box would, at the
    /// same cost for a ray that misses the root and one step less for all others.
    template <int Signs>
    static bool enterRoot(const Bvh& bvh, const RayBoxTest& box, float tLimit, double tMax,
                          NodeRef& root);
    /// The traversals, compiled for each value of RayBoxTest::signs (0-7). Closest hit is kept
    /// out of line: inlined, its eight forms made one large function of Scene::intersect whose
    /// code ran camera rays slower for about as many instructions.
    template <int Signs, class Test>
    __attribute__((noinline)) static double closestHitSigned(const Bvh& bvh, const RayBoxTest& box,
                                                             double tMax, Test& test,
                                                             std::uint32_t& hitPosition);
    template <int Signs, class Blocks>
    static bool anyHitSigned(const Bvh& bvh, const RayBoxTest& box, double tMax, Blocks& blocks);
#if MC_BVH_AVX2
    /// Any-hit over the 8-wide tree (Avx2, a tree with an interior root).
    template <int Signs, class Blocks>
    MC_TARGET_AVX2 static bool anyHitWideSigned(const Bvh& bvh, const RayBoxTest& box, double tMax,
                                                Blocks& blocks);
#endif
    /// The Flat layout's queries, in SSE2 (or scalar) and in AVX2 (isa() == Avx2).
    template <int Signs, class Test>
    static double closestHitFlat(const Bvh& bvh, const FlatRay& flatRay, double tMax, Test& test,
                                 std::uint32_t& hitPosition);
    template <class Blocks>
    static bool anyHitFlat(const Bvh& bvh, const FlatRay& flatRay, double tMax, Blocks& blocks);
#if MC_BVH_AVX2
    template <int Signs, class Test>
    MC_TARGET_AVX2 static double closestHitFlatAvx2(const Bvh& bvh, const FlatRay& flatRay,
                                                    double tMax, Test& test,
                                                    std::uint32_t& hitPosition);
    template <class Blocks>
    MC_TARGET_AVX2 static bool anyHitFlatAvx2(const Bvh& bvh, const FlatRay& flatRay, double tMax,
                                              Blocks& blocks);
#endif
    static void buildTree(Bvh& bvh, const std::vector<Bounds3>& bounds);
    static void buildWide(Bvh& bvh);
    static void buildFlat(Bvh& bvh, const std::vector<Bounds3>& bounds);
};

template <int Signs>
bool Internals::enterRoot(const Bvh& bvh, const RayBoxTest& box, float tLimit, double tMax,
                          NodeRef& root) {
    float tEntry[4];
    int nearLimit;
    int mask = box.hits<Signs>(bvh.wide4_[0], tLimit, tEntry, nearLimit);
    if (mask & nearLimit) mask = box.refineLeaves<Signs>(bvh.wide4_[0], mask, nearLimit, tMax);
    if (!(mask & 1)) return false;
    root = {bvh.wide4_[0].child[0], bvh.wide4_[0].count[0]};
    return true;
}

template <int Signs, class Test>
double Internals::closestHitFlat(const Bvh& bvh, const FlatRay& flatRay, double tMax, Test& test,
                                 std::uint32_t& hitPosition) {
    FlatCandidates candidates;
    const double limit = tMax * kTMaxSlack;
    for (std::uint32_t g = 0, end = std::uint32_t(bvh.flat_.size()); g < end; ++g) {
        double tEntry[4];
        candidates.add(g, flatRay.hits(bvh.flat_[g], limit, tEntry, FlatRay::Planes<Signs>{}),
                       tEntry);
    }
    return candidates.testNearestFirst(tMax, test, hitPosition);
}

template <class Blocks>
bool Internals::anyHitFlat(const Bvh& bvh, const FlatRay& flatRay, double tMax, Blocks& blocks) {
    const FlatRay::RayPlanes planes = flatRay.planes();
    const double limit = tMax * kTMaxSlack;
    for (std::uint32_t g = 0, end = std::uint32_t(bvh.flat_.size()); g < end; ++g) {
        double tEntry[4];
        for (int mask = flatRay.hits(bvh.flat_[g], limit, tEntry, planes); mask != 0;
             mask &= mask - 1)
            if (blocks(4 * g + std::uint32_t(__builtin_ctz(unsigned(mask))))) return true;
    }
    return false;
}

// The two loops above with FlatRayAvx2::hits: a function compiled for AVX2 cannot share a loop
// with one that is not, as the box test must be inlined into it.
template <int Signs, class Test>
double Internals::closestHitFlatAvx2(const Bvh& bvh, const FlatRay& flatRay, double tMax,
                                     Test& test, std::uint32_t& hitPosition) {
    FlatCandidates candidates;
    const FlatRayAvx2 wide(flatRay);
    const double limit = tMax * kTMaxSlack;
    for (std::uint32_t g = 0, end = std::uint32_t(bvh.flat_.size()); g < end; ++g) {
        double tEntry[4];
        candidates.add(g, wide.hits(bvh.flat_[g], limit, tEntry, FlatRay::Planes<Signs>{}), tEntry);
    }
    return candidates.testNearestFirst(tMax, test, hitPosition);
}

template <class Blocks>
bool Internals::anyHitFlatAvx2(const Bvh& bvh, const FlatRay& flatRay, double tMax,
                               Blocks& blocks) {
    const FlatRayAvx2 wide(flatRay);
    const FlatRay::RayPlanes planes = flatRay.planes();
    const double limit = tMax * kTMaxSlack;
    for (std::uint32_t g = 0, end = std::uint32_t(bvh.flat_.size()); g < end; ++g) {
        double tEntry[4];
        for (int mask = wide.hits(bvh.flat_[g], limit, tEntry, planes); mask != 0; mask &= mask - 1)
            if (blocks(4 * g + std::uint32_t(__builtin_ctz(unsigned(mask))))) return true;
    }
    return false;
}
#endif

template <int Signs, class Test>
double Internals::closestHitSigned(const Bvh& bvh, const RayBoxTest& box, double tMax, Test& test,
                                   std::uint32_t& hitPosition) {
    float tLimit = box.limit(tMax);
    NodeRef node{0, bvh.rootLeafItems_};
    if (node.count != 0 && !enterRoot<Signs>(bvh, box, tLimit, tMax, node)) return tMax;
    // All children's boxes are tested at their parent: the nearest hit child is visited next,
    // the others are pushed, farthest first, with their entry distances, and skipped when
    // popped if a hit nearer than that entry has been found by then.
    StackEntry stack[kStackSize];
    int top = 0;
    for (;;) {
        if (node.count == 0) {
            const Bvh4Node& n = bvh.wide4_[node.index];
            float tEntry[4];
            int nearLimit;
            int mask = box.hits<Signs>(n, tLimit, tEntry, nearLimit);
            if (mask & nearLimit) mask = box.refineLeaves<Signs>(n, mask, nearLimit, tMax);
            if (mask != 0) {
                // The hit children, sorted by entry distance (insertion sort of at most 4).
                int order[4], hitCount = 0;
                for (; mask != 0; mask &= mask - 1) {
                    const int k = __builtin_ctz(unsigned(mask));
                    int j = hitCount++;
                    for (; j > 0 && tEntry[order[j - 1]] > tEntry[k]; --j)
                        order[j] = order[j - 1];
                    order[j] = k;
                }
                for (int j = hitCount - 1; j > 0; --j) {
                    const int k = order[j];
                    stack[top++] = {{n.child[k], n.count[k]}, tEntry[k]};
                }
                node = {n.child[order[0]], n.count[order[0]]};
                continue;
            }
        } else {
            for (std::uint32_t i = node.index, end = node.index + node.count; i < end; ++i) {
                double t = test(i, tMax);
                if (t < tMax) {
                    tMax = t;
                    hitPosition = i;
                    tLimit = box.limit(tMax);
                }
            }
        }
        // Pop the next subtree that may still hold a nearer hit.
        for (;;) {
            if (top == 0) return tMax;
            const StackEntry& e = stack[--top];
            if (e.tEntry <= tLimit * kFloatExitSlack) {
                node = e.node;
                break;
            }
        }
    }
}

template <int Signs, class Blocks>
bool Internals::anyHitSigned(const Bvh& bvh, const RayBoxTest& box, double tMax, Blocks& blocks) {
    const float tLimit = box.limit(tMax);
    NodeRef node{0, bvh.rootLeafItems_};
    if (node.count != 0 && !enterRoot<Signs>(bvh, box, tLimit, tMax, node)) return false;
    NodeRef stack[kStackSize];
    int top = 0;
    for (;;) {
        if (node.count == 0) {
            const Bvh4Node& n = bvh.wide4_[node.index];
            float tEntry[4];
            int nearLimit;
            int mask = box.hits<Signs>(n, tLimit, tEntry, nearLimit);
            if (mask & nearLimit) mask = box.refineLeaves<Signs>(n, mask, nearLimit, tMax);
            if (mask != 0) {
                // Any order finds a blocker, so none is sorted for: the lanes' own order, the
                // binary tree's child order, costs nothing. It also takes fewer steps than
                // near-first (the closest-hit order): a shadow ray starts on a surface, and its
                // nearest boxes hold that surface and its neighbours, which rarely block it.
                //
                // The lowest hit lane is visited next; the others are pushed without a branch
                // per child (which children a shadow ray enters is close to random, so a loop
                // over the set bits mispredicts its exit): every lane is written, and the top
                // advances past the pushed ones only.
                const int k = __builtin_ctz(unsigned(mask));
                node = {n.child[k], n.count[k]};
                mask &= mask - 1;
                for (int j = 0; j < 4; ++j) {
                    stack[top] = {n.child[j], n.count[j]};
                    top += (mask >> j) & 1;
                }
                continue;
            }
        } else {
            for (std::uint32_t i = node.index, end = node.index + node.count; i < end; ++i)
                if (blocks(i)) return true;
        }
        if (top == 0) return false;
        node = stack[--top];
    }
}

#if MC_BVH_AVX2
template <int Signs, class Blocks>
bool Internals::anyHitWideSigned(const Bvh& bvh, const RayBoxTest& box, double tMax,
                                 Blocks& blocks) {
    const RayBoxTest8 box8(box, box.limit(tMax));
    std::uint32_t stack[kWideStackSize];
    int top = 0;
    std::uint32_t node = 0; // the root's 8-wide node
    for (;;) {
        const Bvh8Node& n = bvh.wide8_[node];
        // No double re-test of the leaves float cannot tell (refineLeaves): it would spare the
        // test of a shadow segment's target and of the flat surface the ray leaves, which
        // here costs less than working out which leaves those are at every step.
        const int mask = box8.hits<Signs>(n);
        // The leaves the ray enters are tested at once, so the walk steps only through
        // interior nodes: no step, push or pop per leaf, and no branch on a popped entry's
        // kind, which is close to random.
        const int leaves = mask & leafLanes(n);
        for (int m = leaves; m != 0; m &= m - 1) {
            const int k = __builtin_ctz(unsigned(m));
            for (std::uint32_t i = n.child[k], end = i + n.count[k]; i < end; ++i)
                if (blocks(i)) return true;
        }
        // As in anyHitSigned: the lowest interior lane next, the others pushed, branch-free.
        int interior = mask & ~leaves;
        if (interior != 0) {
            node = n.child[__builtin_ctz(unsigned(interior))];
            pushLanes(n, interior & (interior - 1), stack, top);
            continue;
        }
        if (top == 0) return false;
        node = stack[--top];
    }
}
#endif

} // namespace bvh_detail

template <class Test>
double Bvh::closestHit(const Ray& ray, double tMax, Test&& test, std::uint32_t& hitItem) const {
    std::uint32_t position = 0;
    const double t = closestHitByPosition(
        ray, tMax, [&](std::uint32_t i, double limit) { return test(items_[i], limit); }, position);
    if (t < tMax) hitItem = items_[position];
    return t;
}

template <class Blocks>
bool Bvh::anyHit(const Ray& ray, Blocks&& blocks) const {
    return anyHitByPosition(ray, [&](std::uint32_t i) { return blocks(items_[i]); });
}

template <class Test>
double Bvh::closestHitByPosition(const Ray& ray, double tMax, Test&& test,
                                 std::uint32_t& hitPosition) const {
    if (layout_ == BvhLayout::DirectLoop) {
        for (std::uint32_t i = 0, end = itemCount(); i < end; ++i) {
            double t = test(i, tMax);
            if (t < tMax) {
                tMax = t;
                hitPosition = i;
            }
        }
        return tMax;
    }
    if (layout_ == BvhLayout::Flat) {
        const bvh_detail::FlatRay flatRay(ray);
        return bvh_detail::withSigns(flatRay.signs(), [&](auto signs) {
            constexpr int kSigns = decltype(signs)::value;
#if MC_BVH_AVX2
            if (isa_ == BvhIsa::Avx2)
                return bvh_detail::Internals::closestHitFlatAvx2<kSigns>(*this, flatRay, tMax, test,
                                                                         hitPosition);
#endif
            return bvh_detail::Internals::closestHitFlat<kSigns>(*this, flatRay, tMax, test,
                                                                 hitPosition);
        });
    }
    const bvh_detail::RayBoxTest box(ray);
    return bvh_detail::withSigns(box.signs, [&](auto signs) {
        return bvh_detail::Internals::closestHitSigned<decltype(signs)::value>(*this, box, tMax,
                                                                               test, hitPosition);
    });
}

template <class Blocks>
bool Bvh::anyHitByPosition(const Ray& ray, Blocks&& blocks) const {
    if (layout_ == BvhLayout::DirectLoop) {
        for (std::uint32_t i = 0, end = itemCount(); i < end; ++i)
            if (blocks(i)) return true;
        return false;
    }
    if (layout_ == BvhLayout::Flat) {
        const bvh_detail::FlatRay flatRay(ray);
#if MC_BVH_AVX2
        if (isa_ == BvhIsa::Avx2)
            return bvh_detail::Internals::anyHitFlatAvx2(*this, flatRay, ray.tMax, blocks);
#endif
        return bvh_detail::Internals::anyHitFlat(*this, flatRay, ray.tMax, blocks);
    }
    const bvh_detail::RayBoxTest box(ray);
#if MC_BVH_AVX2
    if (!wide8_.empty())
        return bvh_detail::withSigns(box.signs, [&](auto signs) {
            return bvh_detail::Internals::anyHitWideSigned<decltype(signs)::value>(
                *this, box, ray.tMax, blocks);
        });
#endif
    return bvh_detail::withSigns(box.signs, [&](auto signs) {
        return bvh_detail::Internals::anyHitSigned<decltype(signs)::value>(*this, box, ray.tMax,
                                                                           blocks);
    });
}

} // namespace mc
