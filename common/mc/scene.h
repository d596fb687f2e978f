// A scene: shapes, materials, lights and the camera, with closest-hit and any-hit ray queries.
#pragma once

#include "mc/bvh.h"
#include "mc/camera.h"
#include "mc/disc.h"
#include "mc/light.h"
#include "mc/material.h"
#include "mc/quad.h"
#include "mc/sphere.h"
#include "mc/triangle.h"

#include <cstdint>
#include <string>
#include <vector>

namespace mc {

inline constexpr std::int32_t kNone = -1;

/// One traceable object: an entry of one of the scene's shape arrays, with its material and,
/// when it emits, its light.
struct Primitive {
    ShapeKind kind = ShapeKind::Sphere;
    std::uint32_t index = 0;       ///< into Scene::spheres / triangles / quads / discs
    std::int32_t material = kNone; ///< into Scene::materials; kNone: black (lights)
    std::int32_t light = kNone;    ///< into Scene::lights; kNone: does not emit
};

/// The closest hit of a ray. Its shape's surface parameters come from Scene::uvAt().
struct Hit {
    double t = kInfinity;
    SurfacePoint surface; ///< point, error bound, unit geometric normal
    std::uint32_t primitive = 0;

private:
    friend class Scene;
    Vec2 uv_; ///< the shape's uv, except a sphere's, which Scene::uvAt() computes on request
};

/// Options of a render, from the scene file's "render" block.
struct RenderSettings {
    int samplesPerPixel = 16; ///< ≥ 1
    std::uint64_t seed = 1;   ///< same seed, same image, bit for bit
    int threads = 0;          ///< 0: one per hardware thread
    double exposure = 0.0;    ///< PNG output is scaled by 2^exposure
    /// The most scattering events (bounces) of a path tracer's paths, in [1, 1000]
    /// (kMaxPathDepth, scene_file.h), as pbrt's maxDepth: a path camera -> x1 -> ... -> xk ->
    /// light scatters at k ≤ maxDepth surface points. 1 is direct light only (the lights the
    /// camera sees, and light reflected once, at the camera ray's first hit); 2 adds one bounce
    /// of indirect light. The direct-lighting labs (4 to 6) ignore it.
    int maxDepth = 5;
};

class Scene {
public:
    std::string name;
    Camera camera;
    RenderSettings render;
    std::vector<Material> materials;
    std::vector<Sphere> spheres;
    std::vector<Triangle> triangles;
    std::vector<Quad> quads;
    std::vector<Disc> discs;
    std::vector<Primitive> primitives;
    std::vector<Light> lights;

    /// Add a shape with a material (index into materials, or kNone). Returns its primitive index.
    std::uint32_t add(const Sphere& s, std::int32_t material);
    std::uint32_t add(const Triangle& t, std::int32_t material);
    std::uint32_t add(const Quad& q, std::int32_t material);
    std::uint32_t add(const Disc& d, std::int32_t material);
    /// Make primitive `primitive` a light of the given radiance. Returns the light's index.
    std::uint32_t makeLight(std::uint32_t primitive, const Vec3& radiance);

    /// Build the acceleration structure. Call after the last add() and before any query.
    /// `layout` and `isa` force the BVH's layout and instruction set (tests and benchmarks
    /// compare them); see bvh.h.
    void build(BvhLayout layout = BvhLayout::Automatic, BvhIsa isa = BvhIsa::Automatic);

    /// The closest hit of `ray` in (0, ray.tMax). False for no hit or an untraceable ray.
    bool intersect(const Ray& ray, Hit& hit) const;
    /// Whether anything lies on `ray` in (0, ray.tMax); stops at the first blocker found.
    bool occluded(const Ray& ray) const;

    /// The ray test of one primitive (no acceleration structure): t in (0, tMax).
    bool intersectPrimitive(std::uint32_t primitive, const Ray& ray, double tMax,
                            ShapeHit& hit) const;
    /// The surface point of a hit found by intersectPrimitive().
    SurfacePoint surfaceAt(std::uint32_t primitive, const Ray& ray, const ShapeHit& hit) const;
    Bounds3 primitiveBounds(std::uint32_t primitive) const;
    double primitiveArea(std::uint32_t primitive) const;

    /// The surface parameters of a hit found by intersect() (see each shape's header), as the
    /// shape's own intersect() reports them. Computed on request: a sphere's costs an atan2 and
    /// an acos, which most hits never need.
    Vec2 uvAt(const Hit& hit) const;

    /// The material of a hit primitive; a black material for kNone.
    const Material& materialOf(std::uint32_t primitive) const;
    /// The light of a primitive, or nullptr.
    const Light* lightOf(std::uint32_t primitive) const {
        std::int32_t l = primitives[primitive].light;
        return l == kNone ? nullptr : &lights[std::size_t(l)];
    }
    /// Emitted radiance leaving a light's surface toward direction `towardViewer` (world, from the
    /// surface outwards): the light's radiance on its front side, 0 on its back side.
    Vec3 emitted(std::uint32_t primitive, const SurfacePoint& at, const Vec3& towardViewer) const;

    const Bvh& bvh() const { return bvh_; }

private:
    std::uint32_t addPrimitive(ShapeKind kind, std::uint32_t index, std::int32_t material);

    /// What a query needs of a primitive to test it, stored in the BVH's leaf order (parallel
    /// to Bvh::items(), filled by build()): a leaf's shapes are then found from one contiguous
    /// range, one dependent load fewer per shape than item -> Primitive -> shape. 8 bytes per
    /// primitive.
    struct LeafShape {
        std::uint32_t index; ///< into the shape array of `kind`
        ShapeKind kind;
    };
    static_assert(sizeof(LeafShape) == 8, "LeafShape should stay 8 bytes");
    Bvh bvh_;
    std::vector<LeafShape> leafShapes_;
    std::vector<QuadTestData> quadData_; ///< parallel to quads, filled by build()
};

} // namespace mc
