// Lab 6's shared grading inputs and mathematics (header only: compiled into the probe, which
// evaluates the student's functions at these inputs, and into the judge, which computes what
// they must give). Everything about the Phong lobe the judge relies on is here, once.
#pragma once

#include "core/quadrature.h"
#include "mc/frame.h"
#include "mc/math.h"
#include "mc/rng.h"

#include <array>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace mc::grade::lab6 {

/// The exponents of the distribution, Jacobian and pdf tests.
inline const std::vector<double>& lobeExponents() {
    static const std::vector<double> e = {1, 10, 100, 1000, 10000};
    return e;
}

/// n uniform points of [0, 1)², from mc::Rng(seed, stream).
inline std::vector<Vec2> uniformInputs(std::uint64_t seed, std::uint64_t stream, std::size_t n) {
    Rng rng(seed, stream);
    std::vector<Vec2> u(n);
    for (Vec2& p : u) {
        p.x = rng.uniform();
        p.y = rng.uniform();
    }
    return u;
}

/// The Jacobian test's inputs: away from u.x = 0 (where sin θ ∝ √u has an infinite slope) and
/// from the edges, so that every stencil point stays inside [0, 1)².
inline std::vector<Vec2> jacobianInputs(std::uint64_t seed, std::size_t n) {
    std::vector<Vec2> u = uniformInputs(seed, 0x6a6, n);
    for (Vec2& p : u)
        p = Vec2(0.02, 0.02) + 0.96 * p;
    return u;
}
inline constexpr double kJacobianStep = 1e-5;
/// u, u + h·x̂, u − h·x̂, u + h·ŷ, u − h·ŷ.
inline std::array<Vec2, 5> jacobianStencil(Vec2 u) {
    const double h = kJacobianStep;
    return {u, u + Vec2(h, 0), u - Vec2(h, 0), u + Vec2(0, h), u - Vec2(0, h)};
}

/// Stress inputs: u.x at 0, tiny, 1/2 and the largest doubles below 1; u.y at 0, the quarters
/// and just below 1; exponents 0 (the uniform hemisphere) to 1e7.
inline std::vector<Vec2> stressInputs() {
    const double xs[] = {0.0, 1e-300, 1e-16, 1e-8, 0.5, 1.0 - 0x1p-32, kOneMinusEpsilon};
    const double ys[] = {0.0, 0.25, 0.5, 0.75, kOneMinusEpsilon};
    std::vector<Vec2> u;
    for (double x : xs)
        for (double y : ys)
            u.push_back({x, y});
    return u;
}
inline const std::vector<double>& stressExponents() {
    static const std::vector<double> e = {0, 1e-3, 0.5, 1, 37, 1e4, 1e6, 1e7};
    return e;
}

// ---------------------------------------------------------------------------------------------
// Quadrature

/// ∫_a^b f by composite 10-point Gauss-Legendre on `pieces` equal pieces.
inline double gaussLegendre(const std::function<double(double)>& f, double a, double b,
                            int pieces) {
    double sum = 0.0;
    const double h = (b - a) / pieces;
    for (int p = 0; p < pieces; ++p) {
        const double c = a + (p + 0.5) * h, r = 0.5 * h;
        for (int k = 0; k < 5; ++k)
            sum += r * kGauss10Weights[k] *
                   (f(c - r * kGauss10Nodes[k]) + f(c + r * kGauss10Nodes[k]));
    }
    return sum;
}

/// ∫₀^αmax g(α) dα for an integrand concentrated near α = 0 with width ~1/√(m+1): pieces
/// graded geometrically from 1/(16√(m+1)) up, so the lobe of every exponent is resolved.
inline double lobeAngleIntegral(const std::function<double(double)>& g, double m, double alphaMax) {
    double sum = 0.0, a = 0.0, b = 1.0 / (16.0 * std::sqrt(m + 1.0));
    while (a < alphaMax) {
        const double end = std::fmin(b, alphaMax);
        sum += gaussLegendre(g, a, end, 2);
        a = end;
        b *= 2.0;
    }
    return sum;
}

/// The angle between the lobe's axis r and the normal: r = (sin θr, 0, cos θr) in the normal's
/// frame. At lobe angle α and azimuth φ about r, cos θᵢ = a cos α + b sin α with a = cos θr,
/// b = sin θr cos φ; it is positive for α < atan2(b, a) + π/2.
inline double horizonAngle(double thetaR, double phi) {
    const double a = std::cos(thetaR), b = std::sin(thetaR) * std::cos(phi);
    return std::atan2(b, a) + 0.5 * kPi;
}

/// What a lobe integral integrates: g(cos θᵢ, cos α) over the lobe about r (the hemisphere
/// cos α > 0), against dω, on the part above the surface only (aboveOnly) or all of it.
/// ∫ g dω = ∫dφ ∫ g sin α dα, split at the horizon crossing and at φ = π/2, 3π/2 (where the
/// crossing's angle has a kink), so every piece is smooth.
inline double lobeIntegral(double thetaR, double m,
                           const std::function<double(double cosI, double cosA)>& g,
                           bool aboveOnly) {
    auto overAlpha = [&](double phi) {
        const double a = std::cos(thetaR), b = std::sin(thetaR) * std::cos(phi);
        auto integrand = [&](double alpha) {
            return g(a * std::cos(alpha) + b * std::sin(alpha), std::cos(alpha)) * std::sin(alpha);
        };
        const double cut = std::fmin(horizonAngle(thetaR, phi), 0.5 * kPi);
        double s = lobeAngleIntegral(integrand, m, cut);
        if (!aboveOnly && cut < 0.5 * kPi) s += gaussLegendre(integrand, cut, 0.5 * kPi, 8);
        return s;
    };
    return gaussLegendre(overAlpha, 0.0, 0.5 * kPi, 24) +
           gaussLegendre(overAlpha, 0.5 * kPi, 1.5 * kPi, 48) +
           gaussLegendre(overAlpha, 1.5 * kPi, 2.0 * kPi, 24);
}

/// The directional albedo ∫ f cos⁺θᵢ dω of the normalized Phong lobe (k_s = 1) of exponent m
/// whose mirror direction is θr from the normal: 1 at θr = 0 for every m.
inline double phongAlbedo(double thetaR, double m) {
    return lobeIntegral(
        thetaR, m,
        [m](double cosI, double cosA) {
            return cosI > 0.0 ? (m + 2.0) * kInv2Pi * std::pow(cosA, m) * cosI : 0.0;
        },
        true);
}

/// Where the probe evaluates the student's phongBrdf for the energy test, and how: the nodes
/// and weights of lobeIntegral, as world directions about the normal (0, 0, 1), for wo at θr
/// from the normal in the x-z plane. Visits node (wi, weight) in order; Σ weight·g(wi) is the
/// integral of g over the part of the lobe above the surface.
inline void forEachLobeNode(double thetaR, double m,
                            const std::function<void(const Vec3& wi, double weight)>& visit) {
    const Vec3 r(std::sin(thetaR), 0.0, std::cos(thetaR));
    const Frame frame(r);
    double phiNow = 0.0;
    const auto& x = kGauss10Nodes;
    const auto& w = kGauss10Weights;
    auto nodes = [&](double a, double b, int pieces, const std::function<void(double, double)>& f) {
        const double h = (b - a) / pieces;
        for (int p = 0; p < pieces; ++p) {
            const double c = a + (p + 0.5) * h, rr = 0.5 * h;
            for (int k = 0; k < 5; ++k) {
                f(c - rr * x[k], rr * w[k]);
                f(c + rr * x[k], rr * w[k]);
            }
        }
    };
    auto alphaNodes = [&](double cut, double phiWeight) {
        double a = 0.0, b = 1.0 / (16.0 * std::sqrt(m + 1.0));
        while (a < cut) {
            const double end = std::fmin(b, cut);
            nodes(a, end, 2, [&](double alpha, double wa) {
                const Vec3 local(std::sin(alpha) * std::cos(phiNow),
                                 std::sin(alpha) * std::sin(phiNow), std::cos(alpha));
                visit(frame.toWorld(local), phiWeight * wa * std::sin(alpha));
            });
            a = end;
            b *= 2.0;
        }
    };
    // Azimuth about r measured from the frame's s axis: horizonAngle measures it from the
    // direction of the normal's tilt, so express the cut through the world direction instead.
    auto cutAt = [&](double phi) {
        const Vec3 d = std::cos(phi) * frame.s + std::sin(phi) * frame.t; // ⟂ r, unit
        const double a = r.z, b = d.z; // cos θᵢ = a cos α + b sin α
        return std::fmin(std::atan2(b, a) + 0.5 * kPi, 0.5 * kPi);
    };
    // The cut's kinks are where b = d.z = 0: the azimuths of the two directions ⟂ r and ⟂ z.
    const Vec3 k = glm::cross(r, Vec3(0, 0, 1));
    double phi0 =
        glm::length(k) > 1e-12 ? std::atan2(glm::dot(k, frame.t), glm::dot(k, frame.s)) : 0.0;
    if (phi0 < 0.0) phi0 += kPi;
    const double breaks[3] = {0.0, phi0, phi0 + kPi};
    const double ends[3] = {phi0, phi0 + kPi, kTwoPi};
    for (int i = 0; i < 3; ++i) {
        const int pieces = std::max(1, int(std::lround(48.0 * (ends[i] - breaks[i]) / kPi)));
        if (!(ends[i] > breaks[i])) continue;
        nodes(breaks[i], ends[i], pieces, [&](double phi, double wphi) {
            phiNow = phi;
            alphaNodes(cutAt(phi), wphi);
        });
    }
}

/// The exponents and mirror angles of the energy test.
inline const std::vector<double>& energyExponents() {
    static const std::vector<double> e = {0, 1, 10, 100, 1000, 10000};
    return e;
}
inline const std::vector<double>& energyAngles() {
    static const std::vector<double> a = {0.0, 0.3, 0.7, 1.0, 1.3, 1.5, 1.56};
    return a;
}

// ---------------------------------------------------------------------------------------------
// The glossy estimator's probe cases: the point x at the origin inside a closed box of six
// inward-facing quad lights of radiance L (a white furnace: every direction above the surface
// meets a light), so the exact mean is L·k_s·albedo(θr, n).

struct FurnaceCase {
    std::string name;
    Vec3 normal;   ///< x's unit normal
    double thetaR; ///< angle of wo (and of the mirror direction) from the normal
    double exponent;
    Vec3 specular{0.9, 0.7, 0.5};
    Vec3 radiance{1.0, 0.8, 1.2};
    /// wo in the world: θr from the normal, toward the normal's frame's s axis.
    Vec3 wo() const {
        const Frame f(normal);
        return std::sin(thetaR) * f.s + std::cos(thetaR) * f.n;
    }
};

inline const std::vector<FurnaceCase>& furnaceCases() {
    const Vec3 up(0, 0, 1), tilted = glm::normalize(Vec3(0.3, -0.2, 1.0));
    static const std::vector<FurnaceCase> cases = {
        {"normal_n1", up, 0.0, 1},
        {"normal_n100", tilted, 0.0, 100},
        {"normal_n10000", up, 0.0, 10000},
        {"oblique60_n1", tilted, kPi / 3, 1},
        {"oblique60_n10", up, kPi / 3, 10},
        {"oblique45_n100", tilted, kPi / 4, 100},
        {"oblique45_n1000", up, kPi / 4, 1000},
        {"grazing85_n10", tilted, 85.0 * kPi / 180.0, 10},
    };
    return cases;
}

/// The singular configurations of the stress test, where a frame built by hand breaks (a
/// cross product with a fixed up vector, a division by 1 + n.z): inside the furnace, for each
/// coordinate axis a (±x, ±y, ±z) and b the next axis, (1) normal incidence with n = wo = a
/// (the mirror direction exactly a); (2) the same with n = wo tilted 1e-12 toward b; (3) the
/// normal halfway between a and b with wo = b, so that the mirror direction is a to rounding;
/// and last a control with a generic normal, which a diagnosis of the frame compares against.
struct SingularCase {
    std::string name;
    Vec3 normal, wo;
    double exponent;
};
inline const std::vector<SingularCase>& singularCases() {
    static const std::vector<SingularCase> cases = [] {
        std::vector<SingularCase> v;
        const char* axisName[3] = {"x", "y", "z"};
        for (int k = 0; k < 3; ++k)
            for (double sign : {1.0, -1.0}) {
                Vec3 a(0.0), b(0.0);
                a[k] = sign;
                b[(k + 1) % 3] = 1.0;
                const std::string an = std::string(sign > 0 ? "+" : "-") + axisName[k];
                const double e = k == 1 ? 1000.0 : 10.0;
                v.push_back({"mirror and normal exactly " + an, a, a, e});
                const Vec3 t = glm::normalize(a + 1e-12 * b);
                v.push_back({"mirror and normal within 1e-12 of " + an, t, t, e});
                v.push_back({"mirror on " + an + " (normal halfway to the next axis)",
                             glm::normalize(a + b), b, e});
            }
        // The control, last: a generic normal at normal incidence, where no frame is singular.
        const Vec3 g = glm::normalize(Vec3(0.3, -0.2, 1.0));
        v.push_back({"control: a generic normal at normal incidence", g, g, 10.0});
        return v;
    }();
    return cases;
}
inline constexpr int kSingularReps = 64;

/// The half side of the furnace box (its faces overlap by 2% so no ray escapes at an edge).
inline constexpr double kFurnaceHalfSide = 1.0;

// ---------------------------------------------------------------------------------------------
// The diffuse-hit case: what glossyReflection() gives where its rays meet a diffuse surface, or
// the back of a light. x at the origin, normal +z, seen at normal incidence (wo = +z, so the
// lobe's axis is +z), under a square frame D of diffuse quads (albedo ρ, outer half side
// kDiffuseHalfSide, in the plane z = kDiffuseHeight) whose hole, of half side kBackLightHalfSide,
// is a light facing up, away from x: its back side, which emits nothing, is what the rays near
// the lobe's axis meet. D is lit only by a square light (radiance Lₑ, half side
// kHitLightHalfSide, in the plane z = kHitLightHeight < 0, facing +z) from below, through x's
// plane, which holds no geometry (the glossy rays go up and never meet that light). D is built
// facing x (normal −z) or facing away from it (normal +z); the contract turns the hit's normal
// toward the arriving ray, so both give the same answer.
inline constexpr double kDiffuseHalfSide = 2.0, kDiffuseHeight = 1.0, kBackLightHalfSide = 0.3;
inline constexpr double kHitLightHalfSide = 1.0, kHitLightHeight = -1.0;
inline constexpr double kDiffuseHitExponent = 10.0;
inline const Vec3 kDiffuseHitAlbedo{0.8, 0.6, 0.4};
inline const Vec3 kDiffuseHitSpecular{0.9, 0.7, 0.5};
inline const Vec3 kDiffuseHitRadiance{1.0, 0.8, 1.2};

} // namespace mc::grade::lab6

namespace mc::grade::lab6 {

/// The pdf test's nodes in z = cos θ: Gauss–Legendre on [−1, 0] and on pieces graded toward
/// z = 1 by decades ([0, 0.9], [0.9, 0.99], ... up to 1 − 1e-13, then the rest), 16 pieces
/// each, so the lobe of n = 1e4 (width ~1e-4 in z) is resolved. Σ weight·p(z) ≈ ∫ p dz.
struct ZNode {
    double z, weight;
};
inline std::vector<ZNode> pdfNodes() {
    std::vector<ZNode> out;
    auto add = [&](double a, double b, int pieces) {
        const auto& x = kGauss10Nodes;
        const auto& w = kGauss10Weights;
        const double h = (b - a) / pieces;
        for (int p = 0; p < pieces; ++p) {
            const double c = a + (p + 0.5) * h, r = 0.5 * h;
            for (int k = 0; k < 5; ++k) {
                out.push_back({c - r * x[k], r * w[k]});
                out.push_back({c + r * x[k], r * w[k]});
            }
        }
    };
    add(-1.0, 0.0, 4);
    double a = 0.0, gap = 0.1;
    for (int decade = 0; decade < 13; ++decade) {
        add(a, 1.0 - gap, 16);
        a = 1.0 - gap;
        gap *= 0.1;
    }
    add(a, 1.0, 4);
    return out;
}

/// A unit direction with z = cos θ at azimuth φ.
inline Vec3 directionAt(double z, double phi) {
    const double s = safeSqrt((1.0 - z) * (1.0 + z));
    return {s * std::cos(phi), s * std::sin(phi), z};
}

/// The reflect test's inputs: unit normals and unit wo on their side, from head-on to grazing
/// (wo·n down to 1e-12).
struct MirrorInput {
    Vec3 n, wo;
};
inline std::vector<MirrorInput> mirrorInputs() {
    std::vector<MirrorInput> in;
    Rng rng(0x6e1, 3);
    const double cosines[] = {1.0, 0.8, 0.5, 0.1, 1e-3, 1e-6, 1e-9, 1e-12};
    for (int i = 0; i < 12; ++i) {
        const Vec3 n = directionAt(2.0 * rng.uniform() - 1.0, kTwoPi * rng.uniform());
        const Frame f(n);
        for (double c : cosines) {
            const double phi = kTwoPi * rng.uniform();
            in.push_back({n, f.toWorld(directionAt(c, phi))});
        }
    }
    return in;
}

/// The BRDF test's inputs: a material (specular colour, exponent), a normal, wo and wi.
struct BrdfInput {
    Vec3 specular;
    double exponent;
    Vec3 n, wo, wi;
};
inline std::vector<BrdfInput> brdfInputs() {
    std::vector<BrdfInput> in;
    Rng rng(0x6b2, 5);
    const double exponents[] = {0, 1, 10, 100, 1e4};
    for (double e : exponents)
        for (int i = 0; i < 40; ++i) {
            BrdfInput b;
            b.specular = Vec3(0.9, 0.5, 0.2) * (0.5 + 0.5 * rng.uniform());
            b.exponent = e;
            b.n = directionAt(2.0 * rng.uniform() - 1.0, kTwoPi * rng.uniform());
            const Frame f(b.n);
            const double cosO = i % 10 == 9 ? -0.3 : 0.02 + 0.98 * rng.uniform();
            b.wo = f.toWorld(directionAt(cosO, kTwoPi * rng.uniform()));
            const Vec3 r = 2.0 * glm::dot(b.wo, b.n) * b.n - b.wo;
            const double kind = i % 4;
            if (kind == 3) { // below the surface
                b.wi = f.toWorld(directionAt(-0.05 - 0.9 * rng.uniform(), kTwoPi * rng.uniform()));
            } else if (kind == 2) { // anywhere above
                b.wi = f.toWorld(directionAt(0.01 + 0.99 * rng.uniform(), kTwoPi * rng.uniform()));
            } else { // near the mirror direction, within the lobe's width
                const double width = 1.5 / std::sqrt(e + 1.0);
                const double cosA = std::cos(std::fmin(1.5, width * rng.uniform()));
                b.wi = Frame(r).toWorld(directionAt(cosA, kTwoPi * rng.uniform()));
            }
            in.push_back(b);
        }
    return in;
}

/// The exact normalized Phong glossy BRDF (per unit specular weight) for unit vectors.
inline double phongLobeValue(double exponent, const Vec3& n, const Vec3& wo, const Vec3& wi) {
    if (!(glm::dot(wi, n) > 0.0) || !(glm::dot(wo, n) > 0.0)) return 0.0;
    const Vec3 r = 2.0 * glm::dot(wo, n) * n - wo;
    const double c = std::fmin(glm::dot(wi, r), 1.0);
    return c > 0.0 ? (exponent + 2.0) * kInv2Pi * std::pow(c, exponent) : 0.0;
}

} // namespace mc::grade::lab6
