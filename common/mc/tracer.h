// The scene as an integrator sees it: ray queries that are counted by kind.
//
// Each render thread owns one Tracer, so counting needs no atomics; the renderer adds them up.
#pragma once

#include "mc/scene.h"
#include "mc/stats.h"

namespace mc {

class Tracer {
public:
    explicit Tracer(const Scene& scene) : scene_(scene) {}

    const Scene& scene() const { return scene_; }
    const RayStats& stats() const { return stats_; }

    /// Closest hit of a primary ray (counted as a camera ray).
    bool traceCamera(const Ray& ray, Hit& hit) {
        ++stats_.cameraRays;
        return scene_.intersect(ray, hit);
    }
    /// Closest hit of any other ray: a bounce, a sampled direction (counted as "other").
    bool trace(const Ray& ray, Hit& hit) {
        ++stats_.otherRays;
        return scene_.intersect(ray, hit);
    }
    /// True when nothing blocks the shadow segment `ray` in (0, ray.tMax) (one shadow ray).
    bool unoccluded(const Ray& ray) {
        ++stats_.shadowRays;
        return !scene_.occluded(ray);
    }
    /// True when surface points a and b see each other: a shadow ray that leaves a and stops
    /// short of b, hitting neither (see spawnRayBetween).
    bool visible(const SurfacePoint& a, const SurfacePoint& b) {
        return unoccluded(spawnRayBetween(a.p, a.pError, a.n, b.p, b.pError, b.n));
    }

private:
    const Scene& scene_;
    RayStats stats_;
};

} // namespace mc
