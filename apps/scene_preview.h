// The demo page's preview of one scene of scenes/ (preview_shading.h), through the render cache
// (mc/render_cache.h): a scene whose file, sample count and thread count are those of an earlier
// run of the same mclab-demo executable is read back instead of rendered, and says so.
#pragma once

#include "mc/image.h"
#include "mc/render.h"
#include "mc/render_cache.h"
#include "mc/scene.h"

#include <cstdint>
#include <string>

struct ScenePreview {
    mc::Image image;
    std::string summary; ///< the render's statistics line (mc::RenderStats::summary)
    std::uint64_t nonFiniteSamples = 0;
    mc::PixelCoord firstNonFinite{-1, -1};
    bool reused = false; ///< read back from the cache: the summary's time is an earlier run's
};

/// The preview of `scene`, loaded from `sceneFile`, rendered with `options`: cache entry
/// preview_<stem> when it holds a sound one for this key, else a new render stored there (a
/// failed store is noted on stderr).
ScenePreview previewScene(mc::RenderCache& cache, const std::string& sceneFile,
                          const mc::Scene& scene, const mc::RenderOptions& options);
