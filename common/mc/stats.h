// Render statistics: rays traced, by kind, and time. They make "skip what a scene does not need"
// visible: a light that faces away costs no shadow ray, and a test can check that it does not.
#pragma once

#include <cstdint>
#include <string>

namespace mc {

struct RayStats {
    std::uint64_t cameraRays = 0; ///< primary rays, one per pixel sample
    std::uint64_t shadowRays = 0; ///< visibility (any-hit) tests
    std::uint64_t otherRays = 0;  ///< every other closest-hit query (bounces, hemisphere samples)

    std::uint64_t total() const { return cameraRays + shadowRays + otherRays; }
    RayStats& operator+=(const RayStats& o) {
        cameraRays += o.cameraRays;
        shadowRays += o.shadowRays;
        otherRays += o.otherRays;
        return *this;
    }
};

struct RenderStats {
    RayStats rays;
    double seconds = 0.0; ///< wall-clock time of the render
    int threads = 1;

    double raysPerSecond() const { return seconds > 0.0 ? double(rays.total()) / seconds : 0.0; }
    /// One line, e.g. "0.42 s on 2 threads: 262144 camera, 262144 shadow, 0 other rays (1.25 M
    /// rays/s)".
    std::string summary() const;
};

} // namespace mc
