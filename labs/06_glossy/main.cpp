// Lab 6 driver (given): renders the lecture's glossy spheres (Phong exponents 1 to 10⁴) with your
// glossyReflection() at 1 to 256 samples, and measures, at one glossy point, how the error of
// sampling the Phong lobe falls with time against sampling the cosine-weighted hemisphere.
//
//   lab06_glossy [--out DIR] [--seed S] [--quick]
//
// Every image uses one camera ray per pixel, through the same jittered position of the pixel in
// every image; "n samples" is n directions of the lobe (and n light samples for the diffuse
// part) at that one camera hit. The renders' relMSE is against the course's reference: the
// reference solution's high-sample render of the scene with the same camera rays, stored in
// autograder/references/course/06_glossy/ (mc/course_reference.h). Where the course has none
// (another seed, say), it says so and measures against a high-sample render of your own
// glossyReflection() instead. Outputs: lab6_spheres_nNNNN.{png,pfm},
// lab6_spheres_reference.{png,pfm}, compare_lab6_spheres.png (at the most samples: your image,
// the reference, their signed difference), table.txt, benchmark.txt, benchmark.svg (relMSE
// against CPU seconds, log-log) and section.json.
//
//   lab06_glossy_solution --write-course-references ROOT [--quick]   (regenerates them)
//   lab06_glossy_solution --check-course-references ROOT [--quick]   (compares with them)

#include "../common/driver.h"
#include "../common/slide_render.h"
#include "../common/timed_render.h"
#include "area_light.h"
#include "glossy.h"
#include "integrators.h"
#include "mc/compare_figure.h"
#include "mc/cpu_time.h"
#include "mc/frame.h"
#include "mc/hemisphere.h"
#include "mc/lab_reference.h"
#include "mc/plot.h"
#include "mc/scene_file.h"

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

const char* const kLab = "06_glossy";
const char* const kScene = "lab6_spheres";

std::string fourDigits(int n) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%04d", n);
    return buf;
}

std::string shortNumber(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", v);
    return buf;
}

std::string samplesLabel(int n) {
    return std::to_string(n) + (n == 1 ? " sample" : " samples");
}

// Adds `count` NaN/Inf samples to *nonFinite and says so on stdout; nothing without nonFinite.
void warnNonFinite(int samples, std::uint64_t count, mc::PixelCoord first,
                   std::uint64_t* nonFinite) {
    if (!count || !nonFinite) return;
    *nonFinite += count;
    std::printf("warning: %d samples: %llu NaN/Inf pixel samples, the first at pixel (%d, %d); "
                "counted as black\n",
                samples, (unsigned long long)count, first.x, first.y);
}

// One render at one camera ray per pixel; an exception from the integrator (a TODO's
// mc::NotImplemented) is rethrown here; NaN/Inf samples are reported (warnNonFinite).
// `independent`: light samples of their own (mc::withIndependentSamples), for a reference.
mc::RenderResult render(const mc::Scene& scene, int samples, std::uint64_t seed, double* cpu,
                        std::uint64_t* nonFinite, bool independent = false) {
    mc::RenderOptions ro;
    ro.samplesPerPixel = 1;
    ro.seed = seed;
    ro.progress = mc::RenderOptions::Progress::Never;
    const double start = mc::processCpuSeconds();
    mc::RenderResult r =
        mc::render(scene,
                   independent ? mc::withIndependentSamples(lab6::makeIntegrator(samples))
                               : lab6::makeIntegrator(samples),
                   ro);
    *cpu = mc::processCpuSeconds() - start;
    warnNonFinite(samples, r.nonFiniteSamples, r.firstNonFinite, nonFinite);
    return r;
}

std::string sceneFile(const lab::DriverOptions& options) {
    return lab::sceneFile(options, MCLAB_SOURCE_DIR "/scenes", kScene);
}

// render() through the render cache (timed_render.h) as entry `name`: read back when nothing it
// depends on changed since it was stored. NaN/Inf samples are reported, fresh or reused.
lab::TimedRender cachedRender(const lab::DriverOptions& options, const mc::Scene& scene,
                              const std::string& name, int samples, std::uint64_t* nonFinite,
                              bool independent = false) {
    lab::TimedRender t = lab::cachedRender(
        options, name, lab::renderKeyParts(options, sceneFile(options), scene), [&] {
            double cpu = 0.0;
            mc::RenderResult r = render(scene, samples, options.seed, &cpu, nullptr, independent);
            return lab::TimedRender{r.mean,           cpu,  r.stats.seconds, r.nonFiniteSamples,
                                    r.firstNonFinite, false};
        });
    warnNonFinite(samples, t.nonFiniteSamples, t.firstNonFinite, nonFinite);
    return t;
}

// ---------------------------------------------------------------------------------------------
// Time against error at one glossy point: the floor point below the middle sphere's front,
// looking at the light through its mirror direction, made glossy with exponent n.

struct BenchPoint {
    mc::SurfacePoint x;
    mc::Vec3 wo;
};

BenchPoint benchPoint(const mc::Scene& scene) {
    // The floor point whose mirror direction from the camera meets the light's centre
    // (0, 3.4, 1.6).
    const mc::Vec3 p(0.0, 0.0, 4.87), eye = scene.camera.eye();
    BenchPoint b;
    b.x = {p, mc::gamma(7) * mc::absVec(p), mc::Vec3(0, 1, 0)};
    b.wo = glm::normalize(eye - p);
    return b;
}

// The glossy reflection at b with `samples` directions of the cosine-weighted hemisphere: the
// same integrand as glossyReflection(), f·Lᵢ·cos θ / (cos θ / π).
mc::Vec3 cosineEstimate(const BenchPoint& b, const mc::Material& m, int samples, mc::Tracer& tracer,
                        mc::Rng& rng) {
    const mc::Scene& scene = tracer.scene();
    const mc::Frame frame(b.x.n);
    mc::Vec3 sum(0.0);
    for (int i = 0; i < samples; ++i) {
        const double u1 = rng.uniform(), u2 = rng.uniform();
        const mc::Vec3 local = mc::squareToCosineHemisphere({u1, u2});
        const mc::Vec3 wi = frame.toWorld(local);
        mc::Hit hit;
        if (!tracer.trace(mc::spawnRay(b.x.p, b.x.pError, b.x.n, wi), hit)) continue;
        mc::Vec3 li(0.0);
        if (scene.lightOf(hit.primitive)) li += scene.emitted(hit.primitive, hit.surface, -wi);
        const mc::Vec3 albedo = scene.materialOf(hit.primitive).diffuse;
        if (mc::maxComponent(albedo) > 0.0) {
            mc::SurfacePoint y = hit.surface;
            if (glm::dot(y.n, wi) > 0.0) y.n = -y.n;
            li += lab4::directLight(y, albedo, 1, tracer, rng);
        }
        sum += lab6::phongBrdf(m, b.x.n, b.wo, wi) * li * mc::kPi;
    }
    return sum / double(samples);
}

struct BenchRow {
    std::string strategy;
    double exponent = 0.0;
    int samples = 0;
    double secondsPerEstimate = 0.0, relMse = 0.0;
};

std::vector<BenchRow> benchmark(const mc::Scene& scene, const lab::DriverOptions& options) {
    const BenchPoint b = benchPoint(scene);
    const std::vector<double> exponents = {1, 10, 100, 1000};
    const std::vector<int> counts =
        options.quick ? std::vector<int>{1, 4, 16} : std::vector<int>{1, 4, 16, 64, 256};
    const int runs = options.quick ? 100 : 400;
    const int referenceSamples = options.quick ? 20000 : 400000;
    mc::Tracer tracer(scene);
    std::vector<BenchRow> rows;
    for (double n : exponents) {
        mc::Material m;
        m.diffuse = mc::Vec3(0.0);
        m.specular = mc::Vec3(0.8);
        m.exponent = n;
        mc::Rng refRng(options.seed ^ 0x9e3779b97f4a7c15ULL, std::uint64_t(n) + 1);
        const double ref = mc::luminance(
            lab6::glossyReflection(b.x, b.wo, m, referenceSamples, 1, tracer, refRng));
        for (int strategy = 0; strategy < 2; ++strategy) {
            for (int samples : counts) {
                double squared = 0.0;
                const double start = mc::threadCpuSeconds();
                for (int r = 0; r < runs; ++r) {
                    mc::Rng rng(options.seed, std::uint64_t(r) * 7919 + std::uint64_t(samples));
                    const mc::Vec3 e = strategy == 0 ? lab6::glossyReflection(b.x, b.wo, m, samples,
                                                                              1, tracer, rng)
                                                     : cosineEstimate(b, m, samples, tracer, rng);
                    squared += mc::sqr(mc::luminance(e) - ref);
                }
                BenchRow row;
                row.strategy = strategy == 0 ? "Phong lobe" : "cosine hemisphere";
                row.exponent = n;
                row.samples = samples;
                row.secondsPerEstimate = (mc::threadCpuSeconds() - start) / runs;
                row.relMse = squared / runs / mc::sqr(ref);
                rows.push_back(row);
            }
        }
        std::printf("  benchmark n = %g: reference %.5g (%d lobe samples)\n", n, ref,
                    referenceSamples);
    }
    return rows;
}

// benchmark() through the render cache, as one entry of its rows: read back, with the times an
// earlier run measured (*reused set), when the program, the scene file, the seed and --quick are
// that run's. A row's value: exponent, samples, seconds per estimate, relMSE, strategy.
std::vector<BenchRow> cachedBenchmark(const mc::Scene& scene, const lab::DriverOptions& options,
                                      bool* reused) {
    *reused = false;
    if (!options.cache) return benchmark(scene, options);
    mc::RenderCache& cache = *options.cache;
    const std::string name = "lab6_point_benchmark";
    const std::string key = cache.key(lab::renderKeyParts(options, sceneFile(options), scene));
    mc::CacheEntry entry;
    std::vector<BenchRow> rows;
    if (cache.load(name, key, entry)) {
        for (const auto& [row, value] : entry.values) {
            std::istringstream in(value);
            BenchRow r;
            in >> r.exponent >> r.samples >> r.secondsPerEstimate >> r.relMse >> std::ws;
            std::getline(in, r.strategy);
            if (row.rfind("row", 0) != 0 || in.fail() || r.strategy.empty()) break;
            rows.push_back(r);
        }
        *reused = !rows.empty() && rows.size() == entry.values.size();
        if (*reused) return rows;
    }
    rows = benchmark(scene, options);
    entry.values.clear();
    char value[200], row[32];
    for (std::size_t i = 0; i < rows.size(); ++i) {
        std::snprintf(row, sizeof row, "row%04zu", i); // sorted as run: the map orders by name
        std::snprintf(value, sizeof value, "%.17g %d %.17g %.17g %s", rows[i].exponent,
                      rows[i].samples, rows[i].secondsPerEstimate, rows[i].relMse,
                      rows[i].strategy.c_str());
        entry.values[row] = value;
    }
    std::string error;
    if (!cache.store(name, key, entry, &error))
        std::printf("note: %s is not cached (%s); it runs again next time\n", name.c_str(),
                    error.c_str());
    return rows;
}

std::string benchmarkTable(const std::vector<BenchRow>& rows) {
    std::string text;
    char line[200];
    std::snprintf(line, sizeof line, "%-18s  %8s  %7s  %12s  %10s\n", "strategy", "exponent",
                  "samples", "s/estimate", "relMSE");
    text += line;
    for (const BenchRow& r : rows) {
        std::snprintf(line, sizeof line, "%-18s  %8g  %7d  %12.3e  %10.3e\n", r.strategy.c_str(),
                      r.exponent, r.samples, r.secondsPerEstimate, r.relMse);
        text += line;
    }
    return text;
}

mc::LogLogPlot benchmarkPlot(const std::vector<BenchRow>& rows) {
    mc::LogLogPlot plot;
    plot.title = "Glossy reflection at one point: relMSE against CPU time";
    plot.xLabel = "CPU seconds per estimate";
    plot.yLabel = "relMSE";
    const char* colours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728"};
    int k = -1;
    double last = -1.0;
    for (const BenchRow& r : rows) {
        if (r.exponent != last) {
            last = r.exponent;
            ++k;
        }
        const bool lobe = r.strategy == "Phong lobe";
        const std::string label = r.strategy + ", n = " + shortNumber(r.exponent);
        if (plot.series.empty() || plot.series.back().label != label) {
            mc::PlotSeries s;
            s.label = label;
            s.color = colours[k % 4];
            s.dashed = !lobe;
            plot.series.push_back(s);
        }
        plot.series.back().x.push_back(r.secondsPerEstimate);
        plot.series.back().y.push_back(r.relMse);
    }
    return plot;
}

// ---------------------------------------------------------------------------------------------

mc::Scene loadScene(const lab::DriverOptions& options, bool quick) {
    mc::Scene scene = mc::loadScene(sceneFile(options));
    if (quick) {
        const mc::Camera& c = scene.camera;
        scene.camera =
            mc::Camera(c.eye(), c.lookAt(), c.up(), c.fovY(), c.width() / 2, c.height() / 2);
    }
    return scene;
}

using Reference = mc::LabReference;

// The course's reference for the scene, resolution and seed when there is one, else a
// high-sample render of the student's own glossyReflection(); says which.
Reference reference(const lab::DriverOptions& options, const mc::Scene& scene, int ownSamples,
                    std::uint64_t* nonFinite) {
    Reference ref = mc::courseOrOwnReference(
        MCLAB_SOURCE_DIR, kLab, kScene, scene, options.seed, "  ", "", ownSamples,
        [&](double* cpu) {
            lab::TimedRender r = cachedRender(
                options, scene, std::string(kScene) + "_own_reference_n" + fourDigits(ownSamples),
                ownSamples, nonFinite, true);
            *cpu = r.cpuSeconds;
            return r.image;
        });
    lab::writeImage(options, ref.image, std::string(kScene) + "_reference", scene.render.exposure);
    return ref;
}

void run(const lab::DriverOptions& options) {
    const mc::Scene scene = loadScene(options, options.quick);
    const std::vector<int> counts =
        options.quick ? std::vector<int>{1, 16} : std::vector<int>{1, 4, 16, 64, 256};
    std::uint64_t nonFinite = 0;
    std::vector<lab::TimedRender> results;
    std::vector<double> seconds;
    mc::DemoFigure series{"",
                          "The glossy spheres, 1 to " + std::to_string(counts.back()) + " samples",
                          "lab6_spheres.json: Phong exponents 1, 10, 100, 1000 and 10000 from "
                          "left to right, one camera ray per pixel, n directions of the lobe "
                          "and n light samples at its hit. Step through n: the lecture's 1 "
                          "sample is noisy, its 256 samples clean."};
    for (int n : counts) {
        const std::string name = std::string(kScene) + "_n" + fourDigits(n);
        results.push_back(cachedRender(options, scene, name, n, &nonFinite));
        seconds.push_back(results.back().cpuSeconds);
        lab::writeImage(options, results.back().image, name, scene.render.exposure);
        series.series.push_back({name + ".png", samplesLabel(n)});
        std::printf("  %s: %d samples, %.2f cpu s%s\n", kScene, n, seconds.back(),
                    lab::reusedNote(results.back()).c_str());
        std::fflush(stdout);
    }
    series.file = series.series.front().file;

    // The lecture's slide: the five spheres at 16:9, every one in view, 1 to 256 samples.
    std::printf("%s: for the slides\n", kScene);
    const std::string file = sceneFile(options);
    const mc::DemoFigure slides = lab::renderForSlides(
        options, mc::loadScene(file), file,
        {kScene, 960, 36.0, std::string(kScene) + " for the slides", scene.render.exposure},
        lab::countFrames({1, 16, 256}, "sample", [](int n) { return lab6::makeIntegrator(n); }));

    // Without a course reference: an independent render at 4 times the most samples, whose own
    // relMSE is a quarter of the most-sampled image's.
    const Reference ref = reference(options, scene, 4 * counts.back(), &nonFinite);
    series.series.push_back({std::string(kScene) + "_reference.png",
                             (ref.course ? "course reference (" : "your reference (") +
                                 std::to_string(ref.samples) + ")"});
    mc::ComparisonFigure f;
    f.rows.push_back({results.back().image, "yours", samplesLabel(counts.back())});
    f.reference = ref.image;
    f.referenceTitle = ref.course ? "course reference" : "your own reference";
    f.referenceSubtitle = samplesLabel(ref.samples);
    f.exposure = scene.render.exposure;
    const std::string compare = std::string("compare_") + kScene + ".png";
    std::string error;
    if (!mc::writePng(options.outDir + "/" + compare, mc::renderComparison(f), 0.0, &error))
        throw std::runtime_error(error);
    const std::string refName =
        ref.course ? "course reference" : "your own reference (no course reference)";

    std::string table;
    char line[160];
    std::snprintf(line, sizeof line, "%-14s  %7s  %8s  %10s  %s\n", "scene", "samples", "cpu s",
                  "relMSE", "measured");
    table += line;
    for (std::size_t i = 0; i < counts.size(); ++i) {
        std::snprintf(line, sizeof line, "%-14s  %7d  %8.2f  %10s  %s\n", kScene, counts[i],
                      seconds[i], shortNumber(mc::relativeMse(results[i].image, ref.image)).c_str(),
                      lab::measuredWhen(results[i].reused));
        table += line;
    }
    std::printf("\n%s", table.c_str());
    lab::writeOutputFile(options.outDir, "table.txt", table);

    bool benchReused = false;
    const std::vector<BenchRow> rows = cachedBenchmark(scene, options, &benchReused);
    // A measurement: say when it is an earlier run's.
    const std::string earlier = benchReused ? " (timed by an earlier run, reused)" : "";
    std::printf("benchmark: one glossy floor point, Phong lobe against cosine hemisphere%s\n",
                benchReused ? " [reused: timed by an earlier run]" : "");
    const std::string bench = benchmarkTable(rows);
    std::printf("\n%s", bench.c_str());
    lab::writeOutputFile(options.outDir, "benchmark.txt", bench);
    if (!mc::writeSvg(options.outDir + "/benchmark.svg", benchmarkPlot(rows), &error))
        throw std::runtime_error(error);

    mc::DemoSection section{
        "Lab 6: glossy reflection with the normalized Phong lobe",
        "Glossy spheres with the normalized Phong BRDF f = k_s (n+2)/(2 pi) cos^n(alpha), lit by "
        "a quad light: the diffuse part by lab 4's light-area sampling, the glossy part by "
        "sampling directions of the Phong lobe (density (n+1)/(2 pi) cos^n) about the mirror "
        "direction and tracing each to the light or the diffuse surface it meets. The relMSE "
        "column (mean (x - ref)^2 / (ref^2 + 0.01)) is against the " +
            refName + (ref.course ? ", the reference solution's " : ", ") +
            samplesLabel(ref.samples) +
            " render with the same camera rays; cpu s is CPU time summed over threads.",
        {{"Samples, time and relMSE", table},
         {"Phong lobe against cosine-hemisphere sampling, one glossy point" + earlier, bench}},
        {series,
         {compare, "Yours against the " + refName,
          "At " + samplesLabel(counts.back()) +
              ": your image, the reference, and (your image - reference) / sqrt(reference^2 + "
              "0.01), red where yours is brighter, blue where darker. Noise shows as speckle, a "
              "wrong estimator as a colour over whole spheres."},
         {"benchmark.svg", "Time against error: Phong lobe against cosine hemisphere" + earlier,
          "The glossy reflection at one floor point made glossy (k_s = 0.8), seen from the "
          "camera, whose mirror direction meets the light; relMSE of the luminance over many "
          "runs against CPU seconds per estimate, for exponents 1 to 1000. Solid: lobe "
          "sampling; dashed: cosine-weighted hemisphere sampling. The higher the exponent, the "
          "more the lobe's samples win."},
         slides}};
    lab::writeSection(options.outDir, section);
    if (nonFinite)
        std::printf("warning: %llu NaN/Inf samples in all; a correct glossyReflection() has "
                    "none\n",
                    (unsigned long long)nonFinite);
}

#ifdef MCLAB_COURSE_REFERENCE_COMMANDS
// The solution program's --write-course-references / --check-course-references: the scene at
// the full and (always) the --quick resolution, or with --quick at the --quick one only.
void courseReferences(const lab::DriverOptions& options,
                      const mc::CourseReferenceCommand& command) {
    // Lobe (and light) samples of the course's stored references, at the full and the --quick
    // resolution: 16 and 64 times the most-sampled image's (256, --quick 16).
    const int kCourseSamples = 4096, kCourseSamplesQuick = 1024;
    std::vector<mc::CourseReferenceTask> tasks;
    for (bool quick : {false, true}) {
        if (options.quick && !quick) continue;
        const mc::Scene scene = loadScene(options, quick);
        const int spp = quick ? kCourseSamplesQuick : kCourseSamples;
        const std::uint64_t seed = options.seed;
        tasks.push_back({kLab, kScene, scene.camera.width(), scene.camera.height(), seed, spp,
                         "lab06_glossy_solution, Phong lobe, independent samples",
                         [scene, spp, seed] {
                             double cpu = 0.0;
                             std::uint64_t nonFinite = 0;
                             return render(scene, spp, seed, &cpu, &nonFinite, true).mean;
                         }});
    }
    if (const int failed = mc::runCourseReferenceCommand(command, tasks, options.outDir)) {
        std::fprintf(stderr, "%d of %zu course references failed\n", failed, tasks.size());
        std::exit(1);
    }
}
#endif

// A function not written yet stops the program; the demo page still lists the lab, saying which
// function and which file (lab::runNamingMissing).
void runChecked(const lab::DriverOptions& options) {
    lab::runNamingMissing(options, 6, "its renders, table and benchmark", run);
}

} // namespace

int main(int argc, char** argv) {
    const mc::CourseReferenceCommand command = mc::takeCourseReferenceCommand(argc, argv);
    lab::DriverOptions options =
        lab::parseDriverOptions(argc, argv, "lab06_glossy", "out/06_glossy");
    if (command.kind != mc::CourseReferenceCommand::Kind::None) {
#ifdef MCLAB_COURSE_REFERENCE_COMMANDS
        return lab::runDriver(options, "labs/06_glossy/glossy.cpp",
                              [&](const lab::DriverOptions& o) { courseReferences(o, command); });
#else
        std::fprintf(stderr, "lab06_glossy: only the solution's program (lab06_glossy_solution) "
                             "makes or checks course references\n");
        return 2;
#endif
    }
    return lab::runDriver(options, "labs/06_glossy/glossy.cpp", runChecked);
}
