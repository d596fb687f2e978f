#include "labs/07_path_tracing/mistake_means.h"

#include "core/quadrature.h"
#include "labs/05_sphere_light/exact.h"
#include "mc/frame.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>

namespace mc::grade::lab7 {

namespace {

// Calls f(x, weight) at the Gauss nodes of each piece between consecutive breaks.
template <class F>
void gaussNodes(const std::vector<double>& breaks, F&& f) {
    for (std::size_t i = 0; i + 1 < breaks.size(); ++i) {
        const double mid = 0.5 * (breaks[i] + breaks[i + 1]),
                     half = 0.5 * (breaks[i + 1] - breaks[i]);
        for (int k = 0; k < 5; ++k) {
            f(mid - half * kGauss10Nodes[k], half * kGauss10Weights[k]);
            f(mid + half * kGauss10Nodes[k], half * kGauss10Weights[k]);
        }
    }
}

std::vector<double> evenBreaks(double a, double b, int pieces) {
    std::vector<double> breaks;
    for (int i = 0; i <= pieces; ++i)
        breaks.push_back(a + (b - a) * i / pieces);
    return breaks;
}

// ∫ f(s, t) ds dt over the product of two break lists, f returning RGB.
template <class F>
Vec3 gauss2D(const std::vector<double>& sBreaks, const std::vector<double>& tBreaks, F&& f) {
    Vec3 sum(0.0);
    gaussNodes(sBreaks, [&](double s, double ws) {
        gaussNodes(tBreaks, [&](double t, double wt) { sum += (ws * wt) * f(s, t); });
    });
    return sum;
}

double meanOf(const Vec3& v) {
    return (v.x + v.y + v.z) / 3.0;
}

// ----- the furnace ---------------------------------------------------------------------------
// Face f of the cube: axis f/2, at coordinate side·h (side −1 for even f), inward normal
// −side·e_axis, local coordinates (s, t) along axes (axis + 1) % 3 and (axis + 2) % 3.

constexpr double kH = kFurnaceHalfSide;

int faceAxis(int f) {
    return f / 2;
}
double faceSide(int f) {
    return f % 2 ? 1.0 : -1.0;
}
Vec3 facePoint(int f, double s, double t) {
    Vec3 p(0.0);
    p[faceAxis(f)] = faceSide(f) * kH;
    p[(faceAxis(f) + 1) % 3] = s;
    p[(faceAxis(f) + 2) % 3] = t;
    return p;
}
Vec3 faceNormal(int f) {
    Vec3 n(0.0);
    n[faceAxis(f)] = -faceSide(f);
    return n;
}

// Breaks of [−h, h] for a coordinate whose integrand peaks at c with width δ: pieces growing
// geometrically from c (δ/2, δ, 2δ, …), and at most h/2 long.
std::vector<double> gradedBreaks(double c, double delta) {
    std::vector<double> breaks = evenBreaks(-kH, kH, 4);
    if (c > -kH && c < kH) breaks.push_back(c);
    for (double d = 0.5 * delta; d < 2.0 * kH; d *= 2.0)
        for (double b : {c - d, c + d})
            if (b > -kH && b < kH) breaks.push_back(b);
    std::sort(breaks.begin(), breaks.end());
    breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
    return breaks;
}

// The expected weights at a point of the furnace, for both heuristics, both sides and both ways
// of sampling the lights: [everyLight][0 power, 1 balance].
struct FurnaceShares {
    double light[2][2] = {{0, 0}, {0, 0}}, bsdf[2][2] = {{0, 0}, {0, 0}};
};

// x on face `face`. The other five faces' parts inside the cube cover x's hemisphere; each is
// integrated over its local coordinates, graded toward the edge it shares with x's face (where
// the integrand of an adjacent face peaks, at the scale of x's distance from it).
FurnaceShares furnaceSharesAt(const Vec3& x, int face) {
    const Vec3 n = faceNormal(face);
    const double area = 4.0 * 1.02 * 1.02 * kH * kH; // each face's quad overlaps its neighbours
    const double pmf = 1.0 / 6.0;                    // equal powers
    double total = 0.0;
    FurnaceShares sum;
    for (int g = 0; g < 6; ++g) {
        if (g == face) continue;
        const int a = faceAxis(g), u = (a + 1) % 3, v = (a + 2) % 3;
        const double delta = kH - faceSide(g) * x[a]; // x's distance from g's plane
        const Vec3 ng = faceNormal(g);
        const auto breaks = [&](int axis) { return gradedBreaks(x[axis], delta); };
        gaussNodes(breaks(u), [&](double s, double ws) {
            gaussNodes(breaks(v), [&](double t, double wt) {
                const Vec3 d = facePoint(g, s, t) - x;
                const double r2 = glm::dot(d, d), r = std::sqrt(r2);
                const double cosI = glm::dot(n, d) / r, cosL = -glm::dot(ng, d) / r;
                if (!(cosI > 0.0) || !(cosL > 0.0)) return;
                const double base = ws * wt * cosL / r2 * cosI * kInvPi; // cos θ/π dω
                const double pOmega = r2 / (area * cosL), pB = cosI * kInvPi;
                total += base;
                for (int every = 0; every < 2; ++every) {
                    const double pL = every ? pOmega : pmf * pOmega;
                    sum.light[every][0] += base * misWeight(Weight::Power, pL, pB);
                    sum.light[every][1] += base * misWeight(Weight::Balance, pL, pB);
                    sum.bsdf[every][0] += base * misWeight(Weight::Power, pB, pL);
                    sum.bsdf[every][1] += base * misWeight(Weight::Balance, pB, pL);
                }
            });
        });
    }
    // ∫ cos θ/π dω over the hemisphere is 1; dividing by its quadrature cancels most of the
    // quadrature's error.
    for (int every = 0; every < 2; ++every)
        for (int h = 0; h < 2; ++h) {
            sum.light[every][h] /= total;
            sum.bsdf[every][h] /= total;
        }
    return sum;
}

int faceOf(const Vec3& n) {
    for (int f = 0; f < 6; ++f)
        if (glm::dot(n, faceNormal(f)) > 0.5) return f;
    return 0;
}

double sideWeight(const FurnaceShares& s, Weight w, bool everyLight, bool lightSide) {
    const auto& table = lightSide ? s.light : s.bsdf;
    switch (w) {
    case Weight::Power:
        return table[everyLight][0];
    case Weight::Balance:
        return table[everyLight][1];
    case Weight::One:
        return 1.0;
    default:
        return 0.5;
    }
}

// The chain's means of each share at vertices 0 … kMaxVertices − 1, per camera law.
constexpr int kMaxVertices = 12;
struct FurnaceMeans {
    FurnaceShares at[kMaxVertices];
};

// The Nyström nodes: per face, cells × cells cells of 4 × 4 Gauss nodes.
struct FurnaceNodes {
    int perSide = 0;                        // nodes along a face's side
    std::vector<double> coordinate, weight; // per side index: local coordinate, Gauss weight
    std::size_t count() const { return std::size_t(6 * perSide * perSide); }
    Vec3 point(std::size_t i) const {
        const std::size_t per = std::size_t(perSide) * std::size_t(perSide);
        const int f = int(i / per), k = int(i % per);
        return facePoint(f, coordinate[std::size_t(k / perSide)],
                         coordinate[std::size_t(k % perSide)]);
    }
    int face(std::size_t i) const { return int(i / (std::size_t(perSide) * std::size_t(perSide))); }
    double areaWeight(std::size_t i) const {
        const std::size_t k = i % (std::size_t(perSide) * std::size_t(perSide));
        return weight[k / std::size_t(perSide)] * weight[k % std::size_t(perSide)];
    }
};

FurnaceNodes furnaceNodes(int cells) {
    static const double x4[2] = {0.3399810435848563, 0.8611363115940526},
                        w4[2] = {0.6521451548625461, 0.3478548451374538};
    FurnaceNodes nodes;
    nodes.perSide = 4 * cells;
    const double size = 2.0 * kH / cells;
    for (int c = 0; c < cells; ++c) {
        const double mid = -kH + (c + 0.5) * size, half = 0.5 * size;
        for (double sign : {-1.0, 1.0})
            for (int k = 0; k < 2; ++k) {
                nodes.coordinate.push_back(mid + sign * half * x4[sign < 0 ? 1 - k : k]);
                nodes.weight.push_back(half * w4[sign < 0 ? 1 - k : k]);
            }
    }
    return nodes;
}

// The density of x₀ per unit area at the nodes: the camera rays of case c.
std::vector<double> cameraDensity(const FurnaceNodes& nodes, bool central) {
    std::vector<double> p(nodes.count());
    const Vec3 origin{0.1, -0.2, 0.15}; // cases.cpp's camera
    for (std::size_t i = 0; i < p.size(); ++i) {
        const Vec3 y = nodes.point(i);
        if (central) {
            // A face chosen uniformly, a point uniform on its central half (area h²).
            const int a = faceAxis(nodes.face(i));
            const bool inside =
                std::fabs(y[(a + 1) % 3]) < 0.5 * kH && std::fabs(y[(a + 2) % 3]) < 0.5 * kH;
            p[i] = inside ? 1.0 / (6.0 * kH * kH) : 0.0;
        } else {
            // Directions uniform on the sphere: cos θ_y/(4π r²) per unit area.
            const Vec3 d = origin - y;
            const double r2 = glm::dot(d, d);
            p[i] = glm::dot(faceNormal(nodes.face(i)), d) / std::sqrt(r2) / (4.0 * kPi * r2);
        }
    }
    return p;
}

// The cosine-weighted bounce as a kernel between nodes of different faces: K(x, y) =
// cos θ_x·cos θ_y/(π r²) per unit area at y, symmetric, and ∫ K(x, y) dA(y) = 1 (every direction
// meets a face), so that the chain keeps its mass and the uniform density is stationary. At the
// nodes, the kernel's quadrature near an edge (where K of two adjacent faces peaks) misses part
// of that 1; it is scaled to d_x·K(x, y)·d_y, d found by Sinkhorn's iteration so that every row
// sums to 1 again: still symmetric, so both properties hold for the discrete chain too.
class FurnaceChain {
public:
    explicit FurnaceChain(int cells) : nodes_(furnaceNodes(cells)) {
        const std::size_t count = nodes_.count(), per = perFace();
        canonical_.resize(count);
        for (std::size_t i = 0; i < count; ++i) {
            // The cube's symmetries (all six faces alike, each face's square symmetric) map
            // every node to one of face 0 with s ≤ t on the lower left quarter.
            const std::size_t k = i % per, side = std::size_t(nodes_.perSide);
            std::size_t a = k / side, b = k % side;
            a = std::min(a, side - 1 - a);
            b = std::min(b, side - 1 - b);
            if (a > b) std::swap(a, b);
            canonical_[i] = a * side + b;
        }
        // d is as symmetric as K: one value per canonical node.
        scale_.assign(count, 1.0);
        for (int iteration = 0; iteration < 100; ++iteration) {
            double worst = 0.0;
            std::vector<double> next = scale_;
            for (std::size_t key = 0; key < per; ++key) {
                if (canonical_[key] != key) continue;
                double row = 0.0;
                for (std::size_t j = 0; j < count; ++j)
                    row += nodes_.areaWeight(j) * rawKernel(key, j) * scale_[canonical_[j]];
                row *= scale_[key];
                worst = std::max(worst, std::fabs(row - 1.0));
                next[key] = scale_[key] / std::sqrt(row);
            }
            for (std::size_t i = 0; i < count; ++i)
                scale_[i] = next[canonical_[i]];
            if (worst < 1e-14) break;
        }
    }

    const FurnaceNodes& nodes() const { return nodes_; }
    std::size_t canonical(std::size_t i) const { return canonical_[i]; }

    /// The density of x₀ per unit area at the nodes, for the camera rays of a furnace case.
    std::vector<double> start(bool central) const {
        std::vector<double> p = cameraDensity(nodes_, central);
        double mass = 0.0;
        for (std::size_t i = 0; i < p.size(); ++i)
            mass += nodes_.areaWeight(i) * p[i];
        for (double& pi : p)
            pi /= mass;
        return p;
    }

    /// x_{j+1}'s density from x_j's.
    std::vector<double> step(const std::vector<double>& p) const {
        const std::size_t count = nodes_.count();
        std::vector<double> next(count, 0.0);
        for (std::size_t i = 0; i < count; ++i) {
            const double w = nodes_.areaWeight(i) * p[i] * scale_[i];
            if (w == 0.0) continue;
            for (std::size_t j = 0; j < count; ++j)
                next[j] += w * rawKernel(i, j);
        }
        for (std::size_t j = 0; j < count; ++j)
            next[j] *= scale_[j];
        return next;
    }

    double mean(const std::vector<double>& p, const std::vector<double>& g) const {
        double sum = 0.0;
        for (std::size_t i = 0; i < p.size(); ++i)
            sum += nodes_.areaWeight(i) * p[i] * g[i];
        return sum;
    }

private:
    std::size_t perFace() const {
        return std::size_t(nodes_.perSide) * std::size_t(nodes_.perSide);
    }

    double rawKernel(std::size_t i, std::size_t j) const {
        const int fi = nodes_.face(i), fj = nodes_.face(j);
        if (fi == fj) return 0.0;
        const Vec3 d = nodes_.point(j) - nodes_.point(i);
        const double r2 = glm::dot(d, d);
        return std::max(0.0, glm::dot(faceNormal(fi), d)) *
               std::max(0.0, -glm::dot(faceNormal(fj), d)) / (kPi * r2 * r2);
    }

    FurnaceNodes nodes_;
    std::vector<std::size_t> canonical_;
    std::vector<double> scale_;
};

FurnaceMeans computeFurnaceMeans(bool central, int cells) {
    const FurnaceChain chain(cells);
    const std::size_t count = chain.nodes().count();
    // The shares at every node, from its canonical node's.
    std::vector<FurnaceShares> shares(count);
    for (std::size_t i = 0; i < count; ++i)
        if (chain.canonical(i) == i) shares[i] = furnaceSharesAt(chain.nodes().point(i), 0);
    for (std::size_t i = 0; i < count; ++i)
        shares[i] = shares[chain.canonical(i)];
    std::vector<double> p = chain.start(central);
    FurnaceMeans means;
    for (int vertex = 0; vertex < kMaxVertices; ++vertex) {
        FurnaceShares& m = means.at[vertex];
        for (std::size_t i = 0; i < count; ++i) {
            const double w = chain.nodes().areaWeight(i) * p[i];
            for (int e = 0; e < 2; ++e)
                for (int h = 0; h < 2; ++h) {
                    m.light[e][h] += w * shares[i].light[e][h];
                    m.bsdf[e][h] += w * shares[i].bsdf[e][h];
                }
        }
        if (vertex + 1 < kMaxVertices) p = chain.step(p);
    }
    return means;
}

// The chain's means, computed once per camera law and resolution (about a second at the
// judge's 4 × 4 cells a face).
FurnaceMeans furnaceMeans(bool central, int cells) {
    static std::mutex mutex;
    static std::map<std::pair<bool, int>, FurnaceMeans> cache;
    const std::lock_guard<std::mutex> lock(mutex);
    const auto key = std::make_pair(central, cells);
    auto it = cache.find(key);
    if (it == cache.end()) it = cache.emplace(key, computeFurnaceMeans(central, cells)).first;
    return it->second;
}

// The MIS mean in the furnace with the survival probabilities S_0 … S_D (all 1: no loss).
Vec3 furnaceMis(const PathCase& c, const MisRule& rule, const std::vector<double>& survival,
                int cells) {
    const FurnaceMeans means = furnaceMeans(c.central, cells);
    double sum = 1.0, ak = 1.0;
    for (int j = 0; j < c.maxDepth && j < kMaxVertices; ++j) {
        ak *= c.albedo;
        const FurnaceShares& s = means.at[j];
        sum +=
            ak * (survival[std::size_t(j)] * sideWeight(s, rule.light, rule.everyLight, true) +
                  survival[std::size_t(j) + 1] * sideWeight(s, rule.bsdf, rule.everyLight, false));
    }
    return kFurnaceRadiance * sum;
}

} // namespace

double misWeight(Weight w, double pdfA, double pdfB) {
    switch (w) {
    case Weight::Power: {
        if (!(pdfA > 0.0)) return 0.0;
        const double ratio = pdfB / pdfA;
        return 1.0 / (1.0 + ratio * ratio);
    }
    case Weight::Balance:
        return pdfA > 0.0 ? 1.0 / (1.0 + pdfB / pdfA) : 0.0;
    case Weight::One:
        return 1.0;
    default:
        return 0.5;
    }
}

Vec3 integrateOverLight(const Scene& scene, const Light& light, const Vec3& x,
                        const std::function<Vec3(const Vec3& wi, double pdf)>& g) {
    if (!seesFront(scene, light, x)) return Vec3(0.0);
    if (light.shape == ShapeKind::Sphere) {
        // The cone in (1 − cos θ, φ) about the direction to the centre: dω = d(1 − cos θ) dφ.
        const Sphere& s = scene.spheres[light.shapeIndex];
        const Vec3 toCentre = s.center - x;
        const double d = glm::length(toCentre);
        const double top = double(lab5cases::exactOneMinusCosThetaMax(s.radius, d));
        const double pdf = 1.0 / (kTwoPi * top);
        const Frame frame(toCentre / d);
        return gauss2D(
            evenBreaks(0.0, top, 16), evenBreaks(0.0, kTwoPi, 32), [&](double u, double phi) {
                const double cosT = 1.0 - u, sinT = std::sqrt(u * (2.0 - u));
                return g(frame.toWorld({sinT * std::cos(phi), sinT * std::sin(phi), cosT}), pdf);
            });
    }
    const double area = scene.primitiveArea(light.primitive);
    const Vec3 nl = planarLightNormal(scene, light);
    // A point y of the light, `jacobian` its area per unit of the parameters: dω = cos θ′/r² dA.
    const auto at = [&](const Vec3& y, double jacobian) {
        const Vec3 d = y - x;
        const double r2 = glm::dot(d, d), r = std::sqrt(r2);
        const Vec3 wi = d / r;
        const double cosL = -glm::dot(nl, wi);
        if (!(cosL > 0.0)) return Vec3(0.0);
        return g(wi, r2 / (area * cosL)) * (cosL / r2 * jacobian);
    };
    switch (light.shape) {
    case ShapeKind::Quad: {
        const Quad& q = scene.quads[light.shapeIndex];
        return gauss2D(evenBreaks(0.0, 1.0, 24), evenBreaks(0.0, 1.0, 24),
                       [&](double s, double t) { return at(q.pointAt(s, t), area); });
    }
    case ShapeKind::Triangle: {
        // p0 + s·e1 + u·(1 − s)·e2 for (s, u) in the unit square: dA = 2A·(1 − s) ds du.
        const Triangle& t = scene.triangles[light.shapeIndex];
        const Vec3 e1 = t.p1 - t.p0, e2 = t.p2 - t.p0;
        return gauss2D(evenBreaks(0.0, 1.0, 24), evenBreaks(0.0, 1.0, 24), [&](double s, double u) {
            return at(t.p0 + s * e1 + (u * (1.0 - s)) * e2, 2.0 * area * (1.0 - s));
        });
    }
    default: {
        // Polar about the centre: dA = ρ dρ dφ.
        const Disc& disc = scene.discs[light.shapeIndex];
        const Frame frame(disc.normal);
        return gauss2D(evenBreaks(0.0, disc.radius, 16), evenBreaks(0.0, kTwoPi, 32),
                       [&](double rho, double phi) {
                           return at(disc.center + frame.toWorld({rho * std::cos(phi),
                                                                  rho * std::sin(phi), 0.0}),
                                     rho);
                       });
    }
    }
}

namespace {

// bsdf.h's mixture at the floor point seen from the case's camera: its pdf per steradian toward
// wi (the diffuse part chosen with probability ρ̄/(ρ̄ + k̄_s)), and f = ρ/π + k_s·(n+2)/(2π)·cosⁿα.
struct FloorBsdf {
    Material m;
    Vec3 n = kFloorNormal, mirror;
    double pDiffuse = 0.0;

    explicit FloorBsdf(const PathCase& c) : m(floorMaterial(c)) {
        Rng unused;
        const Vec3 wo = -cameraRay(c, unused).d;
        mirror = 2.0 * glm::dot(wo, n) * n - wo;
        const double d = meanOf(m.diffuse), s = meanOf(m.specular);
        pDiffuse = d + s > 0.0 ? d / (d + s) : 0.0;
    }
    double lobe(const Vec3& wi) const {
        return m.isGlossy() ? std::pow(std::max(0.0, glm::dot(wi, mirror)), m.exponent) : 0.0;
    }
    Vec3 f(const Vec3& wi) const {
        return m.diffuse * kInvPi + m.specular * ((m.exponent + 2.0) * kInv2Pi * lobe(wi));
    }
    double pdf(const Vec3& wi) const {
        const double cosI = glm::dot(n, wi);
        if (!(cosI > 0.0)) return 0.0;
        return pDiffuse * cosI * kInvPi +
               (1.0 - pDiffuse) * (m.exponent + 1.0) * kInv2Pi * lobe(wi);
    }
};

} // namespace

Vec3 bsdfUnweightedDirect(const PathCase& c) {
    const Scene scene = buildScene(c);
    const FloorBsdf b(c);
    Vec3 sum(0.0);
    for (const Light& light : scene.lights)
        sum += light.radiance *
               integrateOverLight(scene, light, kFloorPoint,
                                  [&](const Vec3& wi, double) { return Vec3(b.pdf(wi)); });
    return sum;
}

Vec3 misDirect(const PathCase& c, const MisRule& rule) {
    const Scene scene = buildScene(c);
    const FloorBsdf b(c);
    const std::vector<double> pmf = lightPmf(scene);
    Vec3 sum(0.0);
    for (std::size_t l = 0; l < scene.lights.size(); ++l) {
        const Light& light = scene.lights[l];
        const double choice = rule.everyLight ? 1.0 : pmf[l];
        sum += light.radiance *
               integrateOverLight(scene, light, kFloorPoint, [&](const Vec3& wi, double pdf) {
                   const double cosI = glm::dot(b.n, wi);
                   if (!(cosI > 0.0)) return Vec3(0.0);
                   const double pBsdf = b.pdf(wi), pLight = choice * pdf;
                   return b.f(wi) * (cosI * (misWeight(rule.light, pLight, pBsdf) +
                                             misWeight(rule.bsdf, pBsdf, pLight)));
               });
    }
    return sum;
}

std::pair<double, double> furnaceWeights(const Vec3& x, const Vec3& n, const MisRule& rule) {
    const FurnaceShares s = furnaceSharesAt(x, faceOf(n));
    return {sideWeight(s, rule.light, rule.everyLight, true),
            sideWeight(s, rule.bsdf, rule.everyLight, false)};
}

std::vector<double> furnaceVertexMeans(const PathCase& c, int count,
                                       const std::function<double(const Vec3& x, const Vec3& n)>& g,
                                       int cells) {
    const FurnaceChain chain(cells);
    const FurnaceNodes& nodes = chain.nodes();
    std::vector<double> values(nodes.count());
    for (std::size_t i = 0; i < values.size(); ++i)
        values[i] = g(nodes.point(i), faceNormal(nodes.face(i)));
    std::vector<double> p = chain.start(c.central), means;
    for (int vertex = 0; vertex < count; ++vertex) {
        means.push_back(chain.mean(p, values));
        if (vertex + 1 < count) p = chain.step(p);
    }
    return means;
}

Vec3 misFurnace(const PathCase& c, const MisRule& rule, int cells) {
    return furnaceMis(c, rule, std::vector<double>(std::size_t(c.maxDepth) + 1, 1.0), cells);
}

Vec3 rouletteUndividedFurnace(const PathCase& c, Strategy strategy, int start, const MisRule& rule,
                              int cells) {
    std::vector<double> survival{1.0};
    double beta = 1.0;
    for (int j = 0; j < c.maxDepth; ++j) {
        beta *= c.albedo; // after the bounce from vertex j, never divided
        survival.push_back(survival.back() * (j >= start ? std::min(1.0, beta) : 1.0));
    }
    double sum = 0.0, ak = 1.0;
    switch (strategy) {
    case Strategy::Bsdf:
        for (int k = 0; k <= c.maxDepth; ++k, ak *= c.albedo)
            sum += ak * survival[std::size_t(k)];
        return kFurnaceRadiance * sum;
    case Strategy::Nee:
        sum = 1.0;
        for (int j = 0; j < c.maxDepth; ++j) {
            ak *= c.albedo;
            sum += ak * survival[std::size_t(j)];
        }
        return kFurnaceRadiance * sum;
    default:
        return furnaceMis(c, rule, survival, cells);
    }
}

} // namespace mc::grade::lab7
