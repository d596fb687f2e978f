#include "mc/scene.h"

#include "mc/bvh_detail.h"

#include <optional>

namespace mc {

const char* shapeKindName(ShapeKind kind) {
    switch (kind) {
    case ShapeKind::Sphere:
        return "sphere";
    case ShapeKind::Triangle:
        return "triangle";
    case ShapeKind::Quad:
        return "quad";
    case ShapeKind::Disc:
        return "disc";
    }
    return "?";
}

std::uint32_t Scene::addPrimitive(ShapeKind kind, std::uint32_t index, std::int32_t material) {
    primitives.push_back(Primitive{kind, index, material, kNone});
    return std::uint32_t(primitives.size() - 1);
}

std::uint32_t Scene::add(const Sphere& s, std::int32_t material) {
    spheres.push_back(s);
    return addPrimitive(ShapeKind::Sphere, std::uint32_t(spheres.size() - 1), material);
}
std::uint32_t Scene::add(const Triangle& t, std::int32_t material) {
    triangles.push_back(t);
    return addPrimitive(ShapeKind::Triangle, std::uint32_t(triangles.size() - 1), material);
}
std::uint32_t Scene::add(const Quad& q, std::int32_t material) {
    quads.push_back(q);
    return addPrimitive(ShapeKind::Quad, std::uint32_t(quads.size() - 1), material);
}
std::uint32_t Scene::add(const Disc& d, std::int32_t material) {
    discs.push_back(d);
    return addPrimitive(ShapeKind::Disc, std::uint32_t(discs.size() - 1), material);
}

std::uint32_t Scene::makeLight(std::uint32_t primitive, const Vec3& radiance) {
    Primitive& prim = primitives.at(primitive);
    lights.push_back(Light{prim.kind, prim.index, primitive, radiance});
    prim.light = std::int32_t(lights.size() - 1);
    return std::uint32_t(lights.size() - 1);
}

void Scene::build(BvhLayout layout, BvhIsa isa) {
    std::vector<Bounds3> bounds(primitives.size());
    for (std::uint32_t i = 0; i < primitives.size(); ++i)
        bounds[i] = primitiveBounds(i);
    bvh_.build(bounds, layout, isa);
    leafShapes_.clear();
    leafShapes_.reserve(primitives.size());
    for (std::uint32_t item : bvh_.items())
        leafShapes_.push_back(LeafShape{primitives[item].index, primitives[item].kind});
    quadData_.clear();
    quadData_.reserve(quads.size());
    for (const Quad& q : quads)
        quadData_.emplace_back(q);
}

bool Scene::intersectPrimitive(std::uint32_t primitive, const Ray& ray, double tMax,
                               ShapeHit& hit) const {
    const Primitive& p = primitives[primitive];
    switch (p.kind) {
    case ShapeKind::Sphere:
        return spheres[p.index].intersect(ray, tMax, hit);
    case ShapeKind::Triangle:
        return triangles[p.index].intersect(ray, tMax, hit);
    case ShapeKind::Quad:
        return quads[p.index].intersect(ray, tMax, hit);
    case ShapeKind::Disc:
        return discs[p.index].intersect(ray, tMax, hit);
    }
    return false;
}

SurfacePoint Scene::surfaceAt(std::uint32_t primitive, const Ray& ray, const ShapeHit& hit) const {
    const Primitive& p = primitives[primitive];
    switch (p.kind) {
    case ShapeKind::Sphere:
        return spheres[p.index].surfaceAt(ray, hit);
    case ShapeKind::Triangle:
        return triangles[p.index].surfaceAt(ray, hit);
    case ShapeKind::Quad:
        return quads[p.index].surfaceAt(ray, hit);
    case ShapeKind::Disc:
        return discs[p.index].surfaceAt(ray, hit);
    }
    return {};
}

Bounds3 Scene::primitiveBounds(std::uint32_t primitive) const {
    const Primitive& p = primitives[primitive];
    switch (p.kind) {
    case ShapeKind::Sphere:
        return spheres[p.index].bounds();
    case ShapeKind::Triangle:
        return triangles[p.index].bounds();
    case ShapeKind::Quad:
        return quads[p.index].bounds();
    case ShapeKind::Disc:
        return discs[p.index].bounds();
    }
    return {};
}

double Scene::primitiveArea(std::uint32_t primitive) const {
    const Primitive& p = primitives[primitive];
    switch (p.kind) {
    case ShapeKind::Sphere:
        return spheres[p.index].area();
    case ShapeKind::Triangle:
        return triangles[p.index].area();
    case ShapeKind::Quad:
        return quads[p.index].area();
    case ShapeKind::Disc:
        return discs[p.index].area();
    }
    return 0.0;
}

const Material& Scene::materialOf(std::uint32_t primitive) const {
    static const Material kBlack{"black", Vec3(0.0), Vec3(0.0), 1.0};
    std::int32_t m = primitives[primitive].material;
    return m == kNone ? kBlack : materials[std::size_t(m)];
}

Vec3 Scene::emitted(std::uint32_t primitive, const SurfacePoint& at,
                    const Vec3& towardViewer) const {
    const Light* light = lightOf(primitive);
    if (!light || glm::dot(at.n, towardViewer) <= 0.0) return Vec3(0.0);
    return light->radiance;
}

namespace {

/// The per-ray parts of the triangle and sphere tests: computed when a query tests its first
/// triangle (sphere), as many queries test none, and reused for the others it tests.
class RayShapeCache {
public:
    explicit RayShapeCache(const Ray& ray) : ray_(ray) {}
    const TriangleRay& triangleRay() {
        if (!triangleRay_) triangleRay_.emplace(ray_);
        return *triangleRay_;
    }
    const SphereRayDirection& sphereDirection() {
        if (!direction_) direction_.emplace(ray_.d);
        return *direction_;
    }

private:
    const Ray& ray_;
    // std::optional: an empty one costs a flag, not the stores of a default-constructed value.
    std::optional<TriangleRay> triangleRay_;
    std::optional<SphereRayDirection> direction_;
};

} // namespace

bool Scene::intersect(const Ray& ray, Hit& hit) const {
    if (!isTraceable(ray)) return false;
    // Checked once here, so the shapes' unchecked tests are called; a disc's uv is only
    // computed for the nearest hit, a sphere's only on request (uvAt).
    ShapeHit best;
    std::uint32_t bestPosition = 0;
    RayShapeCache cache(ray);
    auto test = [&](std::uint32_t position, double tMax) {
        const LeafShape& p = leafShapes_[position];
        ShapeHit h;
        bool found = false;
        switch (p.kind) {
        case ShapeKind::Sphere:
            found = spheres[p.index].intersectTraceable(ray, cache.sphereDirection(), tMax, h);
            break;
        case ShapeKind::Triangle:
            found = triangles[p.index].intersectTraceable(cache.triangleRay(), tMax, h);
            break;
        case ShapeKind::Quad:
            found = quads[p.index].intersectTraceable(quadData_[p.index], ray, tMax, h);
            break;
        case ShapeKind::Disc:
            found = discs[p.index].intersectTraceable(ray, tMax, h);
            break;
        }
        if (!found) return tMax;
        best = h;
        return h.t;
    };
    double t = bvh_.closestHitByPosition(ray, ray.tMax, test, bestPosition);
    if (!(t < ray.tMax)) return false;
    const std::uint32_t bestPrimitive = bvh_.items()[bestPosition];
    const Primitive& p = primitives[bestPrimitive];
    hit.t = t;
    hit.primitive = bestPrimitive;
    switch (p.kind) {
    case ShapeKind::Sphere: // its uv is left to uvAt()
        hit.surface = spheres[p.index].surfaceAt(ray, best);
        break;
    case ShapeKind::Disc: // the surface point is built from the uv
        best.uv = discs[p.index].uvAt(ray, best);
        hit.uv_ = best.uv;
        hit.surface = discs[p.index].surfaceAt(ray, best);
        break;
    case ShapeKind::Quad:
        hit.uv_ = best.uv;
        hit.surface = quads[p.index].surfaceAt(best, quadData_[p.index].unitNormal);
        break;
    case ShapeKind::Triangle:
        hit.uv_ = best.uv;
        hit.surface = triangles[p.index].surfaceAt(ray, best);
        break;
    }
    return true;
}

Vec2 Scene::uvAt(const Hit& hit) const {
    return primitives[hit.primitive].kind == ShapeKind::Sphere ? Sphere::uvAt(hit.surface)
                                                               : hit.uv_;
}

bool Scene::occluded(const Ray& ray) const {
    if (!isTraceable(ray)) return false;
    RayShapeCache cache(ray);
    auto blocks = [&](std::uint32_t position) {
        const LeafShape& p = leafShapes_[position];
        ShapeHit h;
        switch (p.kind) {
        case ShapeKind::Sphere:
            return spheres[p.index].intersectTraceable(ray, cache.sphereDirection(), ray.tMax, h);
        case ShapeKind::Triangle:
            return triangles[p.index].intersectTraceable(cache.triangleRay(), ray.tMax, h);
        case ShapeKind::Quad:
            return quads[p.index].intersectTraceable(quadData_[p.index], ray, ray.tMax, h);
        case ShapeKind::Disc:
            return discs[p.index].intersectTraceable(ray, ray.tMax, h);
        }
        return false;
    };
    return bvh_.anyHitByPosition(ray, blocks);
}

} // namespace mc
