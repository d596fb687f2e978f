// Lab 7 driver (given): renders the Cornell box with your three path tracers and compares them.
//
//   lab07_path_tracing [--out DIR] [--seed S] [--quick]
//
// Renders lab7_cornell.json with pathTraceMis() at 1 to 256 samples a pixel, then the three
// strategies (BSDF sampling, next-event estimation, MIS) at the same sample count, and measures
// each image's relMSE (mean (x − ref)² / (ref² + 0.01)) against a render of your own
// pathTraceMis() at 4 times the most samples. Outputs: lab7_cornell_<strategy>_nNNNN.{png,pfm},
// lab7_cornell_reference.{png,pfm}, compare_lab7_cornell.png (the three strategies, the
// reference and their signed differences), table.txt and section.json.

#include "../common/driver.h"
#include "../common/timed_render.h"
#include "integrators.h"
#include "mc/compare_figure.h"
#include "mc/cpu_time.h"
#include "mc/scene_file.h"

#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

const char* const kScene = "lab7_cornell";
const lab7::Strategy kStrategies[] = {lab7::Strategy::Bsdf, lab7::Strategy::Nee,
                                      lab7::Strategy::Mis};

std::string samplesLabel(int n) {
    return std::to_string(n) + (n == 1 ? " sample" : " samples");
}

std::string renderName(lab7::Strategy strategy, int spp) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s_%s_n%04d", kScene, lab7::strategyName(strategy), spp);
    return buf;
}

void writeImage(const lab::DriverOptions& options, const mc::Image& image, const std::string& name,
                double exposure) {
    std::string error;
    const std::string base = options.outDir + "/" + name;
    if (!mc::writePng(base + ".png", image, exposure, &error) ||
        !mc::writePfm(base + ".pfm", image, &error))
        throw std::runtime_error(error);
}

std::string sceneFile(const lab::DriverOptions& options) {
    return lab::sceneFile(options, MCLAB_SOURCE_DIR "/scenes", kScene);
}

mc::Scene loadScene(const lab::DriverOptions& options) {
    mc::Scene scene = mc::loadScene(sceneFile(options));
    if (options.quick) {
        const mc::Camera& c = scene.camera;
        scene.camera =
            mc::Camera(c.eye(), c.lookAt(), c.up(), c.fovY(), c.width() / 4, c.height() / 4);
    }
    return scene;
}

// One render of `strategy` at `spp` samples a pixel, through the render cache.
lab::TimedRender renderWith(const lab::DriverOptions& options, const mc::Scene& scene,
                            lab7::Strategy strategy, int spp, const std::string& name) {
    std::vector<std::string> key = lab::renderKeyParts(options, sceneFile(options), scene);
    key.push_back(lab7::strategyName(strategy));
    key.push_back(std::to_string(spp));
    lab::TimedRender t = lab::cachedRender(options, name, key, [&] {
        mc::RenderOptions ro;
        ro.samplesPerPixel = spp;
        ro.seed = options.seed;
        ro.progress = mc::RenderOptions::Progress::Never;
        const double start = mc::processCpuSeconds();
        mc::RenderResult r =
            mc::render(scene, lab7::makeIntegrator(strategy, scene, scene.render.maxDepth), ro);
        return lab::TimedRender{r.mean,           mc::processCpuSeconds() - start,
                                r.stats.seconds,  r.nonFiniteSamples,
                                r.firstNonFinite, false};
    });
    lab::warnNonFinite(t, name);
    std::printf("  %s: %s%s\n", name.c_str(), samplesLabel(spp).c_str(),
                lab::reusedNote(t).c_str());
    std::fflush(stdout);
    return t;
}

void run(const lab::DriverOptions& options) {
    const mc::Scene scene = loadScene(options);
    const double exposure = scene.render.exposure;
    const std::vector<int> counts =
        options.quick ? std::vector<int>{1, 4} : std::vector<int>{1, 4, 16, 64, 256};
    const int most = counts.back();

    mc::DemoFigure series{"", "The Cornell box by MIS, 1 to " + samplesLabel(most),
                          "lab7_cornell.json (the Cornell Program of Computer Graphics' measured "
                          "box), up to " +
                              std::to_string(scene.render.maxDepth) +
                              " bounces, next-event estimation and BSDF sampling combined by the "
                              "power heuristic. Step through the sample counts: colour bleeds "
                              "from the red and green walls onto the blocks as the noise goes."};
    std::vector<lab::TimedRender> mis;
    for (int n : counts) {
        const std::string name = renderName(lab7::Strategy::Mis, n);
        mis.push_back(renderWith(options, scene, lab7::Strategy::Mis, n, name));
        writeImage(options, mis.back().image, name, exposure);
        series.series.push_back({name + ".png", samplesLabel(n)});
    }
    series.file = series.series.front().file;

    std::vector<lab::TimedRender> atMost;
    for (lab7::Strategy s : kStrategies) {
        if (s == lab7::Strategy::Mis) {
            atMost.push_back(mis.back());
            continue;
        }
        const std::string name = renderName(s, most);
        atMost.push_back(renderWith(options, scene, s, most, name));
        writeImage(options, atMost.back().image, name, exposure);
    }
    const int referenceSpp = 4 * most;
    const lab::TimedRender reference = renderWith(options, scene, lab7::Strategy::Mis, referenceSpp,
                                                  std::string(kScene) + "_reference");
    writeImage(options, reference.image, std::string(kScene) + "_reference", exposure);

    std::string table;
    char line[160];
    std::snprintf(line, sizeof line, "%-9s  %7s  %8s  %10s  %12s  %s\n", "strategy", "samples",
                  "cpu s", "relMSE", "relMSE x s", "measured");
    table += line;
    auto row = [&](lab7::Strategy s, int n, const lab::TimedRender& t) {
        const double e = mc::relativeMse(t.image, reference.image);
        std::snprintf(line, sizeof line, "%-9s  %7d  %8.2f  %10.3g  %12.3g  %s\n",
                      lab7::strategyName(s), n, t.cpuSeconds, e, e * t.cpuSeconds,
                      lab::measuredWhen(t.reused));
        table += line;
    };
    for (std::size_t i = 0; i < counts.size(); ++i)
        row(lab7::Strategy::Mis, counts[i], mis[i]);
    for (std::size_t i = 0; i + 1 < atMost.size(); ++i)
        row(kStrategies[i], most, atMost[i]);
    std::printf("\n%s", table.c_str());
    lab::writeOutputFile(options.outDir, "table.txt", table);

    mc::ComparisonFigure f;
    for (std::size_t i = 0; i < atMost.size(); ++i)
        f.rows.push_back({atMost[i].image, lab7::strategyName(kStrategies[i]), samplesLabel(most)});
    f.reference = reference.image;
    f.referenceTitle = "your reference";
    f.referenceSubtitle = "MIS, " + samplesLabel(referenceSpp);
    f.exposure = exposure;
    const std::string compare = std::string("compare_") + kScene + ".png";
    std::string error;
    if (!mc::writePng(options.outDir + "/" + compare, mc::renderComparison(f), 0.0, &error))
        throw std::runtime_error(error);

    lab::writeSection(
        options.outDir,
        {"Lab 7: global illumination, a path tracer",
         "The rendering equation by path tracing, three ways: BSDF sampling alone (light is "
         "found only when a path hits it), next-event estimation (a light sample at every "
         "vertex) and both combined by multiple importance sampling with the power heuristic. "
         "relMSE (mean (x - ref)^2 / (ref^2 + 0.01)) is against your own MIS render at " +
             samplesLabel(referenceSpp) + "; cpu s is CPU time summed over threads.",
         {{"Samples, time and relMSE", table}},
         {series,
          {compare, "BSDF sampling, NEE and MIS at " + samplesLabel(most),
           "Each row: one strategy's image, the reference, and (image - reference) / "
           "sqrt(reference^2 + 0.01), red where brighter, blue where darker. BSDF sampling "
           "alone is the noisiest: the small ceiling light is found by chance."}}});
}

// The demo page lists the lab even when a function is not written yet, saying which one.
void runChecked(const lab::DriverOptions& options) {
    try {
        run(options);
    } catch (const mc::NotImplemented& e) {
        const std::string& f = e.function();
        const std::string file =
            f.rfind("lab7::", 0) == 0
                ? "labs/07_path_tracing/path_tracing.cpp"
                : "labs/0" + f.substr(3, 1) + "_*/ (lab " + f.substr(3, 1) + ", which lab 7 uses)";
        lab::writeSection(options.outDir,
                          {"Lab 7: " + f.substr(f.rfind(':') + 1) + " not written yet",
                           std::string(e.what()) + ": write it in " + file +
                               ", then run ./mclab demo again to see the renders here.",
                           {},
                           {}});
        throw;
    }
}

} // namespace

int main(int argc, char** argv) {
    lab::DriverOptions options =
        lab::parseDriverOptions(argc, argv, "lab07_path_tracing", "out/07_path_tracing");
    return lab::runDriver(options, "labs/07_path_tracing/path_tracing.cpp", runChecked);
}
