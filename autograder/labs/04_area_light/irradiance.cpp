#include "irradiance.h"

#include "mc/frame.h"

#include <cmath>
#include <stdexcept>

namespace mc::grade::lab4cases {

std::vector<Vec3> clipToHalfSpace(const std::vector<Vec3>& poly, const Vec3& planeNormal,
                                  double offset) {
    std::vector<Vec3> out;
    const std::size_t k = poly.size();
    for (std::size_t i = 0; i < k; ++i) {
        const Vec3 &a = poly[i], &b = poly[(i + 1) % k];
        double da = glm::dot(a, planeNormal) - offset, db = glm::dot(b, planeNormal) - offset;
        if (da >= 0) out.push_back(a);
        if ((da >= 0) != (db >= 0)) out.push_back(a + (da / (da - db)) * (b - a));
    }
    return out;
}

double polygonIrradiance(const std::vector<Vec3>& poly, const Vec3& x, const Vec3& n) {
    std::vector<Vec3> local;
    for (const Vec3& p : poly)
        local.push_back(p - x);
    local = clipToHalfSpace(local, n, 0.0);
    const std::size_t k = local.size();
    if (k < 3) return 0.0;
    double sum = 0.0;
    for (std::size_t i = 0; i < k; ++i) {
        const Vec3 a = glm::normalize(local[i]), b = glm::normalize(local[(i + 1) % k]);
        const Vec3 c = glm::cross(a, b);
        const double s = glm::length(c);
        if (s == 0.0) continue; // an edge through x's line of sight subtends no angle
        // atan2 keeps the angle accurate for a small, far polygon (acos of ~1 would not).
        sum += std::atan2(s, glm::dot(a, b)) * glm::dot(n, c / s);
    }
    return 0.5 * std::fabs(sum);
}

std::vector<Vec3> lightPolygon(const LightSpec& l) {
    switch (l.kind) {
    case ShapeKind::Quad:
        return {l.a, l.a + l.b, l.a + l.b + l.c, l.a + l.c};
    case ShapeKind::Triangle:
        return {l.a, l.b, l.c};
    case ShapeKind::Disc: {
        const int sides = 4096;
        // Circumradius of the regular polygon with the disc's area.
        const double R = l.radius * std::sqrt(kPi / (0.5 * sides * std::sin(kTwoPi / sides)));
        Frame f(l.b);
        std::vector<Vec3> poly;
        for (int i = 0; i < sides; ++i) {
            double phi = kTwoPi * i / sides;
            poly.push_back(l.a + R * (std::cos(phi) * f.s + std::sin(phi) * f.t));
        }
        return poly;
    }
    case ShapeKind::Sphere:
        break;
    }
    return {};
}

namespace {

Vec3 lightNormal(const LightSpec& l) {
    switch (l.kind) {
    case ShapeKind::Quad:
        return glm::normalize(glm::cross(l.b, l.c));
    case ShapeKind::Triangle:
        return glm::normalize(glm::cross(l.b - l.a, l.c - l.a));
    default:
        return l.b;
    }
}

// The polygon `poly` clipped to the convex polygon `window`, both in one plane with normal nPlane.
std::vector<Vec3> clipToPolygon(std::vector<Vec3> poly, const std::vector<Vec3>& window,
                                const Vec3& nPlane) {
    Vec3 centre(0.0);
    for (const Vec3& w : window)
        centre += w / double(window.size());
    for (std::size_t i = 0; i < window.size() && poly.size() >= 3; ++i) {
        const Vec3 &a = window[i], &b = window[(i + 1) % window.size()];
        Vec3 inward = glm::cross(nPlane, b - a);
        if (glm::dot(inward, centre - a) < 0) inward = -inward;
        poly = clipToHalfSpace(poly, inward, glm::dot(inward, a));
    }
    return poly;
}

} // namespace

Vec3 exactRadiance(const ProbeCase& c) {
    Vec3 irradiance(0.0);
    for (const LightSpec& l : c.lights) {
        const Vec3 nl = lightNormal(l);
        // Only the front side emits: x must lie strictly on the +normal side of the light.
        if (glm::dot(nl, c.x - l.a) <= 0.0) continue;
        const std::vector<Vec3> poly = lightPolygon(l);
        double e = polygonIrradiance(poly, c.x, c.n);
        for (const Quad& q : c.blockers) {
            // Project the blocker's corners from x onto the light's plane. A blocker behind the
            // light (t < 1: farther from x than the light's plane) hides nothing.
            std::vector<Vec3> shadow;
            int behind = 0;
            for (const Vec3& v :
                 {q.corner, q.corner + q.edge1, q.corner + q.edge1 + q.edge2, q.corner + q.edge2}) {
                double t = glm::dot(nl, l.a - c.x) / glm::dot(nl, v - c.x);
                behind += !(t > 1.0);
                shadow.push_back(c.x + t * (v - c.x));
            }
            if (behind == 4) continue;
            if (behind != 0)
                throw std::logic_error("lab 4 case " + c.name +
                                       ": a blocker straddles a light's plane");
            std::vector<Vec3> hidden = clipToPolygon(shadow, poly, nl);
            if (hidden.size() >= 3) e -= polygonIrradiance(hidden, c.x, c.n);
        }
        irradiance += std::fmax(e, 0.0) * l.radiance;
    }
    return c.albedo * kInvPi * irradiance;
}

} // namespace mc::grade::lab4cases

#include "core/quadrature.h"

namespace mc::grade::lab4cases {

double jitteredVariance(const ProbeCase& c, int k, int channel) {
    if (c.lights.size() != 1 || c.lights[0].kind != ShapeKind::Quad || !c.blockers.empty())
        throw std::logic_error("jitteredVariance: case " + c.name +
                               " is not one unoccluded quad light");
    const LightSpec& l = c.lights[0];
    const Vec3 nl = glm::normalize(glm::cross(l.b, l.c));
    const double area = glm::length(glm::cross(l.b, l.c));
    const double scale = c.albedo[channel] * kInvPi * l.radiance[channel] * area;
    // One sample's value at light coordinates (u, v).
    auto f = [&](double u, double v) {
        Vec3 d = l.a + u * l.b + v * l.c - c.x;
        double r2 = glm::dot(d, d), r = std::sqrt(r2);
        double cosX = glm::dot(c.n, d) / r, cosL = -glm::dot(nl, d) / r;
        return cosX > 0 && cosL > 0 ? scale * cosX * cosL / r2 : 0.0;
    };
    double total = 0.0;
    for (int i = 0; i < k; ++i) {
        for (int j = 0; j < k; ++j) {
            const double u0 = double(i) / k, u1 = double(i + 1) / k;
            const double v0 = double(j) / k, v1 = double(j + 1) / k;
            auto moment = [&](int power) {
                return integrate1D(
                    [&](double u) {
                        return integrate1D([&](double v) { return std::pow(f(u, v), power); }, v0,
                                           v1, 2);
                    },
                    u0, u1, 2);
            };
            const double cellArea = 1.0 / (double(k) * k);
            const double m1 = moment(1) / cellArea, m2 = moment(2) / cellArea;
            total += m2 - m1 * m1;
        }
    }
    return total / (double(k) * k * double(k) * k);
}

} // namespace mc::grade::lab4cases
