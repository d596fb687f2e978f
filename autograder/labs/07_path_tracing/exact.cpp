#include "labs/07_path_tracing/exact.h"

#include "core/quadrature.h"
#include "labs/04_area_light/irradiance.h"
#include "labs/05_sphere_light/exact.h"
#include "mc/frame.h"

#include <algorithm>
#include <cmath>

namespace mc::grade::lab7 {

namespace {

constexpr double kRangeSlack = 1.0 + 1e-6; // rounding in the student's arithmetic

bool isSphere(const Light& light) {
    return light.shape == ShapeKind::Sphere;
}

// A planar light's outline (a disc: a regular 4096-gon of the same area), and its plane.
std::vector<Vec3> outline(const Scene& scene, const Light& light) {
    switch (light.shape) {
    case ShapeKind::Quad: {
        const Quad& q = scene.quads[light.shapeIndex];
        return {q.corner, q.corner + q.edge1, q.corner + q.edge1 + q.edge2, q.corner + q.edge2};
    }
    case ShapeKind::Triangle: {
        const Triangle& t = scene.triangles[light.shapeIndex];
        return {t.p0, t.p1, t.p2};
    }
    default: {
        const Disc& d = scene.discs[light.shapeIndex];
        const int sides = 4096;
        const double r = d.radius * std::sqrt(kTwoPi / (sides * std::sin(kTwoPi / sides)));
        const Frame f(d.normal);
        std::vector<Vec3> poly;
        for (int i = 0; i < sides; ++i) {
            const double phi = kTwoPi * i / sides;
            poly.push_back(d.center + f.toWorld({r * std::cos(phi), r * std::sin(phi), 0.0}));
        }
        return poly;
    }
    }
}

// A point of a planar light's plane.
Vec3 pointOnPlane(const Scene& scene, const Light& light) {
    switch (light.shape) {
    case ShapeKind::Quad:
        return scene.quads[light.shapeIndex].corner;
    case ShapeKind::Triangle:
        return scene.triangles[light.shapeIndex].p0;
    default:
        return scene.discs[light.shapeIndex].center;
    }
}

// x's height above the light's plane, on its front side (≤ 0: x sees its back or its edge).
double heightInFront(const Scene& scene, const Light& light, const Vec3& x) {
    return glm::dot(planarLightNormal(scene, light), x - pointOnPlane(scene, light));
}

// ∫ max(0, n·ω) dω over the light's front side as seen from x: the irradiance per radiance.
double irradiance(const Scene& scene, const Light& light, const Vec3& x, const Vec3& n) {
    if (isSphere(light)) {
        const Sphere& s = scene.spheres[light.shapeIndex];
        if (!(glm::length(s.center - x) > s.radius)) return 0.0;
        return lab5cases::coneIrradiance(x, n, s.center, s.radius);
    }
    if (!(heightInFront(scene, light, x) > 0.0)) return 0.0;
    return lab4cases::polygonIrradiance(outline(scene, light), x, n);
}

// The largest Lₑ·cos θ/pdf one light sample can give at x, per unit radiance (see exact.h).
double lightSampleBound(const Scene& scene, const Light& light, double pmf, const Vec3& x) {
    if (!(pmf > 0.0)) return 0.0;
    if (isSphere(light)) {
        const Sphere& s = scene.spheres[light.shapeIndex];
        const double d = glm::length(s.center - x);
        if (!(d > s.radius)) return 0.0;
        return kTwoPi * double(lab5cases::exactOneMinusCosThetaMax(s.radius, d)) / pmf;
    }
    const double h = heightInFront(scene, light, x);
    if (!(h > 0.0)) return 0.0;
    return scene.primitiveArea(light.primitive) / (pmf * h * h);
}

double channel(const Vec3& v, int k) {
    return k == 0 ? v.x : k == 1 ? v.y : v.z;
}

Vec3 perChannel(const std::function<double(int)>& f) {
    return {f(0), f(1), f(2)};
}

// The BSDF-sampling weight bound of a material, per channel (exact.h).
Vec3 bsdfWeightBound(const Material& m) {
    const double d = (m.diffuse.x + m.diffuse.y + m.diffuse.z) / 3.0,
                 s = (m.specular.x + m.specular.y + m.specular.z) / 3.0;
    const double pDiffuse = d + s > 0.0 ? d / (d + s) : 0.0;
    return perChannel([&](int k) {
        double w = 0.0;
        if (pDiffuse > 0.0) w += channel(m.diffuse, k) / pDiffuse;
        if (pDiffuse < 1.0 && m.isGlossy())
            w += channel(m.specular, k) * (m.exponent + 2.0) /
                 ((m.exponent + 1.0) * (1.0 - pDiffuse));
        return w;
    });
}

// The largest value of f over all directions, per channel.
Vec3 bsdfMax(const Material& m) {
    return m.diffuse * kInvPi + m.specular * ((m.exponent + 2.0) * kInv2Pi);
}

} // namespace

Vec3 planarLightNormal(const Scene& scene, const Light& light) {
    switch (light.shape) {
    case ShapeKind::Quad:
        return scene.quads[light.shapeIndex].normal();
    case ShapeKind::Triangle:
        return scene.triangles[light.shapeIndex].normal();
    default:
        return scene.discs[light.shapeIndex].normal;
    }
}

bool seesFront(const Scene& scene, const Light& light, const Vec3& x) {
    if (isSphere(light)) {
        const Sphere& s = scene.spheres[light.shapeIndex];
        return glm::length(s.center - x) > s.radius;
    }
    return heightInFront(scene, light, x) > 0.0;
}

const char* strategyFunction(Strategy s) {
    return s == Strategy::Bsdf  ? "pathTraceBsdf"
           : s == Strategy::Nee ? "pathTraceNee"
                                : "pathTraceMis";
}

std::vector<double> lightPmf(const Scene& scene) {
    std::vector<double> pmf;
    double total = 0.0;
    for (const Light& light : scene.lights) {
        const Vec3& le = light.radiance;
        pmf.push_back(
            std::max(0.0, kPi * scene.primitiveArea(light.primitive) * (le.x + le.y + le.z) / 3.0));
        total += pmf.back();
    }
    for (double& p : pmf)
        p = total > 0.0 ? p / total : 1.0 / double(pmf.size());
    return pmf;
}

Vec3 exactFurnace(const PathCase& c) {
    double sum = 0.0, term = 1.0;
    for (int k = 0; k <= c.maxDepth; ++k, term *= c.albedo)
        sum += term;
    return kFurnaceRadiance * sum;
}

Vec3 exactDirect(const PathCase& c) {
    const Scene scene = buildScene(c);
    const Material m = floorMaterial(c);
    Rng unused;
    const Vec3 wo = -cameraRay(c, unused).d;
    if (!m.isGlossy()) {
        Vec3 sum(0.0);
        for (const Light& light : scene.lights)
            sum += light.radiance * irradiance(scene, light, kFloorPoint, kFloorNormal);
        return sum * m.diffuse * kInvPi;
    }
    // The glossy floor under its one quad light: ∫∫ f·Lₑ·cos θ·cos θ′/r²·A ds dt over the quad.
    const Light& light = scene.lights.front();
    const Quad& q = scene.quads[light.shapeIndex];
    const Vec3 nLight = q.normal(), mirror = 2.0 * glm::dot(wo, kFloorNormal) * kFloorNormal - wo;
    const double area = q.area();
    return perChannel([&](int k) {
        const double rho = channel(m.diffuse, k), ks = channel(m.specular, k);
        const double inner = integrate1D(
            [&](double s) {
                return integrate1D(
                    [&](double t) {
                        const Vec3 d = q.pointAt(s, t) - kFloorPoint;
                        const double r2 = glm::dot(d, d), r = std::sqrt(r2);
                        const Vec3 wi = d / r;
                        const double cosI = glm::dot(wi, kFloorNormal),
                                     cosL = -glm::dot(wi, nLight);
                        if (!(cosI > 0.0) || !(cosL > 0.0)) return 0.0;
                        const double cosAlpha = std::max(0.0, glm::dot(wi, mirror));
                        const double f = rho * kInvPi + ks * (m.exponent + 2.0) * kInv2Pi *
                                                            std::pow(cosAlpha, m.exponent);
                        return f * cosI * cosL / r2 * area;
                    },
                    0.0, 1.0, 24);
            },
            0.0, 1.0, 24);
        return channel(light.radiance, k) * inner;
    });
}

Vec3 estimateRange(const PathCase& c, Strategy strategy) {
    const Scene scene = buildScene(c);
    const std::vector<double> pmf = lightPmf(scene);
    if (c.scene == SceneKind::Furnace) {
        const double depth = c.maxDepth, a = c.albedo;
        if (strategy == Strategy::Bsdf) return kFurnaceRadiance * ((depth + 1.0) * kRangeSlack);
        if (strategy == Strategy::Mis) {
            // Each vertex: the BSDF-sampled emission (β·Lₑ at most) and a weighted light term of
            // at most a·Lₑ per light sampled (one, or every light: both conform).
            const double lights = double(scene.lights.size());
            return kFurnaceRadiance * ((1.0 + depth * (1.0 + lights * a)) * kRangeSlack);
        }
        if (c.maxDepth == 0) return kFurnaceRadiance * kRangeSlack;
        if (c.maxDepth > 1 || !c.central) return Vec3(kInfinity);
        // One bounce from a face's central half: every other face's plane is at least 0.5 away.
        double worst = 0.0;
        for (std::size_t l = 0; l < scene.lights.size(); ++l)
            worst = std::max(worst, a * kInvPi * scene.primitiveArea(scene.lights[l].primitive) /
                                        (pmf[l] * 0.25));
        return kFurnaceRadiance * ((1.0 + worst) * kRangeSlack);
    }
    const Material m = floorMaterial(c);
    const Vec3 fMax = bsdfMax(m), wMax = bsdfWeightBound(m);
    Vec3 lightPart(0.0), bsdfPart(0.0);
    for (std::size_t l = 0; l < scene.lights.size(); ++l) {
        const Light& light = scene.lights[l];
        const double b = lightSampleBound(scene, light, pmf[l], kFloorPoint);
        lightPart = glm::max(lightPart, fMax * light.radiance * b);
        bsdfPart = glm::max(bsdfPart, light.radiance * glm::max(wMax, Vec3(1.0)));
    }
    const Vec3 range = strategy == Strategy::Bsdf  ? bsdfPart
                       : strategy == Strategy::Nee ? lightPart
                                                   : bsdfPart + lightPart;
    return range * kRangeSlack;
}

double exactLightMean(const LightProbe& p) {
    const Scene scene = buildScene({p.name, p.scene});
    double sum = 0.0;
    for (const Light& light : scene.lights) {
        const Vec3& le = light.radiance;
        sum += (le.x + le.y + le.z) * irradiance(scene, light, p.x, p.n);
    }
    return sum;
}

double lightSampleRange(const LightProbe& p) {
    const Scene scene = buildScene({p.name, p.scene});
    const std::vector<double> pmf = lightPmf(scene);
    double worst = 0.0;
    for (std::size_t l = 0; l < scene.lights.size(); ++l) {
        const Vec3& le = scene.lights[l].radiance;
        worst = std::max(worst, (le.x + le.y + le.z) *
                                    lightSampleBound(scene, scene.lights[l], pmf[l], p.x));
    }
    return worst * kRangeSlack;
}

} // namespace mc::grade::lab7
