#include "cases.h"

#include "mc/frame.h"

#include <cmath>
#include <stdexcept>

namespace mc::grade::lab5cases {

const std::vector<double> kGridSizes = {1e-6, 1e-3, 0.1, 0.5, 0.9, 0.999};
const std::vector<double> kGridElevations = {kPi / 2, kPi / 6, 0.0, -1.0};

namespace {

int indexIn(const std::vector<ProbeCase>& cases, const std::string& name) {
    std::string known;
    for (std::size_t i = 0; i < cases.size(); ++i) {
        if (cases[i].name == name) return int(i);
        known += (i ? ", " : "") + cases[i].name;
    }
    throw std::invalid_argument("no lab 5 probe case '" + name + "'; the cases are: " + known);
}

ProbeCase plain(const std::string& name, const Vec3& x, const Vec3& n,
                std::vector<SphereLightSpec> lights) {
    ProbeCase c;
    c.name = name;
    c.x = x;
    c.n = glm::normalize(n);
    c.lights = std::move(lights);
    return c;
}

// Radiance that makes a sphere of sin θmax = s give an irradiance of about `e` (π·L·s² = e).
double radianceFor(double s, double e) {
    return e / (kPi * s * s);
}

std::vector<ProbeCase> makeCases() {
    const Vec3 up(0, 0, 1), origin(0, 0, 0);
    std::vector<ProbeCase> cases;

    // Wholly above the horizon, unoccluded: E = π·L·sin²θmax·cos θc.
    cases.push_back(plain("overhead", origin, up, {{{0, 0, 2}, 0.5, {4, 4, 4}}}));
    cases.push_back(plain("offset_tilted", {0.3, -0.2, 0}, {0.2, 0.1, 1},
                          {{{-0.5, 0.4, 1.5}, 0.4, {3, 5, 7}}}));
    cases.push_back(plain("large_near", origin, up, {{{0.2, 0, 1.2}, 1.0, {2, 2, 2}}}));
    {
        // R/d = 0.0062: a uniform direction hits it with probability 1.9e-5, too rarely to test.
        ProbeCase c = plain("small_far", {0.1, 0, 0}, up, {{{1, 0.5, 8}, 0.05, {300, 300, 300}}});
        c.naiveTestable = false;
        cases.push_back(c);
    }
    // Two sphere lights add up; a quad light in the scene is lab 4's and must be skipped.
    cases.push_back(plain("two_lights", origin, up,
                          {{{-1, 0, 2}, 0.3, {8, 2, 2}}, {{1, 0.5, 1.5}, 0.2, {1, 1, 9}}}));
    {
        ProbeCase c = plain("quad_light_ignored", origin, up, {{{0, 0, 2}, 0.4, {4, 4, 4}}});
        c.quadLight = true;
        cases.push_back(c);
    }
    // Partly below the horizon (exact by quadrature).
    cases.push_back(plain("below_horizon", origin, {1, 0, 0.3}, {{{0, 0, 1.5}, 0.6, {4, 4, 4}}}));
    cases.push_back(plain("mostly_below", origin, up, {{{2, 0, -0.3}, 0.5, {6, 6, 6}}}));
    cases.push_back(plain("on_horizon", origin, up, {{{1.5, 0, 0}, 0.5, {5, 5, 5}}}));
    // Tiny, far spheres: R/d = 1e-5 and 1e-6.
    for (double s : {1e-5, 1e-6}) {
        const Vec3 c(0.3, 0, 1);
        const double d = glm::length(c);
        const double L = radianceFor(s, 2.0);
        ProbeCase t =
            plain(s > 5e-6 ? "tiny_1e-5" : "tiny_1e-6", origin, up, {{c, s * d, {L, L, L}}});
        t.naiveTestable = false;
        cases.push_back(t);
    }
    // x on the light, inside it, a hair outside it, the light below the horizon or blocked.
    {
        ProbeCase c = plain("on_surface", origin, up, {{{0, 0, 0.5}, 0.5, {2, 2, 2}}});
        c.known = Known::Bounded;
        cases.push_back(c);
        c = plain("inside", origin, up, {{{0, 0, 0.2}, 0.5, {2, 2, 2}}});
        c.known = Known::Zero;
        cases.push_back(c);
        c = plain("just_outside", origin, up, {{{0, 0, 0.5000005}, 0.5, {2, 2, 2}}});
        c.areaTestable = false;
        cases.push_back(c);
        c = plain("wholly_below", origin, up, {{{0.5, 0, -2}, 0.5, {2, 2, 2}}});
        c.known = Known::Zero;
        cases.push_back(c);
        c = plain("umbra", origin, up, {{{0, 0, 2}, 0.3, {4, 4, 4}}});
        c.blockers.push_back(Quad{{-1, -1, 1}, {0, 2, 0}, {2, 0, 0}});
        c.known = Known::Zero;
        cases.push_back(c);
    }
    // The stress grid: R/d from 1e-6 to 0.999 at d = 1, the centre from overhead down to the
    // horizon and below it.
    const Vec3 x(0.2, 0.1, 0);
    for (std::size_t i = 0; i < kGridSizes.size(); ++i)
        for (std::size_t j = 0; j < kGridElevations.size(); ++j) {
            const double s = kGridSizes[i];
            const double e = kGridElevations[j] < 0 ? -0.5 * std::asin(s) : kGridElevations[j];
            const Vec3 dir(std::cos(e) * std::cos(0.7), std::cos(e) * std::sin(0.7), std::sin(e));
            const double L = radianceFor(s, 1.0);
            ProbeCase c = plain("grid_" + std::to_string(i) + "_" + std::to_string(j), x, up,
                                {{x + dir, s, {L, L, L}}});
            c.naiveTestable = s >= 0.1;
            c.areaTestable = s <= 0.5; // nearer and larger: heavy-tailed 1/r² weights
            cases.push_back(c);
        }
    // Singular frames: the normal and the cone's axis exactly on each coordinate axis, and
    // within 1e-12 of it (the normal tilted toward the next axis, the light's centre toward the
    // third), where a frame built by hand (a cross product with a fixed up vector, a division
    // by 1 + n.z) breaks.
    const char* axisName[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k)
        for (double sign : {1.0, -1.0}) {
            Vec3 a(0.0), b(0.0), t(0.0);
            a[k] = sign;
            b[(k + 1) % 3] = 1.0;
            t[(k + 2) % 3] = 1.0;
            const std::string name = std::string("axis_") + (sign > 0 ? "+" : "-") + axisName[k];
            cases.push_back(plain(name, origin, a, {{2.0 * a, 0.5, {2, 2, 2}}}));
            cases.push_back(plain(name + "_1e-12", origin, a + 1e-12 * b,
                                  {{2.0 * (a + 1e-12 * t), 0.5, {2, 2, 2}}}));
        }
    return cases;
}

} // namespace

const std::vector<ProbeCase>& allCases() {
    static const std::vector<ProbeCase> cases = makeCases();
    return cases;
}

int caseIndex(const std::string& name) {
    return indexIn(allCases(), name);
}

const std::vector<double>& coneCosines() {
    // The last: the cone of a sphere with R/d = 1e-3, 1 − cos θmax ≈ 5e-7.
    static const std::vector<double> c = {-1.0, 0.0, 0.6, 0.99, 1.0 - 5.000001250000625e-7};
    return c;
}

const std::vector<SizeInput>& precisionInputs() {
    static const std::vector<SizeInput> inputs = [] {
        std::vector<SizeInput> v;
        // R/d spread log-uniformly over [1e-7, 1e-5], at distances from 0.5 to 3e3.
        for (int i = 0; i < 24; ++i) {
            const double s = 1e-7 * std::pow(100.0, (i + 0.37 * (i % 5) / 5.0) / 24.0);
            const double d = 0.5 * std::pow(6000.0, ((i * 7) % 24) / 23.0);
            v.push_back({s * d, d});
        }
        for (double s : {1e-3, 0.1, 0.5, 0.9, 0.999, 0.999999})
            v.push_back({s * 1.7, 1.7});
        v.push_back({3e-4, 2e6}); // R/d = 1.5e-10... a far star: cos θmax rounds to 1
        return v;
    }();
    return inputs;
}

} // namespace mc::grade::lab5cases
