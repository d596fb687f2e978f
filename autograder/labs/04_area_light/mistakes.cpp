#include "mistakes.h"

#include "core/quadrature.h"
#include "mc/frame.h"

#include <cmath>

namespace mc::grade::lab4cases {

namespace {

// Which terms of the integrand a mistake gets wrong.
struct Variant {
    bool cosLight = true;     ///< false: cos θ′ forgotten
    bool invR2 = true;        ///< false: 1/r² forgotten
    bool area = true;         ///< false: not divided by the area pdf (the area factor missing)
    bool absCosLight = false; ///< true: the back side emits too
    double brdf = kInvPi;     ///< ρ times this
};

// ∫ over light l of the variant's integrand per unit radiance, by quadrature over a
// parameterisation of the light (pieces × pieces Gauss–Legendre panels).
double integrateLight(const LightSpec& l, const ProbeCase& c, const Variant& v) {
    Vec3 nl;
    double area;
    std::function<Vec3(double, double)> point;
    std::function<double(double, double)> jacobian; // dA per du dv
    switch (l.kind) {
    case ShapeKind::Quad:
        nl = glm::normalize(glm::cross(l.b, l.c));
        area = glm::length(glm::cross(l.b, l.c));
        point = [&](double u, double w) { return l.a + u * l.b + w * l.c; };
        jacobian = [area](double, double) { return area; };
        break;
    case ShapeKind::Triangle: {
        const Vec3 e1 = l.b - l.a, e2 = l.c - l.b;
        nl = glm::normalize(glm::cross(e1, e2));
        area = 0.5 * glm::length(glm::cross(e1, e2));
        // Duffy's map from the square: a + u·(e1 + w·e2), Jacobian 2·area·u.
        point = [&l, e1, e2](double u, double w) { return l.a + u * (e1 + w * e2); };
        jacobian = [area](double u, double) { return 2.0 * area * u; };
        break;
    }
    case ShapeKind::Disc: {
        nl = l.b;
        area = kPi * l.radius * l.radius;
        Frame f(l.b);
        point = [&l, f](double u, double w) {
            double r = u * l.radius, phi = kTwoPi * w;
            return l.a + r * (std::cos(phi) * f.s + std::sin(phi) * f.t);
        };
        jacobian = [&l](double u, double) { return kTwoPi * l.radius * l.radius * u; };
        break;
    }
    default:
        return 0.0;
    }
    auto g = [&](double u, double w) {
        Vec3 d = point(u, w) - c.x;
        double r2 = glm::dot(d, d), r = std::sqrt(r2);
        double cosX = glm::dot(c.n, d) / r, cosL = -glm::dot(nl, d) / r;
        if (v.absCosLight) cosL = std::fabs(cosL);
        if (cosX <= 0 || cosL <= 0) return 0.0;
        return cosX * (v.cosLight ? cosL : 1.0) / (v.invR2 ? r2 : 1.0) * jacobian(u, w);
    };
    const int pieces = 24;
    double integral = integrate1D(
        [&](double u) { return integrate1D([&](double w) { return g(u, w); }, 0, 1, pieces); }, 0,
        1, pieces);
    return v.area ? integral : integral / area;
}

Vec3 integrate(const ProbeCase& c, const Variant& v) {
    Vec3 sum(0.0);
    for (const LightSpec& l : c.lights)
        sum += integrateLight(l, c, v) * l.radiance;
    return c.albedo * v.brdf * sum;
}

} // namespace

Vec3 integrateOverLights(const ProbeCase& c) {
    return integrate(c, Variant{});
}

const std::vector<MeanMistake>& meanMistakes() {
    auto variant = [](Variant v) { return [v](const ProbeCase& c) { return integrate(c, v); }; };
    static const std::vector<MeanMistake> mistakes = {
        {"cos θ′ forgotten: the light's own cosine (its normal against the direction to x) is "
         "missing",
         variant(Variant{false, true, true, false, kInvPi})},
        {"r² forgotten: the estimate is not divided by the squared distance to the light point",
         variant(Variant{true, false, true, false, kInvPi})},
        {"not divided by the area pdf: the light's area A (pdf 1/A) is missing",
         variant(Variant{true, true, false, false, kInvPi})},
        {"ρ in place of ρ/π: the diffuse BRDF is ρ/π",
         variant(Variant{true, true, true, false, 1.0})},
        {"ρ/π² in place of ρ/π: divided by π twice",
         variant(Variant{true, true, true, false, kInvPi * kInvPi})},
        {"the light's back side emits: |cos θ′| or no test of which side faces x",
         variant(Variant{true, true, true, true, kInvPi})},
        {"several lights averaged instead of summed: divided by the number of lights",
         [](const ProbeCase& c) { return integrate(c, Variant{}) / double(c.lights.size()); }},
        {"only the first light counted",
         [](const ProbeCase& c) {
             ProbeCase first = c;
             first.lights.resize(1);
             return integrate(first, Variant{});
         }},
        {"only the last light counted",
         [](const ProbeCase& c) {
             ProbeCase last = c;
             last.lights = {c.lights.back()};
             return integrate(last, Variant{});
         }},
        {"every shadow ray is blocked: it runs past the light point (tMax = ∞ hits the light "
         "itself, or what lies behind it) or starts below x's surface",
         [](const ProbeCase&) { return Vec3(0.0); }},
    };
    return mistakes;
}

} // namespace mc::grade::lab4cases
