// Lab 5 driver (given): renders the three lab 5 scenes (one sphere light of radius 0.05, 0.3
// and 1) with each of your three estimators, at equal sample counts and at equal time, and
// measures each image's error against the course's reference: the reference solution's
// high-sample cone render of the same scene with the same camera rays, stored in
// autograder/references/course/05_sphere_light/ (mc/course_reference.h). Where the course has
// none (another seed, say), it says so and measures against a high-sample render of your own
// cone estimator instead.
//
//   lab05_sphere_light [--out DIR] [--seed S] [--quick]
//   lab05_sphere_light_solution --write-course-references ROOT [--quick]   (regenerates them)
//   lab05_sphere_light_solution --check-course-references ROOT [--quick]   (compares with them)
//
// Every image uses one camera ray per pixel, through the same jittered position of the pixel in
// every image (the same seed), so images differ only in how the direct light was estimated.
// "n samples" is n directions (naive, cone) or points (area) per light at that one camera hit.
// Writes NAME.png and NAME.pfm per image, SCENE_reference.{png,pfm}, compare_SCENE.png (per
// strategy at the most samples: your image, the reference, their signed difference), table.txt
// (strategy, samples, seconds, relMSE), SCENE_time_error.svg (relMSE against CPU seconds,
// log-log) and section.json.

#include "../common/driver.h"
#include "../common/slide_render.h"
#include "../common/timed_render.h"
#include "integrators.h"
#include "mc/compare_figure.h"
#include "mc/cpu_time.h"
#include "mc/lab_reference.h"
#include "mc/plot.h"
#include "mc/render.h"
#include "mc/scene_file.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using lab5::Strategy;

const char* const kLab = "05_sphere_light";
const char* const kScenes[] = {"lab5_small", "lab5_medium", "lab5_large"};
// In the grader's order (naive, area, cone); the cone render sets the equal-time budget.
const Strategy kStrategies[] = {Strategy::Naive, Strategy::Area, Strategy::Cone};
const int kCone = 2;
const char* const kColours[] = {"#d62728", "#1f77b4", "#2ca02c"};
// The sample counts of each strategy's series (--quick stops at 16).
const std::vector<int> kCounts = {1, 4, 16, 64, 256};
// The equal-count comparison, and the cone render whose CPU time is the equal-time budget.
const int kBudgetSamples = 16;

struct Run {
    std::string scene, strategy;
    int samples = 0;
    double cpuSeconds = 0.0, wallSeconds = 0.0, relMse = 0.0;
    std::string png;
    bool reused = false; ///< read back from the render cache: timed by an earlier run
};

using Reference = mc::LabReference;

std::string samplesLabel(int n) {
    return std::to_string(n) + (n == 1 ? " sample" : " samples");
}

class Lab5Driver {
public:
    explicit Lab5Driver(const lab::DriverOptions& options) : options_(options) {}

    std::string sceneFile(const std::string& stem) const {
        return lab::sceneFile(options_, MCLAB_SOURCE_DIR "/scenes", stem);
    }

    mc::Scene load(const std::string& stem) const {
        mc::Scene scene = mc::loadScene(sceneFile(stem));
        if (options_.quick) { // a quarter of the pixels
            const mc::Camera& c = scene.camera;
            scene.camera = mc::Camera(c.eye(), c.lookAt(), c.up(), c.fovY(),
                                      std::max(1, c.width() / 2), std::max(1, c.height() / 2));
        }
        return scene;
    }

    // Render with one camera ray per pixel. CPU seconds of the whole process (all render
    // threads): unlike wall time, it does not grow when other programs share the cores, so the
    // equal-time comparison survives a busy machine.
    lab::TimedRender render(const mc::Scene& scene, const mc::Integrator& integrator) const {
        mc::RenderOptions ro;
        ro.samplesPerPixel = 1;
        ro.seed = options_.seed;
        ro.progress = mc::RenderOptions::Progress::Never;
        // Keep the first exception (a TODO's mc::NotImplemented), finish with black, rethrow.
        std::mutex mutex;
        std::exception_ptr first;
        std::atomic<bool> failed{false};
        mc::Integrator guarded = [&](const mc::Ray& ray, mc::Tracer& tracer, mc::Rng& rng) {
            if (failed.load(std::memory_order_relaxed)) return mc::Vec3(0.0);
            try {
                return integrator(ray, tracer, rng);
            } catch (...) {
                std::lock_guard<std::mutex> lock(mutex);
                if (!first) first = std::current_exception();
                failed = true;
                return mc::Vec3(0.0);
            }
        };
        const double start = mc::processCpuSeconds();
        mc::RenderResult r = mc::render(scene, guarded, ro);
        const double cpu = mc::processCpuSeconds() - start;
        if (first) std::rethrow_exception(first);
        return {r.mean, cpu, r.stats.seconds, r.nonFiniteSamples, r.firstNonFinite, false};
    }

    // The render `name` of scene `stem`, read back from the render cache when nothing it depends
    // on changed since it was stored.
    lab::TimedRender cachedRender(const mc::Scene& scene, const std::string& stem,
                                  const std::string& name, const mc::Integrator& integrator) {
        lab::TimedRender r =
            lab::cachedRender(options_, name, lab::renderKeyParts(options_, sceneFile(stem), scene),
                              [&] { return render(scene, integrator); });
        nonFinite_ += lab::warnNonFinite(r, name);
        return r;
    }

    // Render, write name.png and name.pfm, and measure the error against `reference`.
    Run renderRun(const mc::Scene& scene, const std::string& stem, Strategy strategy, int samples,
                  const mc::Image& reference, mc::Image* image = nullptr) {
        Run run;
        run.scene = stem;
        run.strategy = lab5::strategyName(strategy);
        run.samples = samples;
        const std::string name =
            stem + "_" + lab5::strategyTag(strategy) + "_n" + fourDigits(samples);
        lab::TimedRender r =
            cachedRender(scene, stem, name, lab5::makeIntegrator(strategy, samples));
        run.cpuSeconds = r.cpuSeconds;
        run.wallSeconds = r.wallSeconds;
        run.reused = r.reused;
        run.relMse = mc::relativeMse(r.image, reference);
        run.png = name + ".png";
        write(r.image, name, scene.render.exposure);
        if (image) *image = r.image;
        runs_.push_back(run);
        std::printf("  %-12s %-17s %5d samples  %7.3f cpu s  relMSE %.3e%s\n", stem.c_str(),
                    run.strategy.c_str(), samples, run.cpuSeconds, run.relMse,
                    lab::reusedNote(r).c_str());
        std::fflush(stdout);
        return run;
    }

    // Many cone samples, with the images' camera rays and light samples independent of theirs.
    mc::Image coneReference(const mc::Scene& scene, const std::string& stem, int samples,
                            double* cpu) {
        const lab::TimedRender r = render(
            scene, mc::withIndependentSamples(lab5::makeIntegrator(Strategy::Cone, samples)));
        nonFinite_ += lab::warnNonFinite(r, stem + " reference");
        *cpu = r.cpuSeconds;
        return r.image;
    }

    // The course's reference for this scene, resolution and seed when there is one, else a
    // high-sample render of the student's own cone estimator; says which.
    Reference reference(const mc::Scene& scene, const std::string& stem, int ownSamples) {
        Reference ref = mc::courseOrOwnReference(
            MCLAB_SOURCE_DIR, kLab, stem, scene, options_.seed, "  ", "cone ", ownSamples,
            [&](double* cpu) {
                const lab::TimedRender r = cachedRender(
                    scene, stem, stem + "_own_reference_n" + fourDigits(ownSamples),
                    mc::withIndependentSamples(lab5::makeIntegrator(Strategy::Cone, ownSamples)));
                *cpu = r.cpuSeconds;
                return r.image;
            });
        write(ref.image, stem + "_reference", scene.render.exposure);
        return ref;
    }

    // compare_<stem>.png: per strategy at `samples`, the image, the reference, the difference.
    std::string writeComparison(const mc::Scene& scene, const std::string& stem,
                                const std::vector<mc::Image>& images, int samples,
                                const Reference& ref) {
        mc::ComparisonFigure f;
        for (int s = 0; s < 3; ++s)
            f.rows.push_back({images[std::size_t(s)],
                              std::string("yours: ") + lab5::strategyName(kStrategies[s]),
                              samplesLabel(samples)});
        f.reference = ref.image;
        f.referenceTitle = ref.course ? "course reference" : "your own reference";
        f.referenceSubtitle = std::to_string(ref.samples) + " cone samples";
        f.exposure = scene.render.exposure;
        const std::string name = "compare_" + stem + ".png";
        std::string error;
        if (!mc::writePng(options_.outDir + "/" + name, mc::renderComparison(f), 0.0, &error))
            throw std::runtime_error(error);
        return name;
    }

    void write(const mc::Image& image, const std::string& name, double exposure) {
        lab::writeImage(options_, image, name, exposure);
    }

    static std::string fourDigits(int n) {
        char buf[16];
        std::snprintf(buf, sizeof buf, "%04d", n);
        return buf;
    }

    const std::vector<Run>& runs() const { return runs_; }
    std::uint64_t nonFinite() const { return nonFinite_; }

private:
    lab::DriverOptions options_;
    std::vector<Run> runs_;
    std::uint64_t nonFinite_ = 0;
};

// The sample count whose render takes `budget` CPU seconds, from two timed renders of the same
// strategy: cost ≈ a + b·n. At least 1.
int equalTimeSamples(const Run& one, const Run& many, double budget) {
    const double perSample =
        (many.cpuSeconds - one.cpuSeconds) / double(many.samples - one.samples);
    if (!(perSample > 0.0)) return many.samples; // too fast to time: keep the count
    const double fixed = one.cpuSeconds - perSample * one.samples;
    return std::max(1, int(std::lround((budget - fixed) / perSample)));
}

std::string tableText(const std::vector<Run>& runs) {
    std::string text;
    char line[200];
    std::snprintf(line, sizeof line, "%-12s  %-17s  %7s  %8s  %8s  %10s  %s\n", "scene", "strategy",
                  "samples", "cpu s", "wall s", "relMSE", "measured");
    text += line;
    for (const Run& r : runs) {
        std::snprintf(line, sizeof line, "%-12s  %-17s  %7d  %8.3f  %8.3f  %10.3e  %s\n",
                      r.scene.c_str(), r.strategy.c_str(), r.samples, r.cpuSeconds, r.wallSeconds,
                      r.relMse, lab::measuredWhen(r.reused));
        text += line;
    }
    return text;
}

// relMSE against CPU seconds, one line per strategy, for the scene's series.
void writeTimeErrorPlot(const std::string& dir, const std::string& stem,
                        const std::vector<Run>& runs, const std::vector<int>& counts) {
    mc::LogLogPlot plot{
        stem + ": relMSE against CPU time", "CPU seconds", "relMSE (tev's convention)", {}};
    for (int s = 0; s < 3; ++s) {
        mc::PlotSeries series{lab5::strategyName(kStrategies[s]), {}, {}, kColours[s]};
        for (const Run& r : runs)
            if (r.scene == stem && r.strategy == series.label &&
                std::find(counts.begin(), counts.end(), r.samples) != counts.end()) {
                series.x.push_back(r.cpuSeconds);
                series.y.push_back(r.relMse);
            }
        plot.series.push_back(series);
    }
    std::string error;
    if (!mc::writeSvg(dir + "/" + stem + "_time_error.svg", plot, &error))
        throw std::runtime_error(error);
}

void run(const lab::DriverOptions& options) {
    Lab5Driver driver(options);
    // Without a course reference: the reference's own relMSE adds to each image's; at 2048
    // samples it is 1/8 of the 256-sample cone image's (independent samples: relMSE falls as 1/n).
    const int referenceSamples = options.quick ? 256 : 2048;
    std::vector<int> counts = kCounts;
    if (options.quick) counts.resize(3);
    mc::DemoSection section{
        "Lab 5: direct light from a sphere light, three ways",
        "Direct light from one sphere light on diffuse spheres and a floor, at three light "
        "sizes with the same power, estimated three ways: naive (directions uniform on the "
        "hemisphere; only those that hit the light count), area (points uniform on the "
        "sphere's surface, converted to solid angle, one shadow ray each) and explicit "
        "(directions uniform in the cone the sphere subtends). Every image has one camera ray "
        "per pixel, through the same position in the pixel in every image. relMSE = mean (x - "
        "ref)^2 / (ref^2 + 0.01) (tev's convention) against the course's reference, the "
        "reference solution's high-sample cone render with the same camera rays (where the "
        "course has none for a scene, a " +
            std::to_string(referenceSamples) +
            "-sample render of your own cone estimator with independent samples, and the "
            "figures say so); cpu s is CPU time summed over the render threads. The equal-time "
            "images give the naive and area strategies the sample count that a timed run says "
            "fits in the CPU time of the " +
            std::to_string(kBudgetSamples) + "-sample cone render.",
        {},
        {}};

    for (const char* stem : kScenes) {
        std::printf("%s\n", stem);
        const mc::Scene scene = driver.load(stem);
        const Reference ref = driver.reference(scene, stem, referenceSamples);
        Run atBudget[3], atOne[3];
        std::vector<mc::Image> most(3);
        for (int s = 0; s < 3; ++s)
            for (int n : counts) {
                Run r = driver.renderRun(scene, stem, kStrategies[s], n, ref.image,
                                         n == counts.back() ? &most[std::size_t(s)] : nullptr);
                if (n == 1) atOne[s] = r;
                if (n == kBudgetSamples) atBudget[s] = r;
            }
        const std::string compare = driver.writeComparison(scene, stem, most, counts.back(), ref);
        const double budget = atBudget[kCone].cpuSeconds;
        const std::string refName =
            ref.course ? "course reference" : "your own reference (no course reference)";
        mc::DemoFigure equalCount{"", std::string(stem) + ": equal sample count",
                                  scene.name + ".json, " + samplesLabel(kBudgetSamples) +
                                      " per camera hit with each strategy, and the " + refName +
                                      "."};
        char seconds[32];
        std::snprintf(seconds, sizeof seconds, "%.2f", budget);
        mc::DemoFigure equalTime{
            "", std::string(stem) + ": equal time, " + seconds + " cpu s",
            scene.name + ".json in the CPU time of the " + samplesLabel(kBudgetSamples) +
                " cone render; the table gives each render's measured time (column \"measured\": "
                "now, or by an earlier run whose render was reused)."};
        bool timedEarlier = false;
        for (int s = 0; s < 3; ++s) {
            const std::string name = lab5::strategyName(kStrategies[s]);
            equalCount.series.push_back(
                {atBudget[s].png, name + ", " + samplesLabel(atBudget[s].samples)});
            Run timed = atBudget[s];
            if (s != kCone) {
                const int n = equalTimeSamples(atOne[s], atBudget[s], budget);
                if (n != atBudget[s].samples)
                    timed = driver.renderRun(scene, stem, kStrategies[s], n, ref.image);
            }
            equalTime.series.push_back({timed.png, name + ", " + samplesLabel(timed.samples)});
            timedEarlier = timedEarlier || atOne[s].reused || atBudget[s].reused || timed.reused;
        }
        // A lecturer shows this as a measurement: say when its times come from an earlier run.
        if (timedEarlier) equalTime.title += " (timed by an earlier run, reused)";
        equalCount.series.push_back({std::string(stem) + "_reference.png",
                                     (ref.course ? "course reference (" : "your reference (") +
                                         std::to_string(ref.samples) + ")"});
        equalCount.file = equalCount.series.front().file;
        equalTime.file = equalTime.series.front().file;
        section.figures.push_back(equalCount);
        section.figures.push_back(equalTime);
        section.figures.push_back(
            {compare, std::string(stem) + ": yours against the " + refName,
             "Each strategy at " + samplesLabel(counts.back()) +
                 ": your image, the reference, and (your image - reference) / sqrt(reference^2 + "
                 "0.01), red where yours is brighter, blue where darker. Noise shows as speckle, "
                 "a wrong estimator as a colour over the whole image."});
        writeTimeErrorPlot(options.outDir, stem, driver.runs(), counts);
        section.figures.push_back(
            {std::string(stem) + "_time_error.svg", std::string(stem) + ": error against time",
             "relMSE against CPU seconds for 1 to " + std::to_string(counts.back()) +
                 " samples per camera hit, log-log: a lower line is a better strategy at "
                 "every budget."});

        // The lecture's slide: naive, area and cone at the same sample count, at 16:9.
        std::printf("%s: for the slides\n", stem);
        const std::string file = driver.sceneFile(stem);
        const mc::Scene full = mc::loadScene(file);
        std::vector<lab::SlideFrame> frames;
        for (Strategy strategy : kStrategies)
            frames.push_back(
                {lab5::strategyTag(strategy),
                 std::string(lab5::strategyName(strategy)) + ", " + samplesLabel(kBudgetSamples),
                 lab5::makeIntegrator(strategy, kBudgetSamples)});
        section.figures.push_back(lab::renderForSlides(
            options, full, file,
            {stem, 960, 0.0, std::string(stem) + " for the slides", full.render.exposure}, frames));
    }

    const std::string table = tableText(driver.runs());
    std::printf("\n%s", table.c_str());
    lab::writeOutputFile(options.outDir, "table.txt", table);
    section.tables.push_back({"Strategy, samples, time and relMSE", table});
    lab::writeSection(options.outDir, section);
    if (driver.nonFinite())
        std::printf("warning: %llu NaN/Inf samples in all; correct estimators have none\n",
                    (unsigned long long)driver.nonFinite());
}

#ifdef MCLAB_COURSE_REFERENCE_COMMANDS
// The solution program's --write-course-references / --check-course-references: every scene
// at the full and (always) the --quick resolution, or with --quick at the --quick one only.
void courseReferences(const lab::DriverOptions& options,
                      const mc::CourseReferenceCommand& command) {
    // Cone samples of the course's stored references, at the full and the --quick resolution: 16
    // and 64 times the most-sampled image's (256, --quick 16).
    const int kCourseSamples = 4096, kCourseSamplesQuick = 1024;
    std::vector<mc::CourseReferenceTask> tasks;
    for (bool quick : {false, true}) {
        if (options.quick && !quick) continue;
        lab::DriverOptions o = options;
        o.quick = quick;
        for (const char* stem : kScenes) {
            const mc::Scene scene = Lab5Driver(o).load(stem);
            const int spp = quick ? kCourseSamplesQuick : kCourseSamples;
            tasks.push_back({kLab, stem, scene.camera.width(), scene.camera.height(), o.seed, spp,
                             "lab05_sphere_light_solution, cone, independent light samples",
                             [o, scene, spp, stem] {
                                 double cpu = 0.0;
                                 return Lab5Driver(o).coneReference(scene, stem, spp, &cpu);
                             }});
        }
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
    lab::runNamingMissing(options, 5, "its renders, table and time-against-error plots", run);
}

} // namespace

int main(int argc, char** argv) {
    const mc::CourseReferenceCommand command = mc::takeCourseReferenceCommand(argc, argv);
    lab::DriverOptions options =
        lab::parseDriverOptions(argc, argv, "lab05_sphere_light", "out/05_sphere_light");
    if (command.kind != mc::CourseReferenceCommand::Kind::None) {
#ifdef MCLAB_COURSE_REFERENCE_COMMANDS
        return lab::runDriver(options, "labs/05_sphere_light/sphere_light.cpp",
                              [&](const lab::DriverOptions& o) { courseReferences(o, command); });
#else
        std::fprintf(stderr, "lab05_sphere_light: only the solution's program "
                             "(lab05_sphere_light_solution) makes or checks course references\n");
        return 2;
#endif
    }
    return lab::runDriver(options, "labs/05_sphere_light/sphere_light.cpp", runChecked);
}
