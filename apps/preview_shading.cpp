#include "preview_shading.h"

#include "mc/light_reach.h"

namespace mc {

namespace {

// The point a light is approximated by, its normal there, and the area whose power it carries.
struct LightPoint {
    SurfacePoint at;
    double area;
};

LightPoint lightPoint(const Scene& scene, const Light& light, const Vec3& shadingPoint) {
    // Error bounds: the centre is computed in a handful of operations from the shape's data.
    auto bound = [](const Vec3& p) { return gamma(6) * absVec(p); };
    switch (light.shape) {
    case ShapeKind::Quad: {
        const Quad& q = scene.quads[light.shapeIndex];
        Vec3 c = q.pointAt(0.5, 0.5);
        return {{c, bound(c) + gamma(6) * (absVec(q.edge1) + absVec(q.edge2)), q.normal()},
                q.area()};
    }
    case ShapeKind::Triangle: {
        const Triangle& t = scene.triangles[light.shapeIndex];
        Vec3 c = (t.p0 + t.p1 + t.p2) / 3.0;
        return {{c, gamma(7) * (absVec(t.p0) + absVec(t.p1) + absVec(t.p2)), t.normal()}, t.area()};
    }
    case ShapeKind::Disc: {
        const Disc& d = scene.discs[light.shapeIndex];
        return {{d.center, bound(d.center), d.normal}, d.area()};
    }
    case ShapeKind::Sphere: {
        // The sphere's point nearest the shading point, carrying the sphere's projected area.
        const Sphere& s = scene.spheres[light.shapeIndex];
        Vec3 n = glm::normalize(shadingPoint - s.center);
        Vec3 p = s.center + s.radius * n;
        return {{p, gamma(5) * (absVec(s.center) + Vec3(s.radius)), n}, kPi * s.radius * s.radius};
    }
    }
    return {};
}

} // namespace

Vec3 previewShade(const Ray& cameraRay, Tracer& tracer, Rng& /*rng*/) {
    Hit hit;
    if (!tracer.traceCamera(cameraRay, hit)) return Vec3(0.0);
    const Scene& scene = tracer.scene();
    const Vec3 wo = -cameraRay.d;
    if (scene.lightOf(hit.primitive)) return scene.emitted(hit.primitive, hit.surface, wo);

    SurfacePoint x = hit.surface;
    if (glm::dot(x.n, wo) < 0.0) x.n = -x.n; // shade the side the camera sees
    const Vec3 albedo = scene.materialOf(hit.primitive).diffuse;

    Vec3 L = 0.03 * albedo; // a little ambient light so shadows are not pitch black
    for (const Light& light : scene.lights) {
        if (!lightMayReach(scene, light, x.p, x.n)) continue; // costs no shadow ray
        LightPoint lp = lightPoint(scene, light, x.p);
        Vec3 toLight = lp.at.p - x.p;
        double dist2 = glm::dot(toLight, toLight);
        if (!(dist2 > 0.0)) continue;
        Vec3 w = toLight / std::sqrt(dist2);
        double cosSurface = glm::dot(x.n, w);
        double cosLight = glm::dot(lp.at.n, -w);
        if (cosSurface <= 0.0 || cosLight <= 0.0) continue;
        if (!tracer.visible(x, lp.at)) continue;
        L += albedo * kInvPi * light.radiance * (lp.area * cosSurface * cosLight / dist2);
    }
    return L;
}

} // namespace mc
