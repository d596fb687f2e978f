// The lab programs' renders through the render cache (mc/render_cache.h): a render with nothing
// changed since an earlier run (the program's executable, the scene file, the settings) is read
// back with the times that run measured, and says so, so that a table or an equal-time
// comparison built on it is known to hold an earlier run's timing.
#pragma once

#include "driver.h"
#include "mc/image.h"
#include "mc/scene.h"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace lab {

/// One render and what it measured.
struct TimedRender {
    mc::Image image;
    double cpuSeconds = 0.0;  ///< CPU time of the whole process during the render, all threads
    double wallSeconds = 0.0; ///< wall-clock time of the render
    std::uint64_t nonFiniteSamples = 0;
    mc::PixelCoord firstNonFinite{-1, -1};
    bool reused = false; ///< read back from the cache: the times are those of an earlier run
};

/// The key parts every lab render shares: the scene file's contents (read from `sceneFile`), the
/// camera's size and field of view as rendered (--quick halves the size), the seed and --quick.
std::vector<std::string> renderKeyParts(const DriverOptions& options, const std::string& sceneFile,
                                        const mc::Scene& scene);

/// options.cache's entry `name` under `keyParts` (renderKeyParts and what else sets the render
/// apart: strategy, sample count) when it holds a sound one; else `render()`, stored under them.
/// Without a cache, `render()`. A render with a non-empty image is stored; a failed store is
/// noted on stdout and costs only the reuse next time.
TimedRender cachedRender(const DriverOptions& options, const std::string& name,
                         const std::vector<std::string>& keyParts,
                         const std::function<TimedRender()>& render);

/// Prints a warning naming `what` when the render (fresh or reused) had NaN/Inf samples, which
/// the renderer counted as black; returns how many.
std::uint64_t warnNonFinite(const TimedRender& render, const std::string& what);

/// What a run's console line ends with: " [reused: timed by an earlier run]" or "".
std::string reusedNote(const TimedRender& render);

/// The table column "measured": "earlier" for a reused render, "now" for a fresh one.
const char* measuredWhen(bool reused);

} // namespace lab
