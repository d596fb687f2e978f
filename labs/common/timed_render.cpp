#include "timed_render.h"

#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace lab {

namespace {

std::string readFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error(path + ": cannot read the scene file");
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string number(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", x);
    return buf;
}

double toDouble(const std::map<std::string, std::string>& values, const std::string& name) {
    const auto it = values.find(name);
    if (it == values.end()) throw std::invalid_argument(name);
    return std::stod(it->second);
}

// The entry's values as a TimedRender; false when one is missing or not a number.
bool fromEntry(mc::CacheEntry& entry, TimedRender& out) {
    try {
        out.cpuSeconds = toDouble(entry.values, "cpuSeconds");
        out.wallSeconds = toDouble(entry.values, "wallSeconds");
        out.nonFiniteSamples = std::stoull(entry.values.at("nonFiniteSamples"));
        out.firstNonFinite = {std::stoi(entry.values.at("firstNonFiniteX")),
                              std::stoi(entry.values.at("firstNonFiniteY"))};
    } catch (const std::exception&) {
        return false;
    }
    out.image = std::move(entry.image);
    out.reused = true;
    return true;
}

} // namespace

std::vector<std::string> renderKeyParts(const DriverOptions& options, const std::string& sceneFile,
                                        const mc::Scene& scene) {
    const mc::Camera& c = scene.camera;
    return {readFile(sceneFile), std::to_string(c.width()) + "x" + std::to_string(c.height()),
            number(c.fovY()), std::to_string(options.seed), options.quick ? "quick" : "full"};
}

TimedRender cachedRender(const DriverOptions& options, const std::string& name,
                         const std::vector<std::string>& keyParts,
                         const std::function<TimedRender()>& render) {
    if (!options.cache) return render();
    mc::RenderCache& cache = *options.cache;
    const std::string key = cache.key(keyParts);
    mc::CacheEntry entry;
    TimedRender result;
    if (cache.load(name, key, entry) && fromEntry(entry, result) && !result.image.empty())
        return result;
    result = render();
    if (result.image.empty()) return result;
    entry.image = result.image;
    entry.values = {{"cpuSeconds", number(result.cpuSeconds)},
                    {"wallSeconds", number(result.wallSeconds)},
                    {"nonFiniteSamples", std::to_string(result.nonFiniteSamples)},
                    {"firstNonFiniteX", std::to_string(result.firstNonFinite.x)},
                    {"firstNonFiniteY", std::to_string(result.firstNonFinite.y)}};
    std::string error;
    if (!cache.store(name, key, entry, &error))
        std::printf("note: %s is not cached (%s); it is rendered again next time\n", name.c_str(),
                    error.c_str());
    return result;
}

std::string reusedNote(const TimedRender& render) {
    return render.reused ? " [reused: timed by an earlier run]" : "";
}

const char* measuredWhen(bool reused) {
    return reused ? "earlier" : "now";
}

std::uint64_t warnNonFinite(const TimedRender& r, const std::string& what) {
    if (r.nonFiniteSamples)
        std::printf("warning: %s: %llu NaN/Inf samples, the first at pixel (%d, %d); counted as "
                    "black\n",
                    what.c_str(), (unsigned long long)r.nonFiniteSamples, r.firstNonFinite.x,
                    r.firstNonFinite.y);
    return r.nonFiniteSamples;
}

} // namespace lab
