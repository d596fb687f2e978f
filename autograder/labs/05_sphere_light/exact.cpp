#include "exact.h"

#include "core/quadrature.h"

#include <algorithm>
#include <cmath>

namespace mc::grade::lab5cases {

namespace {

struct ConeGeometry {
    double d, sinMax, thetaMax, cosAlpha, sinAlpha; // α: angle between n and the axis
};

ConeGeometry geometry(const Vec3& x, const Vec3& n, const Vec3& centre, double radius) {
    ConeGeometry g;
    const Vec3 v = centre - x;
    g.d = glm::length(v);
    g.sinMax = radius / g.d;
    g.thetaMax = std::asin(std::min(1.0, g.sinMax));
    const Vec3 a = v / g.d;
    g.cosAlpha = std::clamp(glm::dot(n, a), -1.0, 1.0);
    g.sinAlpha = glm::length(glm::cross(n, a));
    return g;
}

// ∫_0^{2π} max(0, A + B cos φ) dφ, B ≥ 0.
double ringIntegral(double A, double B) {
    if (A >= B) return kTwoPi * A;
    if (A <= -B) return 0.0;
    const double phi0 = std::acos(std::clamp(-A / B, -1.0, 1.0));
    return 2.0 * (A * phi0 + B * std::sin(phi0));
}

} // namespace

double coneIrradiance(const Vec3& x, const Vec3& n, const Vec3& centre, double radius) {
    const ConeGeometry g = geometry(x, n, centre, radius);
    auto f = [&](double theta) {
        return ringIntegral(std::cos(theta) * g.cosAlpha, std::sin(theta) * g.sinAlpha) *
               std::sin(theta);
    };
    // Kinks where the horizon starts (A = B) and stops (A = −B) cutting the rings.
    const double alpha = std::atan2(g.sinAlpha, g.cosAlpha);
    std::vector<double> cuts = {0.0, g.thetaMax};
    for (double k : {kPi / 2 - alpha, alpha - kPi / 2, kPi / 2 + alpha - kPi, 1.5 * kPi - alpha})
        if (k > 0.0 && k < g.thetaMax) cuts.push_back(k);
    std::sort(cuts.begin(), cuts.end());
    double sum = 0.0;
    for (std::size_t i = 0; i + 1 < cuts.size(); ++i)
        sum += integrate1D(f, cuts[i], cuts[i + 1], 64);
    return sum;
}

double closedFormIrradiance(const Vec3& x, const Vec3& n, const Vec3& centre, double radius) {
    const ConeGeometry g = geometry(x, n, centre, radius);
    return kPi * g.sinMax * g.sinMax * g.cosAlpha;
}

bool whollyAbove(const Vec3& x, const Vec3& n, const Vec3& centre, double radius) {
    const ConeGeometry g = geometry(x, n, centre, radius);
    if (!(g.sinMax < 1.0)) return false;
    return std::atan2(g.sinAlpha, g.cosAlpha) + g.thetaMax < kPi / 2 - 1e-9;
}

Vec3 exactRadiance(const ProbeCase& c) {
    if (c.known == Known::Zero) return Vec3(0.0);
    Vec3 sum(0.0);
    for (const SphereLightSpec& l : c.lights) {
        if (c.known == Known::Bounded) {
            sum += l.radiance * kPi; // E → π·Lₑ as x approaches the sphere from outside
            continue;
        }
        const double e = whollyAbove(c.x, c.n, l.centre, l.radius)
                             ? closedFormIrradiance(c.x, c.n, l.centre, l.radius)
                             : coneIrradiance(c.x, c.n, l.centre, l.radius);
        sum += l.radiance * e;
    }
    return c.albedo * kInvPi * sum;
}

long double exactCosThetaMax(double radius, double distance) {
    const long double s = static_cast<long double>(radius) / static_cast<long double>(distance);
    const long double s2 = s * s;
    return 1.0L - s2 / (1.0L + std::sqrt(1.0L - s2));
}

SampleVariances sampleVariances(const ProbeCase& c, int channel) {
    const SphereLightSpec& l = c.lights.at(0);
    const ConeGeometry g = geometry(c.x, c.n, l.centre, l.radius);
    const double k = c.albedo[channel] * kInvPi * l.radiance[channel];
    const double mean = k * closedFormIrradiance(c.x, c.n, l.centre, l.radius);
    const double cm = std::sqrt((g.d - l.radius) * (g.d + l.radius)) / g.d;
    const double oneMinusCm = g.sinMax * g.sinMax / (1.0 + cm);
    // E_cone[(n·ω)²] = cos²α·E[cos²θ] + sin²α·E[sin²θ]/2, cos θ uniform on [cm, 1].
    const double cos2 = (1.0 + cm + cm * cm) / 3.0;
    const double m2 = g.cosAlpha * g.cosAlpha * cos2 + g.sinAlpha * g.sinAlpha * (1.0 - cos2) / 2;
    const double coneSecond = sqr(k * kTwoPi * oneMinusCm) * m2;
    SampleVariances v;
    v.cone = coneSecond - mean * mean;
    v.naive = coneSecond / oneMinusCm - mean * mean;
    // Area: E[f²] = 4πR²·∫_front (k·cos θ·cos θ′/r²)² dA, over u = cos β ∈ [R/d, 1] (β: angle
    // at the centre from the direction to x), φ averaged in closed form.
    const double R = l.radius, d = g.d;
    auto integrand = [&](double u) {
        const double r2 = d * d + R * R - 2.0 * d * R * u, r = std::sqrt(r2);
        const double cosLight = (d * u - R) / r;
        const double cosTheta2 =
            (sqr(g.cosAlpha * (d - R * u)) + sqr(g.sinAlpha * R) * (1.0 - u * u) / 2.0) /
            r2; // φ-average of cos²θ
        return cosTheta2 * cosLight * cosLight / (r2 * r2) * kTwoPi * R * R;
    };
    const double areaSecond = 4.0 * kPi * R * R * k * k * integrate1D(integrand, R / d, 1.0, 64);
    v.area = areaSecond - mean * mean;
    return v;
}

Vec3 areaWithoutSolidAngle(const ProbeCase& c) {
    Vec3 sum(0.0);
    for (const SphereLightSpec& l : c.lights) {
        const ConeGeometry g = geometry(c.x, c.n, l.centre, l.radius);
        const double R = l.radius, d = g.d;
        // ∫_front cos θ dA, φ-averaged: cos θ = cos α·(d − R u)/r.
        auto integrand = [&](double u) {
            const double r = std::sqrt(d * d + R * R - 2.0 * d * R * u);
            return g.cosAlpha * (d - R * u) / r * kTwoPi * R * R;
        };
        sum += l.radiance * integrate1D(integrand, R / d, 1.0, 64);
    }
    return c.albedo * kInvPi * sum;
}

} // namespace mc::grade::lab5cases
