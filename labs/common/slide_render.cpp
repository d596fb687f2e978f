#include "slide_render.h"

#include "mc/image.h"

#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace lab {

namespace {

std::string readAll(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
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

    const std::string sceneText = readAll(sceneFile);

    mc::DemoFigure figure;
    figure.title = what.title;
    figure.caption = std::to_string(width) + " × " + std::to_string(height) +
                     ", one camera ray per pixel, for the lecture's slides";
    int reused = 0, rendered = 0;
    for (const SlideFrame& frame : frames) {
        const std::string name = "slide_" + what.stem + "_" + frame.tag;
        mc::CacheEntry entry;
        std::string key, error;
        if (options.cache)
            key = options.cache->key(
                {sceneText, std::to_string(width) + "x" + std::to_string(height),
                 std::to_string(scene.camera.fovY()), frame.tag, std::to_string(options.seed)});
        if (options.cache && options.cache->load(name, key, entry)) {
            ++reused;
        } else {
            mc::RenderOptions ro;
            ro.samplesPerPixel = 1;
            ro.seed = options.seed;
            ro.progress = mc::RenderOptions::Progress::Never;
            entry.image = mc::render(scene, frame.integrator, ro).mean;
            ++rendered;
            if (options.cache && !options.cache->store(name, key, entry, &error))
                std::printf("note: %s is not cached (%s); it is rendered again next time\n",
                            name.c_str(), error.c_str());
        }
        const mc::Image& image = entry.image;
        if (!mc::writePng(options.outDir + "/" + name + ".png", image, what.exposure, &error))
            throw std::runtime_error(error);
        figure.series.push_back({name + ".png", frame.label});
    }
    figure.file = figure.series.front().file;
    std::printf("  %s for the slides (%dx%d): %d rendered, %d reused from %s\n", what.stem.c_str(),
                width, height, rendered, reused,
                options.cache ? options.cache->dir().c_str() : "no cache");
    return figure;
}

} // namespace lab
