#include "exact.h"

#include "core/quadrature.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <mutex>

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

long double exactOneMinusCosThetaMax(double radius, double distance) {
    const long double s = static_cast<long double>(radius) / static_cast<long double>(distance);
    const long double s2 = s * s;
    return s2 / (1.0L + std::sqrt(1.0L - s2));
}

long double exactCosThetaMax(double radius, double distance) {
    return 1.0L - exactOneMinusCosThetaMax(radius, distance);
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

bool naiveLawKnown(const ProbeCase& c) {
    if (c.known != Known::Exact || !c.blockers.empty() || c.lights.empty()) return false;
    for (std::size_t i = 0; i < c.lights.size(); ++i) {
        const SphereLightSpec& l = c.lights[i];
        const double d = glm::length(l.centre - c.x);
        if (!(d > l.radius)) return false;
        // A direction must reach at most one light: the lights' cones seen from x are disjoint
        // (the angle between two centres exceeds the sum of their half-angles).
        for (std::size_t j = 0; j < i; ++j) {
            const SphereLightSpec& o = c.lights[j];
            const double e = glm::length(o.centre - c.x);
            const double between = std::acos(
                std::clamp(glm::dot(l.centre - c.x, o.centre - c.x) / (d * e), -1.0, 1.0));
            if (!(between > std::asin(l.radius / d) + std::asin(o.radius / e))) return false;
        }
    }
    return true;
}

double naiveMaxWeight(const ProbeCase& c, int channel) {
    double most = 0.0;
    for (const SphereLightSpec& l : c.lights)
        most = std::max(most, 2.0 * c.albedo[channel] * l.radiance[channel]);
    return most;
}

namespace {

constexpr int kCosineBins = 4096;

// The probability that one naive sample hits light l with n·ω in each of kCosineBins equal
// bins of [0, 1], by quadrature over the cone's rings (the φ range of each ring above the
// horizon in closed form), computed once per geometry.
std::vector<double> naiveCosineBins(const ProbeCase& c, const SphereLightSpec& l) {
    static std::mutex mutex;
    static std::map<std::array<double, 10>, std::vector<double>> cache;
    const std::array<double, 10> key = {c.x.x, c.x.y,      c.x.z,      c.n.x,      c.n.y,
                                        c.n.z, l.centre.x, l.centre.y, l.centre.z, l.radius};
    std::lock_guard<std::mutex> lock(mutex);
    auto found = cache.find(key);
    if (found != cache.end()) return found->second;
    const ConeGeometry g = geometry(c.x, c.n, l.centre, l.radius);
    std::vector<double> bins(kCosineBins, 0.0);
    auto add = [&](double cosine, double mass) {
        const int k = std::clamp(int(cosine * kCosineBins), 0, kCosineBins - 1);
        bins[std::size_t(k)] += mass;
    };
    // Gauss–Legendre nodes on [a, b], `pieces` pieces of 10 nodes, as (x, weight).
    auto nodes = [](double a, double b, int pieces) {
        static const double x[5] = {0.1488743389816312, 0.4333953941292472, 0.6794095682990244,
                                    0.8650633666889845, 0.9739065285171717};
        static const double w[5] = {0.2955242247147529, 0.2692667193099963, 0.2190863625159820,
                                    0.1494513491505806, 0.0666713443086881};
        std::vector<std::pair<double, double>> out;
        const double h = (b - a) / pieces;
        for (int p = 0; p < pieces; ++p) {
            const double mid = a + (p + 0.5) * h, half = 0.5 * h;
            for (int i = 0; i < 5; ++i) {
                out.push_back({mid - half * x[i], half * w[i]});
                out.push_back({mid + half * x[i], half * w[i]});
            }
        }
        return out;
    };
    const double alpha = std::atan2(g.sinAlpha, g.cosAlpha);
    std::vector<double> cuts = {0.0, g.thetaMax};
    for (double k : {kPi / 2 - alpha, alpha - kPi / 2, kPi / 2 + alpha - kPi, 1.5 * kPi - alpha})
        if (k > 0.0 && k < g.thetaMax) cuts.push_back(k);
    std::sort(cuts.begin(), cuts.end());
    for (std::size_t i = 0; i + 1 < cuts.size(); ++i)
        for (const auto& [theta, wt] : nodes(cuts[i], cuts[i + 1], 64)) {
            const double A = std::cos(theta) * g.cosAlpha, B = std::sin(theta) * g.sinAlpha;
            if (A <= -B) continue;
            const double phi0 = A >= B ? kPi : std::acos(std::clamp(-A / B, -1.0, 1.0));
            for (const auto& [phi, wp] : nodes(0.0, phi0, 16))
                add(A + B * std::cos(phi), 2.0 * wt * wp * std::sin(theta) / kTwoPi);
        }
    cache.emplace(key, bins);
    return bins;
}

} // namespace

double naiveMgfMinusOne(const ProbeCase& c, int channel, double s) {
    // Each bin's weight taken at the end that makes e^{sW} larger (its top for s > 0, its
    // bottom for s < 0): an upper bound on E[e^{sW}] within 1/4096 of W's range, so the
    // Chernoff bound built on it stays a bound.
    // The lights' cones are disjoint, so a sample hits one light or none: E[e^{sW}] − 1 is the
    // sum over the lights of each one's hits.
    double sum = 0.0;
    for (const SphereLightSpec& l : c.lights) {
        const std::vector<double> bins = naiveCosineBins(c, l);
        const double lambda = s * 2.0 * c.albedo[channel] * l.radiance[channel];
        for (int k = 0; k < kCosineBins; ++k) {
            if (bins[std::size_t(k)] == 0.0) continue;
            const double cosine = double(k + (s > 0.0 ? 1 : 0)) / kCosineBins;
            sum += bins[std::size_t(k)] * std::expm1(lambda * cosine);
        }
    }
    return sum;
}

HypothesisTest naiveMeanTest(const ProbeCase& c, int channel, double mean, std::size_t reps,
                             int samples) {
    HypothesisTest h;
    h.test = "Chernoff bound on the sum of the naive samples (exact law of one sample)";
    const double n = double(reps) * double(samples);
    const double mu = exactRadiance(c)[channel];
    if (!(n >= 1.0) || !std::isfinite(mean)) {
        h.reason = "no finite estimates";
        return h;
    }
    const double wMax = naiveMaxWeight(c, channel);
    if (!(wMax > 0.0)) {
        // No light in this channel: every sample is 0.
        h.valid = true;
        h.p = mean == 0.0 ? 1.0 : 0.0;
        h.statistic = mean == 0.0 ? 0.0 : HUGE_VAL;
        h.label = "every sample must be 0";
        return h;
    }
    // g(θ) = θx − K(θ) is concave; its maximum over θ of the sign of x − μ, by golden section
    // on |θ|·wMax ≤ 600 (any θ gives a valid bound; the search only tightens it).
    auto g = [&](double theta) {
        return theta * mean - std::log1p(naiveMgfMinusOne(c, channel, theta));
    };
    const double edge = (mean >= mu ? 600.0 : -600.0) / wMax;
    double a = std::min(0.0, edge), b = std::max(0.0, edge);
    const double r = 0.5 * (std::sqrt(5.0) - 1.0);
    double x1 = b - r * (b - a), x2 = a + r * (b - a), g1 = g(x1), g2 = g(x2);
    for (int i = 0; i < 48; ++i) {
        if (g1 < g2) {
            a = x1;
            x1 = x2;
            g1 = g2;
            x2 = a + r * (b - a);
            g2 = g(x2);
        } else {
            b = x2;
            x2 = x1;
            g2 = g1;
            x1 = b - r * (b - a);
            g1 = g(x1);
        }
    }
    const double rate = std::max({0.0, g1, g2, g(edge)});
    h.valid = true;
    h.statistic = n * rate;
    h.p = std::min(1.0, 2.0 * std::exp(-n * rate));
    h.label = "n·I = " + formatNumber(n * rate) + " over " + formatNumber(n, 6) + " samples";
    return h;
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
