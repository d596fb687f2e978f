#include "slide_render.h"

#include "mc/image.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace lab {

namespace fs = std::filesystem;

namespace {

std::string readAll(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::uint64_t fnv(const std::string& text, std::uint64_t h = 14695981039346656037ull) {
    for (unsigned char c : text) {
        h ^= c;
        h *= 1099511628211ull;
    }
    return h;
}

// The running program's own executable, hashed once: a rebuilt program (other code, the
// student's or the suite's) is a new key. "" where it cannot be read (no cache then).
const std::string& programKey() {
    static const std::string key = [] {
        std::error_code ec;
        const fs::path self = fs::read_symlink("/proc/self/exe", ec);
        if (ec) return std::string();
        const std::string bytes = readAll(self.string());
        if (bytes.empty()) return std::string();
        char hex[17];
        std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv(bytes)));
        return std::string(hex);
    }();
    return key;
}

std::string fourDigits(int n) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%04d", n);
    return buf;
}

} // namespace

std::vector<SlideFrame> countFrames(const std::vector<int>& counts, const std::string& countLabel,
                                    const std::function<mc::Integrator(int)>& integratorFor) {
    std::vector<SlideFrame> frames;
    for (int n : counts)
        frames.push_back({"n" + fourDigits(n),
                          std::to_string(n) + " " + countLabel + (n == 1 ? "" : "s"),
                          integratorFor(n)});
    return frames;
}

mc::DemoFigure renderForSlides(const DriverOptions& options, const mc::Scene& original,
                               const std::string& sceneFile, const SlideRenders& what,
                               std::vector<SlideFrame> frames) {
    const int width = options.quick ? what.width / 4 : what.width, height = width * 9 / 16;
    const mc::Camera& c = original.camera;
    mc::Scene scene = original;
    scene.camera = mc::Camera(c.eye(), c.lookAt(), c.up(), what.fovY > 0 ? what.fovY : c.fovY(),
                              width, height);
    if (options.quick && frames.size() > 2) frames = {frames.front(), frames.back()};

    const fs::path cache = fs::path(options.outDir).parent_path() / "render-cache";
    const std::string program = programKey();
    std::error_code ec;
    if (!program.empty()) fs::create_directories(cache, ec);
    const std::string sceneText = readAll(sceneFile);

    mc::DemoFigure figure;
    figure.title = what.title;
    figure.caption = std::to_string(width) + " × " + std::to_string(height) +
                     ", one camera ray per pixel, for the lecture's slides";
    int reused = 0, rendered = 0;
    for (const SlideFrame& frame : frames) {
        const std::string name = "slide_" + what.stem + "_" + frame.tag;
        char key[17];
        std::snprintf(key, sizeof key, "%016llx",
                      static_cast<unsigned long long>(
                          fnv(program + "|" + sceneText + "|" + std::to_string(width) + "x" +
                              std::to_string(height) + "|" + std::to_string(scene.camera.fovY()) +
                              "|" + frame.tag + "|" + std::to_string(options.seed))));
        // One entry per frame: stem-tag-key.pfm, the older keys of the same frame removed when a
        // new one is written, so the cache does not grow with every rebuild.
        const std::string prefix = what.stem + "-" + frame.tag + "-";
        const std::string cached = (cache / (prefix + key + ".pfm")).string();
        mc::Image image;
        std::string error;
        if (!program.empty() && fs::is_regular_file(cached, ec) &&
            mc::readPfm(cached, image, &error)) {
            ++reused;
        } else {
            mc::RenderOptions ro;
            ro.samplesPerPixel = 1;
            ro.seed = options.seed;
            ro.progress = mc::RenderOptions::Progress::Never;
            image = mc::render(scene, frame.integrator, ro).mean;
            ++rendered;
            for (const auto& entry : fs::directory_iterator(cache, ec))
                if (entry.path().filename().string().rfind(prefix, 0) == 0)
                    fs::remove(entry.path(), ec);
            if (!program.empty() && !mc::writePfm(cached, image, &error))
                std::printf("note: the render cache %s cannot be written (%s); rendering again "
                            "next time\n",
                            cached.c_str(), error.c_str());
        }
        if (!mc::writePng(options.outDir + "/" + name + ".png", image, what.exposure, &error))
            throw std::runtime_error(error);
        figure.series.push_back({name + ".png", frame.label});
    }
    figure.file = figure.series.front().file;
    std::printf("  %s for the slides (%dx%d): %d rendered, %d reused from %s\n", what.stem.c_str(),
                width, height, rendered, reused, cache.string().c_str());
    return figure;
}

} // namespace lab
