#include "labs/07_path_tracing/cases.h"

#include "mc/frame.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mc::grade::lab7 {

namespace {

const Vec3 kQuadCorner{-0.5, 2.0, -0.4}, kQuadEdge1{1.0, 0.0, 0.0}, kQuadEdge2{0.0, 0.0, 0.8};

Vec3 quadLightCentre() {
    return kQuadCorner + 0.5 * (kQuadEdge1 + kQuadEdge2);
}

// The floor: 10 × 10 about the origin, its front side +y (or −y: seen from its back).
std::uint32_t addFloor(Scene& scene, const Material& m, bool facingDown = false) {
    scene.materials.push_back(m);
    const std::int32_t material = std::int32_t(scene.materials.size() - 1);
    const Vec3 a{0.0, 0.0, 10.0}, b{10.0, 0.0, 0.0};
    return scene.add(facingDown ? Quad{{-5.0, 0.0, -5.0}, b, a} : Quad{{-5.0, 0.0, -5.0}, a, b},
                     material);
}

void addQuadLight(Scene& scene) {
    scene.makeLight(scene.add(Quad{kQuadCorner, kQuadEdge1, kQuadEdge2}, kNone), {4.0, 3.5, 3.0});
}

void addFurnace(Scene& scene, double albedo) {
    Material m;
    m.name = "furnace";
    m.diffuse = Vec3(albedo);
    scene.materials.push_back(m);
    const double h = kFurnaceHalfSide, e = 1.02 * h; // faces overlap at the edges: no leak
    for (int axis = 0; axis < 3; ++axis)
        for (double side : {-1.0, 1.0}) {
            Vec3 centre(0.0), u(0.0), v(0.0);
            centre[axis] = side * h;
            u[(axis + 1) % 3] = 2.0 * e;
            v[(axis + 2) % 3] = 2.0 * e;
            if (glm::dot(glm::cross(u, v), centre) > 0.0) std::swap(u, v); // front faces inward
            scene.makeLight(scene.add(Quad{centre - 0.5 * (u + v), u, v}, 0), kFurnaceRadiance);
        }
}

Vec3 uniformSphere(Rng& rng) {
    const double z = 1.0 - 2.0 * rng.uniform(), phi = kTwoPi * rng.uniform();
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    return {r * std::cos(phi), r * std::sin(phi), z};
}

} // namespace

const std::vector<PathCase>& furnaceCases() {
    static const std::vector<PathCase> cases{
        {"emission only (a = 0.5, maxDepth 0)", SceneKind::Furnace, 0.5, 0, false},
        {"one bounce from a face's centre (a = 0.5, maxDepth 1)", SceneKind::Furnace, 0.5, 1, true},
        {"three bounces (a = 0.5, maxDepth 3)", SceneKind::Furnace, 0.5, 3, false},
        {"ten bounces (a = 0.5, maxDepth 10)", SceneKind::Furnace, 0.5, 10, false},
        {"six bounces (a = 0.9, maxDepth 6)", SceneKind::Furnace, 0.9, 6, false},
        {"white furnace (a = 1, maxDepth 8)", SceneKind::Furnace, 1.0, 8, false},
    };
    return cases;
}

const std::vector<PathCase>& directCases() {
    static const std::vector<PathCase> cases{
        {"quad light", SceneKind::QuadLight, 0.0, 1, false},
        {"disc light", SceneKind::DiscLight, 0.0, 1, false},
        {"triangle light", SceneKind::TriangleLight, 0.0, 1, false},
        {"sphere light", SceneKind::SphereLight, 0.0, 1, false},
        {"three lights of unequal power, one facing away", SceneKind::ManyLights, 0.0, 1, false},
        {"glossy floor (n = 30) mirroring the quad light", SceneKind::GlossyQuad, 0.0, 1, false},
        {"quad light, the floor seen from its back side", SceneKind::BackFloor, 0.0, 1, false},
    };
    return cases;
}

Material floorMaterial(const PathCase& c) {
    Material m;
    m.name = "floor";
    if (c.scene == SceneKind::GlossyQuad) {
        m.diffuse = {0.1, 0.1, 0.1};
        m.specular = {0.6, 0.5, 0.4};
        m.exponent = 30.0;
    } else {
        m.diffuse = {0.5, 0.4, 0.3};
    }
    return m;
}

Scene buildScene(const PathCase& c) {
    Scene scene;
    switch (c.scene) {
    case SceneKind::Furnace:
        addFurnace(scene, c.albedo);
        break;
    case SceneKind::QuadLight:
    case SceneKind::GlossyQuad:
        addFloor(scene, floorMaterial(c));
        addQuadLight(scene);
        break;
    case SceneKind::BackFloor:
        addFloor(scene, floorMaterial(c), true);
        addQuadLight(scene);
        break;
    case SceneKind::DiscLight:
        addFloor(scene, floorMaterial(c));
        scene.makeLight(
            scene.add(Disc{{0.2, 1.5, 0.1}, glm::normalize(Vec3(0.2, -1.0, 0.1)), 0.4}, kNone),
            {5.0, 4.0, 3.0});
        break;
    case SceneKind::TriangleLight:
        addFloor(scene, floorMaterial(c));
        scene.makeLight(
            scene.add(Triangle{{-0.6, 1.8, -0.5}, {0.7, 1.9, -0.3}, {0.0, 1.7, 0.6}}, kNone),
            {4.0, 4.5, 5.0});
        break;
    case SceneKind::SphereLight:
        addFloor(scene, floorMaterial(c));
        scene.makeLight(scene.add(Sphere{{0.4, 1.2, -0.3}, 0.25}, kNone), {6.0, 5.0, 4.0});
        break;
    case SceneKind::ManyLights:
        addFloor(scene, floorMaterial(c));
        addQuadLight(scene);
        scene.makeLight(scene.add(Sphere{{-1.0, 1.0, 0.5}, 0.15}, kNone), {30.0, 30.0, 30.0});
        // Faces up, away from the floor point: chosen by power, it sends x nothing.
        scene.makeLight(
            scene.add(Triangle{{0.5, 1.6, 0.5}, {0.8, 1.6, 1.2}, {1.2, 1.6, 0.6}}, kNone),
            {5.0, 5.0, 5.0});
        break;
    }
    scene.build();
    return scene;
}

Ray cameraRay(const PathCase& c, Rng& rng) {
    if (c.scene == SceneKind::Furnace) {
        const Vec3 origin{0.1, -0.2, 0.15};
        if (!c.central) return {origin, uniformSphere(rng), kInfinity};
        const int face = int(rng.uniformInt(6)), axis = face / 2;
        Vec3 target(0.0);
        target[axis] = face % 2 ? kFurnaceHalfSide : -kFurnaceHalfSide;
        target[(axis + 1) % 3] = (rng.uniform() - 0.5) * kFurnaceHalfSide;
        target[(axis + 2) % 3] = (rng.uniform() - 0.5) * kFurnaceHalfSide;
        return {origin, glm::normalize(target - origin), kInfinity};
    }
    Vec3 wo = glm::normalize(Vec3(0.4, 1.0, 0.3));
    if (c.scene == SceneKind::GlossyQuad) {
        const Vec3 mirror = glm::normalize(quadLightCentre() - kFloorPoint);
        wo = 2.0 * glm::dot(mirror, kFloorNormal) * kFloorNormal - mirror;
    }
    const Vec3 origin = kFloorPoint + 1.2 * wo;
    return {origin, -wo, kInfinity};
}

std::vector<std::pair<double, double>> heuristicInputs() {
    return {{1.0, 1.0},     {2.0, 1.0},      {1.0, 2.0},       {3.7, 0.2},    {0.05, 12.0},
            {1e5, 3e5},     {0.0, 1.0},      {1.0, 0.0},       {0.0, 0.0},    {1e200, 1e200},
            {1e200, 1.0},   {1.0, 1e200},    {1e-200, 1e-200}, {1e-200, 1.0}, {1.0, 1e-200},
            {1e150, 3e150}, {7e-160, 2e-160}};
}

const std::vector<LightProbe>& lightProbes() {
    static const std::vector<LightProbe> probes{
        {"quad light", SceneKind::QuadLight, kFloorPoint, kFloorNormal},
        {"quad light, normal tilted so the light is partly below the horizon", SceneKind::QuadLight,
         kFloorPoint, glm::normalize(Vec3(1.0, 0.25, 0.0))},
        {"disc light", SceneKind::DiscLight, kFloorPoint, kFloorNormal},
        {"triangle light", SceneKind::TriangleLight, kFloorPoint, kFloorNormal},
        {"sphere light", SceneKind::SphereLight, kFloorPoint, kFloorNormal},
        {"three lights of unequal power, one facing away", SceneKind::ManyLights, kFloorPoint,
         kFloorNormal},
        {"inside the sphere light", SceneKind::SphereLight, {0.45, 1.15, -0.28}, kFloorNormal},
        {"on the quad light's plane", SceneKind::QuadLight, {2.0, 2.0, 0.0}, {0.0, -1.0, 0.0}},
    };
    return probes;
}

std::vector<Ray> efficiencyRays(const Scene& scene, bool veach) {
    const Vec3 eye = scene.camera.eye();
    std::vector<Vec3> targets;
    if (veach) {
        for (const Primitive& p : scene.primitives) {
            if (p.kind != ShapeKind::Quad || p.material == kNone) continue;
            if (scene.materials[std::size_t(p.material)].name.rfind("plate_", 0) != 0) continue;
            const Quad& q = scene.quads[p.index];
            for (std::size_t i = 0; i < kPointsPerPlate; ++i)
                targets.push_back(q.pointAt((double(i) + 0.5) / double(kPointsPerPlate), 0.5));
        }
        if (targets.size() != kVeachPlates * kPointsPerPlate)
            throw std::runtime_error("probe: lab7_veach has not four plates");
    } else {
        // Floor, back wall, red and green walls, ceiling, the blocks' tops and the short one's
        // front (Cornell's coordinates, mm).
        targets = {{278, 0, 420},   {278, 300, 559}, {550, 300, 300}, {2, 300, 300},
                   {278, 548, 120}, {185, 165, 170}, {370, 330, 350}, {200, 80, 90}};
    }
    std::vector<Ray> rays;
    for (const Vec3& t : targets)
        rays.push_back({eye, glm::normalize(t - eye), kInfinity});
    return rays;
}

} // namespace mc::grade::lab7
