// mclab-bench-path: error against time for lab 7's three path tracers (the reference solution's
// BSDF sampling, next-event estimation and MIS), and the path tracer's figure of merit on Shirley's
// Cornell box at the size and depth of "Ray Tracing: The Rest of Your Life". Prints figures and
// asserts nothing. See docs/path-benchmark.md.
//
//   mclab-bench-path [--quick] [--out DIR] [--score IMAGE.pfm]...
//     --quick    the Cornell box and Veach's plates at a quarter of their size and up to 16
//                samples, without Shirley's box (a few seconds; what the demo runs)
//     --out DIR  where table.txt, the plots, section.json and Shirley's box's reference
//                (lab7_cornell_troyl_reference.pfm) go (default out/07_time_against_error)
//     --score F  also the relMSE of F, another renderer's 600x600 image of Shirley's box (linear
//                PFM), against the same reference; repeatable
//
// Every timed render runs on one thread, so its CPU time is one core's. relMSE (mean over pixels
// and channels of (x − ref)² / (ref² + 0.01)) is against a reference made of two MIS renders with
// random numbers of their own; the two halves' relMSE against each other, divided by 4, estimates
// what the reference's own noise adds to every figure, and is printed beside them.
#include "../labs/common/timed_render.h"
#include "bench_cli.h"
#include "integrators.h"
#include "mc/cpu_time.h"
#include "mc/demo_section.h"
#include "mc/lab_reference.h"
#include "mc/plot.h"
#include "mc/render.h"
#include "mc/scene_file.h"
#include "mc/text_file.h"

#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

const mc::bench::BenchProgram kProgram{"mclab-bench-path",
                                       "[--quick] [--out DIR] [--score IMAGE.pfm]..."};

using lab7::Strategy;

const Strategy kStrategies[] = {Strategy::Bsdf, Strategy::Nee, Strategy::Mis};
const char* const kColours[] = {"#d62728", "#1f77b4", "#2ca02c"};

struct Settings {
    bool quick = false;
    std::string outDir = "out/07_time_against_error";
    std::vector<std::string> score; ///< other renderers' images of Shirley's box
};

// A scene as the benchmark renders it: its file's text (part of every cache key), the scene at
// the benchmark's size and depth, and its stem.
struct BenchScene {
    std::string stem, text;
    mc::Scene scene;
};

BenchScene loadBenchScene(const std::string& stem, int widthDivisor, int maxDepth) {
    BenchScene b;
    b.stem = stem;
    const std::string path = std::string(MCLAB_SOURCE_DIR) + "/scenes/" + stem + ".json";
    std::ifstream in(path, std::ios::binary);
    b.text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    b.scene = mc::loadScene(path);
    const mc::Camera& c = b.scene.camera;
    b.scene.camera = mc::Camera(c.eye(), c.lookAt(), c.up(), c.fovY(), c.width() / widthDivisor,
                                c.height() / widthDivisor);
    if (maxDepth > 0) b.scene.render.maxDepth = maxDepth;
    return b;
}

// A render of `strategy` at `spp` samples a pixel through the render cache (read back when this
// program, the scene file's text and every setting are those of an earlier run). `threads` 1 for a
// timed render (one core); 0 (all) for a reference half, whose `seed` is its own and whose random
// numbers are independent of the timed renders' (mc::withIndependentSamples).
lab::TimedRender renderWith(const lab::DriverOptions& options, const BenchScene& b,
                            Strategy strategy, int spp, int threads, std::uint64_t seed,
                            bool independent) {
    const std::string name = "bench_path_" + b.stem + "_" + lab7::strategyName(strategy) + "_n" +
                             std::to_string(spp) +
                             (independent ? "_ref" + std::to_string(seed) : "");
    const mc::Camera& c = b.scene.camera;
    const std::vector<std::string> key{b.text,
                                       std::to_string(c.width()) + "x" + std::to_string(c.height()),
                                       "depth " + std::to_string(b.scene.render.maxDepth),
                                       "seed " + std::to_string(seed),
                                       "threads " + std::to_string(threads),
                                       independent ? "independent" : "own"};
    return lab::cachedRender(options, name, key, [&] {
        mc::RenderOptions ro;
        ro.samplesPerPixel = spp;
        ro.seed = seed;
        ro.threads = threads;
        ro.progress = mc::RenderOptions::Progress::Never;
        const mc::Integrator integrator =
            lab7::makeIntegrator(strategy, b.scene, b.scene.render.maxDepth);
        const double start = mc::processCpuSeconds();
        mc::RenderResult r = mc::render(
            b.scene, independent ? mc::withIndependentSamples(integrator) : integrator, ro);
        return lab::TimedRender{r.mean,           mc::processCpuSeconds() - start,
                                r.stats.seconds,  r.nonFiniteSamples,
                                r.firstNonFinite, false};
    });
}

// The reference of a scene: the mean of two independent MIS halves of `spp` samples each, and an
// estimate of its own relMSE (the halves' relMSE against each other is about 4 times it).
struct Reference {
    mc::Image image;
    double ownRelMse = 0.0;
    int samples = 0;
    double cpuSeconds = 0.0;
    bool reused = false;
};

Reference makeReference(const lab::DriverOptions& options, const BenchScene& b, int spp) {
    const lab::TimedRender a = renderWith(options, b, Strategy::Mis, spp, 0, 1001, true);
    const lab::TimedRender c = renderWith(options, b, Strategy::Mis, spp, 0, 1002, true);
    Reference ref;
    ref.image = a.image;
    for (std::size_t i = 0; i < ref.image.data().size(); ++i)
        ref.image.data()[i] = 0.5f * (a.image.data()[i] + c.image.data()[i]);
    ref.ownRelMse = mc::relativeMse(a.image, c.image) / 4.0;
    ref.samples = 2 * spp;
    ref.cpuSeconds = a.cpuSeconds + c.cpuSeconds;
    ref.reused = a.reused || c.reused;
    return ref;
}

std::string describe(const Reference& ref) {
    char line[200];
    std::snprintf(line, sizeof line,
                  "reference: MIS, %d independent samples a pixel (%.0f cpu s%s); its own relMSE "
                  "about %.2g\n",
                  ref.samples, ref.cpuSeconds, ref.reused ? ", an earlier run's" : "",
                  ref.ownRelMse);
    return line;
}

const char* kHeader = "%-20s %-5s %7s %9s %11s %11s  %s\n";

std::string row(const std::string& scene, Strategy s, int spp, const lab::TimedRender& t,
                double relMse) {
    char line[200];
    std::snprintf(line, sizeof line, "%-20s %-5s %7d %9.3f %11.3e %11.3e  %s%s\n", scene.c_str(),
                  lab7::strategyName(s), spp, t.cpuSeconds, relMse, relMse * t.cpuSeconds,
                  lab::measuredWhen(t.reused),
                  t.nonFiniteSamples
                      ? (" " + std::to_string(t.nonFiniteSamples) + " NaN/Inf samples").c_str()
                      : "");
    return line;
}

std::string tableHeader() {
    char line[200];
    std::snprintf(line, sizeof line, kHeader, "scene", "path", "samples", "cpu s", "relMSE",
                  "relMSE x s", "measured");
    return line;
}

// The three strategies on one scene at each of `counts` samples a pixel, one core: rows of the
// table and a plot of relMSE against CPU time.
std::string compareStrategies(const lab::DriverOptions& options, const BenchScene& b,
                              const std::vector<int>& counts, int referenceHalf,
                              const std::string& outDir, bool& anyReused) {
    const Reference ref = makeReference(options, b, referenceHalf);
    std::string table = b.stem + " (" + std::to_string(b.scene.camera.width()) + "x" +
                        std::to_string(b.scene.camera.height()) + ", max depth " +
                        std::to_string(b.scene.render.maxDepth) + "): " + describe(ref);
    std::fputs(table.c_str(), stdout);
    table += tableHeader();
    mc::LogLogPlot plot{"Lab 7: relMSE against CPU time, " + b.stem + " (" +
                            std::to_string(b.scene.camera.width()) + "x" +
                            std::to_string(b.scene.camera.height()) + ", one core)",
                        "CPU seconds",
                        "relMSE",
                        {}};
    anyReused = anyReused || ref.reused;
    for (std::size_t s = 0; s < 3; ++s) {
        mc::PlotSeries series{lab7::strategyName(kStrategies[s]), {}, {}, kColours[s]};
        for (int n : counts) {
            const lab::TimedRender t = renderWith(options, b, kStrategies[s], n, 1, 7, false);
            const double e = mc::relativeMse(t.image, ref.image);
            anyReused = anyReused || t.reused;
            const std::string line = row(b.stem, kStrategies[s], n, t, e);
            std::fputs(line.c_str(), stdout);
            std::fflush(stdout);
            table += line;
            series.x.push_back(t.cpuSeconds);
            series.y.push_back(e);
        }
        plot.series.push_back(series);
    }
    kProgram.write(outDir, "relmse_vs_time_" + b.stem + ".svg", mc::toSvg(plot));
    return table;
}

// Shirley's box at the book's 600x600 and 50 rays a path (49 bounces), MIS on one core: the
// figure of merit relMSE x seconds, which at fixed error per sample does not depend on the count.
std::string shirleyBox(const lab::DriverOptions& options, const Settings& settings,
                       bool& anyReused) {
    const BenchScene b = loadBenchScene("lab7_cornell_troyl", 1, 49);
    const Reference ref = makeReference(options, b, 2048);
    std::string table = "lab7_cornell_troyl (600x600, max depth 49 as the book's 50 rays), one "
                        "core: " +
                        describe(ref);
    std::fputs(table.c_str(), stdout);
    table += tableHeader();
    anyReused = anyReused || ref.reused;
    for (int n : {16, 64, 256}) {
        const lab::TimedRender t = renderWith(options, b, Strategy::Mis, n, 1, 7, false);
        anyReused = anyReused || t.reused;
        const std::string line =
            row(b.stem, Strategy::Mis, n, t, mc::relativeMse(t.image, ref.image));
        std::fputs(line.c_str(), stdout);
        std::fflush(stdout);
        table += line;
    }
    std::string error;
    if (!mc::writePfm(settings.outDir + "/lab7_cornell_troyl_reference.pfm", ref.image, &error))
        throw std::runtime_error(error);
    for (const std::string& file : settings.score) {
        mc::Image other;
        if (!mc::readPfm(file, other, &error)) throw std::runtime_error(error);
        if (other.width() != ref.image.width() || other.height() != ref.image.height())
            throw std::runtime_error(file + ": " + std::to_string(other.width()) + "x" +
                                     std::to_string(other.height()) + ", not the reference's " +
                                     std::to_string(ref.image.width()) + "x" +
                                     std::to_string(ref.image.height()));
        const auto bad = mc::findNonFinite(other);
        char line[400];
        std::snprintf(line, sizeof line, "scored: %s: relMSE %.3e%s\n", file.c_str(),
                      mc::relativeMse(other, ref.image),
                      bad ? " (it holds NaN or Inf pixels)" : "");
        std::fputs(line, stdout);
        table += line;
    }
    return table;
}

} // namespace

int main(int argc, char** argv) {
    Settings settings;
    kProgram.parse(argc, argv, settings.quick, settings.outDir,
                   {{"--score", [&](const std::string& f) { settings.score.push_back(f); }}});
    // Beside the lab programs' renders (OUT/render-cache): the demo runs this with --out OUT/NN_...
    lab::DriverOptions options;
    options.outDir = settings.outDir;
    options.cache = std::make_shared<mc::RenderCache>(mc::renderCacheBeside(settings.outDir));
    std::string table;
    bool anyReused = false;
    try {
        const int divisor = settings.quick ? 4 : 1;
        const std::vector<int> counts =
            settings.quick ? std::vector<int>{1, 4, 16} : std::vector<int>{1, 4, 16, 64};
        const int referenceHalf = settings.quick ? 256 : 1024;
        for (const char* stem : {"lab7_cornell", "lab7_veach"})
            table += compareStrategies(options, loadBenchScene(stem, divisor, 0), counts,
                                       referenceHalf, settings.outDir, anyReused) +
                     "\n";
        if (!settings.quick) table += shirleyBox(options, settings, anyReused);
    } catch (const std::exception& e) {
        kProgram.fail(e.what());
    }
    std::printf("%s\n", options.cache->summary().c_str());
    kProgram.write(settings.outDir, "table.txt", table);
    const std::string earlier = anyReused ? " (timed by an earlier run, reused)" : "";
    kProgram.writeSection(
        settings.outDir,
        {"Lab 7: time against error",
         "The reference solution's three path tracers at 1 to " +
             std::string(settings.quick ? "16" : "64") +
             " samples a pixel, each on one core: error against CPU time. On the Cornell box "
             "next-event estimation and MIS are close and both far ahead of BSDF sampling; "
             "on Veach's plates neither single strategy is good everywhere and MIS is best." +
             std::string(settings.quick
                             ? " Shirley's Cornell box at 600x600 against the book's own "
                               "code is in docs/path-benchmark.md (the full run)."
                             : ""),
         {{"relMSE against time" + earlier, table}},
         {{"relmse_vs_time_lab7_cornell.svg", "The Cornell box" + earlier,
           "Lower left is better: less error for less time. NEE's line lies under MIS's: the "
           "power heuristic gives the BSDF-sampled hits of this large light a weight near 0."},
          {"relmse_vs_time_lab7_veach.svg", "Veach's plates" + earlier,
           "Lower left is better: less error for less time."}}});
    return 0;
}
