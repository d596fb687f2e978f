// Lab 7's probe cases, shared by the probe (which runs the student's path tracers on them) and
// the judge (which knows their exact answers). Every scene is built here, in code, so that the
// two agree on it bit for bit.
//
// Two families have closed forms:
//   - the furnace: a closed cube whose six inward faces all emit Lₑ and reflect diffusely with
//     albedo a. Every point sees emission Lₑ in every direction, so a path truncated after D
//     bounces gives exactly Lₑ·(1 + a + … + a^D) (Lₑ/(1 − a) as D → ∞);
//   - direct light (maxDepth = 1) at a point x of a floor under one or more lights: ρ/π·Σ Lₑ·E
//     with E the irradiance from each light's front side (Lambert's polygon formula; a sphere's
//     cone integral), and for a glossy floor the BRDF integrated over the light by quadrature.
#pragma once

#include "mc/ray.h"
#include "mc/rng.h"
#include "mc/scene.h"

#include <cstdint>
#include <string>
#include <vector>

namespace mc::grade::lab7 {

enum class SceneKind {
    Furnace,       ///< the closed cube [-1, 1]³, faces emitting kFurnaceRadiance, albedo `albedo`
    QuadLight,     ///< the floor under one quad light
    DiscLight,     ///< the floor under one tilted disc light
    TriangleLight, ///< the floor under one triangle light
    SphereLight,   ///< the floor under one sphere light
    ManyLights,    ///< a quad, a small bright sphere, and a triangle facing away (dark from x)
    GlossyQuad,    ///< a glossy floor (Phong n = 30) whose mirror direction meets the quad light
    BackFloor,     ///< QuadLight with the floor's front side facing down: x seen from its back
};

/// One configuration the path tracers are run at.
struct PathCase {
    std::string name;
    SceneKind scene;
    double albedo = 0.5; ///< the furnace's albedo (all channels)
    int maxDepth = 1;
    /// Furnace only: camera rays aim at the central half of a face (so vertex 0 lies at least
    /// 0.5 from every edge, where next-event estimation's weights are bounded).
    bool central = false;
};

/// The cases of the unbiasedness tests.
const std::vector<PathCase>& furnaceCases();
const std::vector<PathCase>& directCases();

inline constexpr double kFurnaceHalfSide = 1.0;
inline const Vec3 kFurnaceRadiance{1.0, 0.7, 0.4};

/// The scene of a case, built (Scene::build) and ready to trace.
Scene buildScene(const PathCase& c);

/// Replicate r's camera ray at case c: the furnace's from a fixed interior point in a direction
/// drawn from `rng` (uniform on the sphere, or toward a uniform point of a face's central half);
/// the floor cases' is one fixed ray that meets the floor at kFloorPoint. Unit direction.
Ray cameraRay(const PathCase& c, Rng& rng);

inline const Vec3 kFloorPoint{0.3, 0.0, 0.2};
inline const Vec3 kFloorNormal{0.0, 1.0, 0.0};

/// The floor's material at each case (the diffuse one or the glossy one).
Material floorMaterial(const PathCase& c);

/// powerHeuristic's inputs: (p_a, p_b) pairs, zeros, equal, far apart, 1e±200.
std::vector<std::pair<double, double>> heuristicInputs();

/// The points x (with normals) at which light sampling is examined, per scene kind.
struct LightProbe {
    std::string name;
    SceneKind scene;
    Vec3 x, n;
};
const std::vector<LightProbe>& lightProbes();

/// The efficiency test's camera rays, from the scene's own camera: on lab7_veach, toward
/// kPointsPerPlate points along the centre line of each of its four plates (the quads of the
/// materials plate_n10 … plate_n10000, back to front as the scene lists them), plate by plate; on
/// lab7_cornell, toward kCornellPoints points on its walls, floor, ceiling and blocks.
inline constexpr std::size_t kVeachPlates = 4, kPointsPerPlate = 8, kCornellPoints = 8;
std::vector<Ray> efficiencyRays(const Scene& scene, bool veach);

/// Numbers the probe hands back per light sample: ok, y (3), y's normal (3), wi (3), distance,
/// radiance (3), pdf, light, lightPdf at y.
inline constexpr std::size_t kLightSampleValues = 17;

} // namespace mc::grade::lab7
