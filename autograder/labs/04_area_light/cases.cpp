#include "cases.h"

#include "mc/frame.h"

#include <stdexcept>

namespace mc::grade::lab4cases {

namespace {

// A w × h quad light centred at `centre`, facing straight down (−z).
LightSpec ceilingQuad(const Vec3& centre, double w, double h, const Vec3& radiance) {
    LightSpec l;
    l.kind = ShapeKind::Quad;
    l.a = centre - Vec3(w / 2, h / 2, 0);
    l.b = Vec3(0, h, 0); // b × c = (0, h, 0) × (w, 0, 0) = (0, 0, −hw): down
    l.c = Vec3(w, 0, 0);
    l.radiance = radiance;
    return l;
}

LightSpec triangleLight(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& radiance) {
    LightSpec l;
    l.kind = ShapeKind::Triangle;
    l.a = p0, l.b = p1, l.c = p2;
    l.radiance = radiance;
    return l;
}

LightSpec discLight(const Vec3& centre, const Vec3& normal, double radius, const Vec3& radiance) {
    LightSpec l;
    l.kind = ShapeKind::Disc;
    l.a = centre, l.b = glm::normalize(normal), l.radius = radius;
    l.radiance = radiance;
    return l;
}

Quad blocker(const Vec3& corner, const Vec3& e1, const Vec3& e2) {
    return Quad{corner, e1, e2};
}

int indexIn(const std::vector<ProbeCase>& cases, const std::string& name) {
    std::string known;
    for (std::size_t i = 0; i < cases.size(); ++i) {
        if (cases[i].name == name) return int(i);
        known += (i ? ", " : "") + cases[i].name;
    }
    throw std::invalid_argument("no lab 4 probe case '" + name + "'; the cases are: " + known);
}

std::vector<ProbeCase> makeCases() {
    const Vec3 up(0, 0, 1);
    std::vector<ProbeCase> cases;
    auto add = [&](ProbeCase c) { cases.push_back(std::move(c)); };

    // Lambert's formula for quads, from several positions and orientations, unoccluded. The light
    // is 1 × 0.5 (area 0.5 ≠ 1, so a forgotten area pdf shows).
    add({"quad_overhead",
         Vec3(0, 0, 0),
         up,
         {0.5, 0.5, 0.5},
         {ceilingQuad({0, 0, 1}, 1.0, 0.5, {4, 4, 4})},
         {}});
    add({"quad_offset_tilted",
         Vec3(0.7, -0.3, 0),
         glm::normalize(Vec3(0.3, 0.2, 1)),
         {0.5, 0.5, 0.5},
         {ceilingQuad({0, 0, 1.2}, 1.0, 0.5, {4, 4, 4})},
         {}});
    // The receiver's horizon cuts through the light: part of it lies below x's tangent plane.
    add({"quad_below_horizon",
         Vec3(0, 0, 0),
         glm::normalize(Vec3(1, 0, 0.2)),
         {0.5, 0.5, 0.5},
         {ceilingQuad({0, 0, 1}, 1.0, 0.5, {4, 4, 4})},
         {}});
    add({"quad_coloured",
         Vec3(0.2, 0.1, 0),
         up,
         {0.8, 0.4, 0.2},
         {ceilingQuad({0, 0, 0.8}, 0.6, 0.9, {1, 3, 6})},
         {}});

    // Triangle lights: one facing down, one tilted toward the point.
    add({"triangle_overhead",
         Vec3(0.1, 0, 0),
         up,
         {0.5, 0.5, 0.5},
         {triangleLight({-0.5, -0.4, 1}, {0.1, 0.5, 1}, {0.6, -0.3, 1}, {5, 5, 5})},
         {}});
    add({"triangle_tilted",
         Vec3(0, 0, 0),
         glm::normalize(Vec3(-0.2, 0.1, 1)),
         {0.6, 0.6, 0.6},
         {triangleLight({0.5, -0.5, 1.5}, {0.4, 0.6, 1.2}, {1.5, 0.3, 0.7}, {6, 6, 6})},
         {}});
    // Disc lights (the exact answer: a polygon of the disc's area with many sides).
    add({"disc_overhead",
         Vec3(0, 0, 0),
         up,
         {0.5, 0.5, 0.5},
         {discLight({0, 0, 1}, {0, 0, -1}, 0.4, {4, 4, 4})},
         {}});
    add({"disc_tilted",
         Vec3(0.3, 0.4, 0),
         glm::normalize(Vec3(0.1, -0.3, 1)),
         {0.5, 0.5, 0.5},
         {discLight({-0.4, 0.2, 0.9}, {0.5, -0.1, -1}, 0.3, {5, 5, 5})},
         {}});

    // Behind the light: x looks at the light's back side, which is black.
    add({"behind_light",
         Vec3(0.1, 0, 2),
         -up,
         {0.5, 0.5, 0.5},
         {ceilingQuad({0, 0, 1}, 1.0, 0.5, {4, 4, 4})},
         {}});

    // The same from behind a triangle light and a disc light: controls the judge's diagnosis
    // runs beside a failed test, to tell a light whose sides are swapped (no test lists them).
    add({"behind_triangle",
         Vec3(0.1, 0, 2),
         -up,
         {0.5, 0.5, 0.5},
         {triangleLight({-0.5, -0.4, 1}, {0.1, 0.5, 1}, {0.6, -0.3, 1}, {5, 5, 5})},
         {}});
    add({"behind_disc",
         Vec3(0, 0, 2),
         -up,
         {0.5, 0.5, 0.5},
         {discLight({0, 0, 1}, {0, 0, -1}, 0.4, {4, 4, 4})},
         {}});

    // Several lights of different sizes and colours: their contributions add up.
    add({"two_lights",
         Vec3(0, 0, 0),
         up,
         {0.5, 0.5, 0.5},
         {ceilingQuad({-0.6, 0, 1}, 0.4, 0.4, {6, 2, 2}),
          discLight({0.7, 0.2, 1.3}, {-0.3, 0, -1}, 0.5, {1, 1, 3})},
         {}});
    add({"three_lights",
         Vec3(0.1, 0.1, 0),
         up,
         {0.7, 0.5, 0.3},
         {ceilingQuad({0, -0.8, 1}, 1.2, 0.3, {2, 2, 2}),
          triangleLight({0.5, 0.5, 0.8}, {0.6, 1.0, 0.8}, {0.9, 0.6, 0.8}, {10, 8, 1}),
          discLight({-0.8, 0.6, 0.5}, {0.5, -0.3, -0.6}, 0.15, {20, 20, 20})},
         {}});

    // Occlusion. Umbra: a blocker between x and the whole light. Penumbra: one that hides part of
    // it. Ceiling: an opaque quad just above (behind) the light.
    add({"umbra",
         Vec3(0, 0, 0),
         up,
         {0.5, 0.5, 0.5},
         {ceilingQuad({0, 0, 1}, 1.0, 0.5, {4, 4, 4})},
         {blocker({-0.4, -0.4, 0.5}, {0, 0.8, 0}, {0.8, 0, 0})}});
    add({"penumbra",
         Vec3(0.05, 0, 0),
         up,
         {0.5, 0.5, 0.5},
         {ceilingQuad({0, 0, 1}, 1.0, 0.5, {4, 4, 4})},
         {blocker({0.0, -0.5, 0.5}, {0, 1.0, 0}, {0.6, 0, 0})}});
    add({"light_under_ceiling",
         Vec3(0.2, -0.1, 0),
         up,
         {0.5, 0.5, 0.5},
         {ceilingQuad({0, 0, 1}, 1.0, 0.5, {4, 4, 4})},
         {blocker({-2, -2, 1.05}, {0, 4, 0}, {4, 0, 0})}});

    // Stress. x in the light's own plane beside it (every cos θ′ = 0: exactly 0); a light seen
    // edge-on from a tilted receiver; x 1e-6 below a light (finite and non-negative only).
    add({"in_light_plane",
         Vec3(0.5 + 1e-6, 0, 1),
         glm::normalize(Vec3(-1, 0, -0.5)),
         {0.5, 0.5, 0.5},
         {ceilingQuad({0, 0, 1}, 1.0, 0.5, {4, 4, 4})},
         {}});
    // The light stands in the plane x = 0 (front side +x), and so does the receiving point.
    add({"edge_on",
         Vec3(0, 0, 0),
         glm::normalize(Vec3(0, 1, 1)),
         {0.5, 0.5, 0.5},
         {LightSpec{ShapeKind::Quad, {0, 1, 0.2}, {0, 1, 0}, {0, 0, 1}, 0.0, {4, 4, 4}}},
         {}});
    ProbeCase near{"near_light",
                   Vec3(0.05, 0.02, 1 - 1e-6),
                   up,
                   {0.5, 0.5, 0.5},
                   {ceilingQuad({0, 0, 1}, 1.0, 0.5, {4, 4, 4})},
                   {}};
    near.exactKnown = false;
    add(near);
    // Very small and very large scenes: offsets that are not relative to the scene's size fail.
    add(scaled(cases[std::size_t(indexIn(cases, "quad_offset_tilted"))], 1e-6, "tiny_scene"));
    add(scaled(cases[std::size_t(indexIn(cases, "quad_offset_tilted"))], 1e6, "huge_scene"));
    add(scaled(cases[std::size_t(indexIn(cases, "penumbra"))], 1e-6, "tiny_penumbra"));
    // A huge light and a tiny one, far away, in one scene.
    add({"huge_and_tiny_lights",
         Vec3(0, 0, 0),
         up,
         {0.5, 0.5, 0.5},
         {ceilingQuad({0, 0, 800}, 1e3, 1e3, {1, 1, 1}),
          discLight({0.5, 0, 10}, {0, 0, -1}, 1e-4, {1e9, 1e9, 1e9})},
         {}});
    // Singular frames: a disc light whose normal, and the receiver's, lie exactly on each
    // coordinate axis, and within 1e-12 of it (where a frame built by hand from a fixed up
    // vector, or dividing by 1 + n.z, breaks).
    const char* axisName[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k)
        for (double sign : {1.0, -1.0}) {
            Vec3 a(0.0), b(0.0);
            a[k] = sign;
            b[(k + 1) % 3] = 1.0;
            const std::string name =
                std::string("disc_axis_") + (sign > 0 ? "+" : "-") + axisName[k];
            add({name,
                 Vec3(0.0),
                 a,
                 {0.5, 0.5, 0.5},
                 {discLight(1.5 * a, -a, 0.5, {4, 4, 4})},
                 {}});
            const Vec3 t = a + 1e-12 * b;
            add({name + "_1e-12",
                 Vec3(0.0),
                 glm::normalize(t),
                 {0.5, 0.5, 0.5},
                 {discLight(1.5 * a, -t, 0.5, {4, 4, 4})},
                 {}});
        }
    return cases;
}

} // namespace

ProbeCase scaled(ProbeCase c, double s, const std::string& name) {
    c.name = name;
    c.x *= s;
    for (LightSpec& l : c.lights) {
        l.a *= s;
        if (l.kind != ShapeKind::Disc) l.b *= s;
        l.c *= s;
        l.radius *= s;
    }
    for (Quad& q : c.blockers) {
        q.corner *= s;
        q.edge1 *= s;
        q.edge2 *= s;
    }
    return c;
}

const std::vector<ProbeCase>& allCases() {
    static const std::vector<ProbeCase> cases = makeCases();
    return cases;
}

int caseIndex(const std::string& name) {
    return indexIn(allCases(), name);
}

} // namespace mc::grade::lab4cases
