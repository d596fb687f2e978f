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

mc::DemoFigure renderForSlides(const DriverOptions& options, const mc::Scene& original,
                               const std::string& sceneFile, const SlideRenders& what,
                               const std::function<mc::Integrator(int)>& integratorFor) {
    const int width = options.quick ? what.width / 4 : what.width, height = width * 9 / 16;
    const mc::Camera& c = original.camera;
    mc::Scene scene = original;
    scene.camera = mc::Camera(c.eye(), c.lookAt(), c.up(), what.fovY > 0 ? what.fovY : c.fovY(),
                              width, height);
    std::vector<int> counts = what.counts;
    if (options.quick && counts.size() > 2) counts = {counts.front(), counts.back()};

    const fs::path cache = fs::path(options.outDir).parent_path() / "render-cache";
    const std::string program = programKey();
    std::error_code ec;
    if (!program.empty()) fs::create_directories(cache, ec);

    mc::DemoFigure figure;
    figure.title = what.title;
    figure.caption = std::to_string(width) + " × " + std::to_string(height) +
                     ", one camera ray per pixel, for the lecture's slides";
    int reused = 0, rendered = 0;
    for (int n : counts) {
        const std::string name = "slide_" + what.stem + "_n" + fourDigits(n);
        char key[17];
        std::snprintf(key, sizeof key, "%016llx",
                      static_cast<unsigned long long>(fnv(
                          program + "|" + readAll(sceneFile) + "|" + std::to_string(width) + "x" +
                          std::to_string(height) + "|" + std::to_string(scene.camera.fovY()) + "|" +
                          std::to_string(n) + "|" + std::to_string(options.seed))));
        const std::string cached = (cache / (what.stem + "-" + key + ".pfm")).string();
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
            const mc::RenderResult r = mc::render(scene, integratorFor(n), ro);
            image = r.mean;
            ++rendered;
            if (!program.empty() && !mc::writePfm(cached, image, &error))
                std::printf("note: the render cache %s cannot be written (%s); rendering again "
                            "next time\n",
                            cached.c_str(), error.c_str());
        }
        if (!mc::writePng(options.outDir + "/" + name + ".png", image, what.exposure, &error))
            throw std::runtime_error(error);
        figure.series.push_back(
            {name + ".png", std::to_string(n) + " " + what.countLabel + (n == 1 ? "" : "s")});
    }
    figure.file = figure.series.front().file;
    std::printf("  %s for the slides (%dx%d): %d rendered, %d reused from %s\n", what.stem.c_str(),
                width, height, rendered, reused, cache.string().c_str());
    return figure;
}

} // namespace lab
