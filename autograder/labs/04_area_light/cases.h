// Lab 4's probe configurations: a diffuse receiving point, the lights it sees, and what stands
// in the way. The probe (child) builds an mc::Scene from a case; the judge (parent) computes the
// exact answer from the same description (see irradiance.h), so the two cannot drift apart.
#pragma once

#include "mc/light.h"
#include "mc/math.h"
#include "mc/quad.h"

#include <string>
#include <vector>

namespace mc::grade::lab4cases {

/// An emitter. quad: corner a, edges b and c (front side b × c); triangle: corners a, b, c
/// (front side (b − a) × (c − a)); disc: center a, unit normal b (its front side), radius.
struct LightSpec {
    ShapeKind kind = ShapeKind::Quad;
    Vec3 a, b, c;
    double radius = 0.0;
    Vec3 radiance{1, 1, 1};
};

struct ProbeCase {
    std::string name;
    Vec3 x; ///< the receiving point
    Vec3 n; ///< its unit normal, toward the side it is seen from
    Vec3 albedo{0.5, 0.5, 0.5};
    std::vector<LightSpec> lights;
    /// Opaque quads (occluders, a ceiling behind a light). Every case also has a large floor
    /// quad through x, perpendicular to n, that a wrongly offset shadow ray can hit.
    std::vector<Quad> blockers;
    /// How the exact answer is known: by Lambert's formula (with occluders clipped out), or
    /// only that every estimate must be finite and non-negative (a point so close to a light
    /// that area sampling's variance is unbounded in practice).
    bool exactKnown = true;
};

/// Every case, in a fixed order: the probe takes a case by its index.
const std::vector<ProbeCase>& allCases();
/// The index of the case called `name`; throws std::invalid_argument naming the known ones.
int caseIndex(const std::string& name);

/// The case scaled by `s` about the origin (lights, blockers, x).
ProbeCase scaled(ProbeCase c, double s, const std::string& name);

} // namespace mc::grade::lab4cases
