#include "mc/stats.h"

#include <cstdio>

namespace mc {

std::string RenderStats::summary() const {
    char line[256];
    std::snprintf(
        line, sizeof line,
        "%.3f s on %d thread%s: %llu camera, %llu shadow, %llu other rays (%.2f M rays/s)", seconds,
        threads, threads == 1 ? "" : "s", (unsigned long long)rays.cameraRays,
        (unsigned long long)rays.shadowRays, (unsigned long long)rays.otherRays,
        raysPerSecond() * 1e-6);
    return line;
}

} // namespace mc
