#include "scene_preview.h"

#include "preview_shading.h"

#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace {

std::string readFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The entry's values as a preview; false when one is missing or malformed.
bool fromEntry(mc::CacheEntry& entry, ScenePreview& out) {
    try {
        out.summary = entry.values.at("summary");
        out.nonFiniteSamples = std::stoull(entry.values.at("nonFiniteSamples"));
        out.firstNonFinite = {std::stoi(entry.values.at("firstNonFiniteX")),
                              std::stoi(entry.values.at("firstNonFiniteY"))};
    } catch (const std::exception&) {
        return false;
    }
    out.image = std::move(entry.image);
    out.reused = !out.image.empty();
    return out.reused;
}

} // namespace

ScenePreview previewScene(mc::RenderCache& cache, const std::string& sceneFile,
                          const mc::Scene& scene, const mc::RenderOptions& options) {
    const std::string name = "preview_" + std::filesystem::path(sceneFile).stem().string();
    const std::string key =
        cache.key({readFile(sceneFile), std::to_string(options.samplesPerPixel),
                   std::to_string(options.threads), std::to_string(options.seed)});
    mc::CacheEntry entry;
    ScenePreview preview;
    if (cache.load(name, key, entry) && fromEntry(entry, preview)) return preview;

    mc::RenderResult r = mc::render(scene, mc::previewShade, options);
    preview = {r.mean, r.stats.summary(), r.nonFiniteSamples, r.firstNonFinite, false};
    entry.image = r.mean;
    entry.values = {{"summary", preview.summary},
                    {"nonFiniteSamples", std::to_string(r.nonFiniteSamples)},
                    {"firstNonFiniteX", std::to_string(r.firstNonFinite.x)},
                    {"firstNonFiniteY", std::to_string(r.firstNonFinite.y)}};
    std::string error;
    if (!cache.store(name, key, entry, &error))
        std::fprintf(stderr, "note: %s is not cached (%s); it is rendered again next time\n",
                     name.c_str(), error.c_str());
    return preview;
}
