#include "mc/light_reach.h"

#include <algorithm>

namespace mc {

namespace {

// Height of q above the horizon plane of (p, n).
double heightAbove(const Vec3& q, const Vec3& p, const Vec3& n) {
    return glm::dot(q - p, n);
}

} // namespace

bool lightMayReach(const Scene& scene, const Light& light, const Vec3& p, const Vec3& n) {
    switch (light.shape) {
    case ShapeKind::Sphere: {
        const Sphere& s = scene.spheres[light.shapeIndex];
        return heightAbove(s.center, p, n) > -s.radius;
    }
    case ShapeKind::Quad: {
        const Quad& q = scene.quads[light.shapeIndex];
        if (glm::dot(p - q.corner, glm::cross(q.edge1, q.edge2)) <= 0.0) return false;
        double top = std::max({heightAbove(q.corner, p, n), heightAbove(q.corner + q.edge1, p, n),
                               heightAbove(q.corner + q.edge2, p, n),
                               heightAbove(q.corner + q.edge1 + q.edge2, p, n)});
        return top > 0.0;
    }
    case ShapeKind::Triangle: {
        const Triangle& t = scene.triangles[light.shapeIndex];
        if (glm::dot(p - t.p0, glm::cross(t.p1 - t.p0, t.p2 - t.p0)) <= 0.0) return false;
        double top =
            std::max({heightAbove(t.p0, p, n), heightAbove(t.p1, p, n), heightAbove(t.p2, p, n)});
        return top > 0.0;
    }
    case ShapeKind::Disc: {
        const Disc& d = scene.discs[light.shapeIndex];
        if (glm::dot(p - d.center, d.normal) <= 0.0) return false;
        // Highest point of the rim above the horizon: the centre's height plus the radius times
        // the length of n's component within the disc's plane.
        double inPlane = safeSqrt(1.0 - sqr(glm::dot(d.normal, n)));
        return heightAbove(d.center, p, n) + d.radius * inPlane > 0.0;
    }
    }
    return true;
}

} // namespace mc
