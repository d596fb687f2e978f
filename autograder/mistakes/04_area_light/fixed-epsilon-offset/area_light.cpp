// Lab 4 catalogue: the shadow ray starts a fixed 1e-3 above x, whatever the scene's size.
#include "area_light.h"

#include "mc/frame.h"
#include "sampling.h"
#include "stratify.h"

#include <cmath>

namespace lab4 {

namespace {

// A planar light: where a point u of the unit square lands on it, its front normal and its area
// (1 / the area pdf).
struct LightShape {
    mc::ShapeKind kind;
    const mc::Scene& scene;
    std::uint32_t index;
    mc::Vec3 n; // front normal, the same over the whole planar light
    double area;

    mc::Vec3 pointAt(mc::Vec2 u) const {
        switch (kind) {
        case mc::ShapeKind::Quad:
            return scene.quads[index].pointAt(u.x, u.y);
        case mc::ShapeKind::Disc: {
            const mc::Disc& d = scene.discs[index];
            mc::Vec2 p = d.radius * lab3::squareToDiscConcentric(u);
            mc::Frame frame(d.normal);
            return d.center + p.x * frame.s + p.y * frame.t;
        }
        case mc::ShapeKind::Triangle: {
            const mc::Triangle& t = scene.triangles[index];
            return lab3::sampleTrianglePoint(t.p0, t.p1, t.p2, u);
        }
        case mc::ShapeKind::Sphere:
            break;
        }
        return {};
    }
};

} // namespace

mc::Vec3 directLight(const mc::SurfacePoint& x, const mc::Vec3& albedo, int lightSamples,
                     mc::Tracer& tracer, mc::Rng& rng) {
    const mc::Scene& scene = tracer.scene();
    // k = √lightSamples (sqrt is exact for a perfect square), at least 1.
    const int k = lightSamples > 1 ? int(std::sqrt(double(lightSamples))) : 1;
    mc::Vec3 total(0.0);
    for (const mc::Light& light : scene.lights) {
        LightShape shape{light.shape, scene, light.shapeIndex, {}, 0.0};
        switch (light.shape) {
        case mc::ShapeKind::Quad:
            shape.n = scene.quads[light.shapeIndex].normal();
            shape.area = scene.quads[light.shapeIndex].area();
            break;
        case mc::ShapeKind::Disc:
            shape.n = scene.discs[light.shapeIndex].normal;
            shape.area = scene.discs[light.shapeIndex].area();
            break;
        case mc::ShapeKind::Triangle: {
            const mc::Triangle& t = scene.triangles[light.shapeIndex];
            shape.n = t.normal();
            shape.area = 1.0 / lab3::trianglePointPdf(t.p0, t.p1, t.p2);
            break;
        }
        case mc::ShapeKind::Sphere:
            continue; // lab 5
        }

        double sum = 0.0; // Σ cos θ · cos θ′ / r² over the visible samples
        for (const mc::Vec2& u : lab2::jittered2D(k, k, rng)) {
            const mc::Vec3 y = shape.pointAt(u);
            const mc::Vec3 d = y - x.p;
            const double r2 = glm::dot(d, d);
            if (!(r2 > 0.0)) continue; // y = x: no direction, no light
            // Both cosines times r², so that only one division by r² is left; the signs decide.
            const double cosR = glm::dot(x.n, d), cosLightR = -glm::dot(shape.n, d);
            if (!(cosR > 0.0) || !(cosLightR > 0.0)) continue; // below x's horizon, or the back
            const double g = (cosR / r2) * (cosLightR / r2);
            // Finite unless x lies within ~1e-154 of y; such a sample is skipped, not Inf.
            if (!std::isfinite(g)) continue;
            if (!tracer.unoccluded(mc::Ray{x.p + 1e-3 * x.n, y - (x.p + 1e-3 * x.n), 1.0 - 1e-7}))
                continue;
            sum += g;
        }
        mc::Vec3 contribution = light.radiance * (sum * shape.area / double(k * k));
        if (mc::isFinite(contribution)) total += contribution;
    }
    return albedo * mc::kInvPi * total;
}

} // namespace lab4
