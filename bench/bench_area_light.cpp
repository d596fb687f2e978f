// mclab-bench-area-light: error against time for lab 4's direct-light strategies on the quad-light
// scene: directions uniform over the hemisphere, cosine-weighted directions, and points on the
// light by area, independent or stratified (the reference solution's directLight()). Prints
// figures and asserts nothing. See docs/area-light-benchmark.md.
//
//   mclab-bench-area-light [--quick] [--out DIR]
//     --quick    an 80x60 image and a lighter reference (a few seconds; what the demo runs)
//     --out DIR  where table.txt, relmse_vs_time.svg and section.json go
//                (default out/04_time_against_error)
//
// Every render uses one camera ray per pixel with the same seed, so every image sees the same
// pixel positions and the error is the light estimate's alone. relMSE (tev's convention) is
// against a stratified light-area render with many light samples.
#include "bench_cli.h"
#include "integrators.h"
#include "mc/cpu_time.h"
#include "mc/demo_section.h"
#include "mc/plot.h"
#include "mc/render.h"
#include "mc/render_cache.h"
#include "mc/scene_file.h"

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace {

const mc::bench::BenchProgram kProgram{"mclab-bench-area-light", "[--quick] [--out DIR]"};

using lab4::Strategy;

struct Settings {
    bool quick = false;
    std::string outDir = "out/04_time_against_error";
};

struct Point {
    int samples;
    double seconds, relMse;
};

// One render and its CPU time; `reused` when the render cache held it, timed by an earlier run.
struct Timed {
    mc::Image image;
    double seconds = 0.0;
    bool reused = false;
};

// A render, read back from `cache` when this program, the scene file's text and the render's
// size, strategy and samples are those of an earlier run (mc/render_cache.h).
Timed renderWith(mc::RenderCache& cache, const std::string& sceneText, const mc::Scene& scene,
                 Strategy strategy, int samples) {
    // The entry's name: a file stem, so the strategy's words are joined by '_'.
    std::string stem = std::string("bench_area_light_") + lab4::strategyName(strategy) + "_n" +
                       std::to_string(samples);
    for (char& c : stem)
        if (c == ' ' || c == '-') c = '_';
    const std::string key = cache.key(
        {sceneText,
         std::to_string(scene.camera.width()) + "x" + std::to_string(scene.camera.height()),
         "seed 7"});
    mc::CacheEntry entry;
    Timed t;
    if (cache.load(stem, key, entry) && entry.values.count("cpuSeconds") && !entry.image.empty()) {
        t.image = std::move(entry.image);
        t.seconds = std::strtod(entry.values["cpuSeconds"].c_str(), nullptr);
        t.reused = true;
        return t;
    }
    mc::RenderOptions options;
    options.samplesPerPixel = 1;
    options.seed = 7;
    options.progress = mc::RenderOptions::Progress::Never;
    const double start = mc::processCpuSeconds();
    t.image = mc::render(scene, lab4::makeIntegrator(strategy, samples), options).mean;
    t.seconds = mc::processCpuSeconds() - start;
    char seconds[32];
    std::snprintf(seconds, sizeof seconds, "%.17g", t.seconds);
    entry.image = t.image;
    entry.values = {{"cpuSeconds", seconds}};
    std::string error;
    if (!cache.store(stem, key, entry, &error))
        std::printf("note: %s is not cached (%s)\n", stem.c_str(), error.c_str());
    return t;
}

} // namespace

int main(int argc, char** argv) {
    Settings settings;
    kProgram.parse(argc, argv, settings.quick, settings.outDir);
    mc::Scene scene;
    const std::string path = std::string(MCLAB_SOURCE_DIR) + "/scenes/lab4_quad.json";
    std::ifstream sceneIn(path, std::ios::binary);
    const std::string sceneText{std::istreambuf_iterator<char>(sceneIn),
                                std::istreambuf_iterator<char>()};
    // Beside the lab programs' renders (OUT/render-cache): the demo runs this with --out OUT/NN_...
    mc::RenderCache cache(mc::renderCacheBeside(settings.outDir));
    try {
        scene = mc::loadScene(path);
    } catch (const std::exception& e) {
        kProgram.fail(e.what());
    }
    const int width = settings.quick ? 80 : 160;
    const mc::Camera& c = scene.camera;
    scene.camera = mc::Camera(c.eye(), c.lookAt(), c.up(), c.fovY(), width, width * 3 / 4);

    const int referenceSamples = settings.quick ? 2048 : 4096;
    const Timed reference =
        renderWith(cache, sceneText, scene, Strategy::LightArea, referenceSamples);
    std::printf("reference: light area, %d stratified samples, %.1f cpu s%s\n", referenceSamples,
                reference.seconds, reference.reused ? " [reused: timed by an earlier run]" : "");

    const std::vector<int> counts =
        settings.quick ? std::vector<int>{1, 4, 16, 64} : std::vector<int>{1, 4, 16, 64, 256};
    const Strategy strategies[] = {Strategy::UniformHemisphere, Strategy::CosineHemisphere,
                                   Strategy::LightAreaIndependent, Strategy::LightArea};
    const char* colours[] = {"#d62728", "#ff7f0e", "#1f77b4", "#2ca02c"};
    std::string table;
    char line[200];
    std::snprintf(line, sizeof line, "%-26s %8s %10s %12s %14s  %s\n", "strategy", "samples",
                  "cpu s", "relMSE", "relMSE x time", "measured");
    table += line;
    mc::LogLogPlot plot{"Lab 4: relMSE against CPU time (quad light, " + std::to_string(width) +
                            "x" + std::to_string(width * 3 / 4) + ")",
                        "CPU seconds",
                        "relMSE",
                        {}};
    bool anyReused = false;
    for (std::size_t s = 0; s < 4; ++s) {
        mc::PlotSeries series{lab4::strategyName(strategies[s]), {}, {}, colours[s]};
        for (int n : counts) {
            const Timed r = renderWith(cache, sceneText, scene, strategies[s], n);
            const double error = mc::relativeMse(r.image, reference.image), seconds = r.seconds;
            anyReused = anyReused || r.reused;
            std::snprintf(line, sizeof line, "%-26s %8d %10.3f %12.3e %14.3e  %s\n",
                          lab4::strategyName(strategies[s]), n, seconds, error, error * seconds,
                          r.reused ? "earlier" : "now");
            table += line;
            std::fputs(line, stdout);
            series.x.push_back(seconds);
            series.y.push_back(error);
        }
        plot.series.push_back(series);
    }

    std::printf("%s\n", cache.summary().c_str());
    // A measurement: say when its times are an earlier run's (column "measured" says which).
    const std::string earlier = anyReused ? " (timed by an earlier run, reused)" : "";
    kProgram.write(settings.outDir, "table.txt", table);
    kProgram.write(settings.outDir, "relmse_vs_time.svg", mc::toSvg(plot));
    kProgram.writeSection(
        settings.outDir,
        {"Lab 4: time against error",
         "The same scene by four strategies at 1 to 256 samples per camera ray: error "
         "against CPU time. Sampling the light beats sampling directions by orders of "
         "magnitude at equal time, and stratified light samples beat independent ones more "
         "the more samples there are.",
         {{"relMSE against time (one camera ray per pixel)" + earlier, table}},
         {{"relmse_vs_time.svg", "relMSE against CPU time" + earlier,
           "Lower left is better: less error for less time."}}});
    return 0;
}
