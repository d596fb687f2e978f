// Lab 5's probe configurations: a diffuse receiving point, the sphere lights it sees, and what
// stands in the way. The probe (child) builds an mc::Scene from a case; the judge (parent)
// computes the exact answer from the same description (see exact.h), so the two cannot drift
// apart. Also the fixed inputs of the deterministic tests of the cone helpers.
#pragma once

#include "mc/math.h"
#include "mc/quad.h"

#include <string>
#include <vector>

namespace mc::grade::lab5cases {

struct SphereLightSpec {
    Vec3 centre;
    double radius = 1.0;
    Vec3 radiance{1, 1, 1};
};

/// What the judge knows about a case's answer.
enum class Known {
    Exact,   ///< closed form (wholly above the horizon) or quadrature (partly below), unoccluded
    Zero,    ///< exactly 0: x inside the light, the light wholly below x's horizon, or blocked
    Bounded, ///< only finite, ≥ 0 and at most ρ·Lₑ (x on the light's surface: the limit from
             ///< outside is ρ·Lₑ, from inside 0)
};

struct ProbeCase {
    std::string name;
    Vec3 x; ///< the receiving point
    Vec3 n; ///< its unit normal
    Vec3 albedo{0.5, 0.5, 0.5};
    std::vector<SphereLightSpec> lights;
    /// Opaque quads. Every case also has a large floor quad through x, perpendicular to n.
    std::vector<Quad> blockers;
    Known known = Known::Exact;
    /// Whether each strategy's mean is t-tested (Known::Exact only): the naive estimator almost
    /// never hits a light with R/d ≤ 1e-3 (probability ~(R/d)²/2 per direction); area
    /// sampling's 1/r² weights are too heavy-tailed for a t-test near a large sphere (grid
    /// R/d ≥ 0.9: the mean of 1e4 runs sat 5.5 standard errors low in 1 of 25 grades).
    bool naiveTestable = true, areaTestable = true;
    /// A 1 × 1 quad light facing down beside the sphere lights: lab 4's, which lab 5 skips.
    bool quadLight = false;
};

/// Every case, in a fixed order: the probe takes a case by its index. Includes the stress grid
/// "grid_<i>_<j>": R/d = kGridSizes[i] (d = 1), the centre's elevation above x's horizon
/// kGridElevations[j] (radians; a negative entry means −θmax/2, the sphere mostly below).
const std::vector<ProbeCase>& allCases();
/// The index of the case called `name`; throws std::invalid_argument naming the known ones.
int caseIndex(const std::string& name);

extern const std::vector<double> kGridSizes;
extern const std::vector<double> kGridElevations;

/// cosThetaMax values at which squareToCone is checked for its distribution and conePdf for
/// integrating to 1 (the last ones are cones of tiny spheres).
const std::vector<double>& coneCosines();

/// (radius, distance) pairs at which coneCosThetaMax is checked for precision: R/d from 1e-7
/// to 1e-5 (where √(1 − sin²θmax) loses up to 3/4 of an ulp of cos θmax), then 1e-3 to
/// 0.999999.
struct SizeInput {
    double radius, distance;
};
const std::vector<SizeInput>& precisionInputs();

} // namespace mc::grade::lab5cases
