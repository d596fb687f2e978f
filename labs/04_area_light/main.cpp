// Lab 4 driver (given): renders the lab's scenes with your directLight() at 1 to 256 light
// samples, and compares sampling the light's area with sampling directions on the hemisphere,
// at equal sample counts and at equal time.
//
//   lab04_area_light [--out DIR] [--seed S] [--quick]
//
// Every image uses one camera ray per pixel, through the same jittered position of the pixel in
// every image (the same seed), so images differ only in how the direct light was estimated.
// "n samples" is n light samples per light (n directions for the hemisphere strategies) at that
// one camera hit. Errors are relMSE against the course's reference: the reference solution's
// high-sample light-area render of the same scene with the same camera rays, stored in
// autograder/references/course/04_area_light/ (mc/course_reference.h). Where the course has none
// (another seed, say), it says so and measures against a high-sample render of your own
// directLight() instead. compare_SCENE.png shows, at the most light samples, your image, the
// reference and their signed difference.
//
//   lab04_area_light_solution --write-course-references ROOT [--quick]   (regenerates them)
//   lab04_area_light_solution --check-course-references ROOT [--quick]   (compares with them)

#include "../common/driver.h"
#include "../common/slide_render.h"
#include "../common/timed_render.h"
#include "integrators.h"
#include "mc/compare_figure.h"
#include "mc/cpu_time.h"
#include "mc/lab_reference.h"
#include "mc/render.h"
#include "mc/scene_file.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using lab4::Strategy;

const char* const kLab = "04_area_light";
const char* const kScenes[] = {"lab4_quad", "lab4_disc", "lab4_triangle", "lab4_lights"};
// The light sample counts of each scene's series (--quick stops at 64).
const std::vector<int> kCounts = {1, 4, 16, 64, 256};
// The light-area render whose time the hemisphere strategies get in the equal-time comparison.
const int kBudgetSamples = 16;

// CPU seconds of the whole process, all render threads summed: unlike wall time, it does not
// grow when other programs share the cores, so the equal-time comparison survives a busy machine.
struct Run {
    std::string scene, strategy;
    int samples = 0;
    double cpuSeconds = 0.0, wallSeconds = 0.0, relMse = 0.0;
    std::string png;
    bool reused = false; ///< read back from the render cache: timed by an earlier run
};

using Reference = mc::LabReference;

class Lab4Driver {
public:
    explicit Lab4Driver(const lab::DriverOptions& options) : options_(options) {}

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

    // Render with one camera ray per pixel.
    lab::TimedRender render(const mc::Scene& scene, const mc::Integrator& integrator) const {
        mc::RenderOptions ro;
        ro.samplesPerPixel = 1;
        ro.seed = options_.seed;
        ro.progress = mc::RenderOptions::Progress::Never;
        const double start = mc::processCpuSeconds();
        // A TODO's mc::NotImplemented on a render thread is rethrown here, for runDriver.
        mc::RenderResult r = mc::render(scene, integrator, ro);
        const double cpu = mc::processCpuSeconds() - start;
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
        run.strategy = lab4::strategyName(strategy);
        run.samples = samples;
        const std::string name = stem + "_" + tag(strategy) + "_n" + fourDigits(samples);
        lab::TimedRender r =
            cachedRender(scene, stem, name, lab4::makeIntegrator(strategy, samples));
        run.cpuSeconds = r.cpuSeconds;
        run.wallSeconds = r.wallSeconds;
        run.reused = r.reused;
        run.relMse = mc::relativeMse(r.image, reference);
        run.png = name + ".png";
        write(r.image, name, scene.render.exposure);
        if (image) *image = r.image;
        runs_.push_back(run);
        std::printf("  %-14s %-18s %5d samples  %7.3f cpu s  relMSE %.3e%s\n", stem.c_str(),
                    run.strategy.c_str(), samples, run.cpuSeconds, run.relMse,
                    lab::reusedNote(r).c_str());
        std::fflush(stdout);
        return run;
    }

    // Many light-area samples, with the images' camera rays and light samples independent of
    // theirs.
    mc::Image lightReference(const mc::Scene& scene, const std::string& stem, int samples,
                             double* cpu) {
        const lab::TimedRender r = render(
            scene, mc::withIndependentSamples(lab4::makeIntegrator(Strategy::LightArea, samples)));
        nonFinite_ += lab::warnNonFinite(r, stem + " reference");
        *cpu = r.cpuSeconds;
        return r.image;
    }

    // The course's reference for this scene, resolution and seed when there is one, else a
    // high-sample render of the student's own directLight(); says which.
    Reference reference(const mc::Scene& scene, const std::string& stem, int ownSamples) {
        Reference ref = mc::courseOrOwnReference(
            MCLAB_SOURCE_DIR, kLab, stem, scene, options_.seed, "  ", "light ", ownSamples,
            [&](double* cpu) {
                const lab::TimedRender r =
                    cachedRender(scene, stem, stem + "_own_reference_n" + fourDigits(ownSamples),
                                 mc::withIndependentSamples(
                                     lab4::makeIntegrator(Strategy::LightArea, ownSamples)));
                *cpu = r.cpuSeconds;
                return r.image;
            });
        write(ref.image, stem + "_reference", scene.render.exposure);
        return ref;
    }

    // compare_<stem>.png: the light-area image at `samples`, the reference, the difference.
    std::string writeComparison(const mc::Scene& scene, const std::string& stem,
                                const mc::Image& image, int samples, const Reference& ref) {
        mc::ComparisonFigure f;
        f.rows.push_back({image, "yours: light area",
                          std::to_string(samples) + (samples == 1 ? " sample" : " samples")});
        f.reference = ref.image;
        f.referenceTitle = ref.course ? "course reference" : "your own reference";
        f.referenceSubtitle = std::to_string(ref.samples) + " light samples";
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

    static std::string tag(Strategy s) {
        switch (s) {
        case Strategy::LightArea:
            return "light";
        case Strategy::LightAreaIndependent:
            return "light_independent";
        case Strategy::UniformHemisphere:
            return "uniform";
        case Strategy::CosineHemisphere:
            return "cosine";
        }
        return "?";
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

std::string samplesLabel(int n, const char* what) {
    return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
}

// The hemisphere strategy's sample count that takes the budget's CPU time, from two timed
// renders: cost ≈ a + b·n. Rounded to a square (the samples are a k × k jittered set), ≥ 1.
int equalTimeSamples(const Run& one, const Run& many, double budget) {
    double perSample = (many.cpuSeconds - one.cpuSeconds) / double(many.samples - one.samples);
    double fixed = one.cpuSeconds - perSample * one.samples;
    if (!(perSample > 0.0)) return many.samples;
    double n = (budget - fixed) / perSample;
    int k = int(std::lround(std::sqrt(std::fmax(1.0, n))));
    return std::max(1, k * k);
}

std::string tableText(const std::vector<Run>& runs) {
    std::string text;
    char line[200];
    std::snprintf(line, sizeof line, "%-14s  %-18s  %7s  %8s  %8s  %10s  %s\n", "scene", "strategy",
                  "samples", "cpu s", "wall s", "relMSE", "measured");
    text += line;
    for (const Run& r : runs) {
        std::snprintf(line, sizeof line, "%-14s  %-18s  %7d  %8.3f  %8.3f  %10.3e  %s\n",
                      r.scene.c_str(), r.strategy.c_str(), r.samples, r.cpuSeconds, r.wallSeconds,
                      r.relMse, lab::measuredWhen(r.reused));
        text += line;
    }
    return text;
}

void run(const lab::DriverOptions& options) {
    Lab4Driver driver(options);
    // Without a course reference: the reference's own error adds to each image's; at 1024
    // samples it adds about 1/8 to the 256-sample image's relMSE (jittered light samples: the
    // error falls as n^-1.5 here).
    const int referenceSamples = options.quick ? 256 : 1024;
    std::vector<int> counts = kCounts;
    if (options.quick) counts.pop_back();
    mc::DemoSection section{
        "Lab 4: direct light from area lights",
        "Direct light on diffuse surfaces from quad, disc and triangle lights, estimated by "
        "choosing points on each light by area (a k x k jittered set, one shadow ray each). "
        "Every image has one camera ray per pixel, through the same position in the pixel in "
        "every image; \"n samples\" means n light samples per light at that camera hit (n "
        "directions for the hemisphere strategies). relMSE = mean (x - ref)^2 / (ref^2 + 0.01) "
        "(tev's convention) against the course's reference, the reference solution's "
        "high-sample light-area render with the same camera rays (where the course has none "
        "for a scene, a " +
            std::to_string(referenceSamples) +
            "-sample render of your own directLight() with independent samples, and the "
            "figures say so); cpu s is CPU time summed over the render threads.",
        {},
        {}};

    std::vector<Run> budget; // the quad scene's light-area run whose time sets the budget
    mc::Image quadReference;
    for (const char* stem : kScenes) {
        std::printf("%s\n", stem);
        const mc::Scene scene = driver.load(stem);
        const Reference ref = driver.reference(scene, stem, referenceSamples);
        mc::DemoFigure figure{"", std::string(stem) + ": light area sampling",
                              scene.name + ".json, one camera ray per pixel, n light samples per "
                                           "light. Step through n to watch the noise in the "
                                           "penumbrae fall."};
        mc::Image most;
        for (int n : counts) {
            Run r = driver.renderRun(scene, stem, Strategy::LightArea, n, ref.image,
                                     n == counts.back() ? &most : nullptr);
            figure.series.push_back({r.png, samplesLabel(n, "sample")});
            if (std::string(stem) == "lab4_quad" && n == kBudgetSamples) budget.push_back(r);
        }
        figure.series.push_back({std::string(stem) + "_reference.png",
                                 (ref.course ? "course reference (" : "your reference (") +
                                     std::to_string(ref.samples) + ")"});
        figure.file = figure.series.front().file;
        section.figures.push_back(figure);
        const std::string refName =
            ref.course ? "course reference" : "your own reference (no course reference)";
        section.figures.push_back(
            {driver.writeComparison(scene, stem, most, counts.back(), ref),
             std::string(stem) + ": yours against the " + refName,
             "Light area sampling at " + samplesLabel(counts.back(), "sample") +
                 ": your image, the reference, and (your image - reference) / sqrt(reference^2 + "
                 "0.01), red where yours is brighter, blue where darker. Noise shows as speckle, "
                 "a wrong estimator as a colour over whole regions."});
        if (std::string(stem) == "lab4_quad") quadReference = ref.image;
    }

    // Why sampling the light wins: the quad scene with hemisphere directions, at equal sample
    // counts and at the light-area render's time.
    std::printf("lab4_quad: hemisphere sampling\n");
    const mc::Scene quad = driver.load("lab4_quad");
    const Run& light = budget.front();
    mc::DemoFigure equalCount{
        "", "Equal sample count: " + samplesLabel(kBudgetSamples, "sample"),
        "lab4_quad with " + std::to_string(kBudgetSamples) +
            " samples per camera hit: points on the light by area, against directions uniform on "
            "the hemisphere and cosine-weighted. A direction counts only if it happens to hit "
            "the light; a point on the light always does, unless it is in shadow."};
    mc::DemoFigure equalTime{"", "", ""};
    equalCount.series.push_back(
        {light.png, "light area, " + samplesLabel(light.samples, "sample")});
    equalTime.series.push_back({light.png, "light area, " + samplesLabel(light.samples, "sample")});
    std::vector<std::string> equalTimeCounts;
    bool timedEarlier = light.reused;
    for (Strategy s : {Strategy::UniformHemisphere, Strategy::CosineHemisphere}) {
        Run one = driver.renderRun(quad, "lab4_quad", s, 1, quadReference);
        Run same = driver.renderRun(quad, "lab4_quad", s, kBudgetSamples, quadReference);
        equalCount.series.push_back({same.png, std::string(lab4::strategyName(s)) + ", " +
                                                   samplesLabel(same.samples, "sample")});
        const int n = equalTimeSamples(one, same, light.cpuSeconds);
        Run timed =
            n == same.samples ? same : driver.renderRun(quad, "lab4_quad", s, n, quadReference);
        equalTime.series.push_back(
            {timed.png, std::string(lab4::strategyName(s)) + ", " + samplesLabel(n, "sample")});
        equalTimeCounts.push_back(std::to_string(n) + " " + lab4::strategyName(s));
        timedEarlier = timedEarlier || one.reused || same.reused || timed.reused;
    }
    char seconds[32];
    std::snprintf(seconds, sizeof seconds, "%.2f", light.cpuSeconds);
    // A lecturer shows this as a measurement: say when its times come from an earlier run.
    equalTime.title = std::string("Equal time: ") + seconds + " cpu s" +
                      (timedEarlier ? " (timed by an earlier run, reused)" : "");
    equalTime.caption =
        "lab4_quad in the CPU time of the " + std::to_string(light.samples) +
        "-sample light-area render: the hemisphere strategies get the sample "
        "count a timed run says fits (" +
        equalTimeCounts[0] + ", " + equalTimeCounts[1] +
        " directions). The relMSE table gives the measured times, and which of them an earlier "
        "run measured (column \"measured\").";
    equalCount.file = equalCount.series.front().file;
    equalTime.file = equalTime.series.front().file;
    section.figures.push_back(equalCount);
    section.figures.push_back(equalTime);

    // The lecture's slides: each scene at 16:9, 1 to 256 light samples.
    for (const char* stem : kScenes) {
        std::printf("%s: for the slides\n", stem);
        const std::string file = driver.sceneFile(stem);
        const mc::Scene full = mc::loadScene(file);
        section.figures.push_back(lab::renderForSlides(
            options, full, file,
            {stem, 960, 0.0, std::string(stem) + " for the slides", full.render.exposure},
            lab::countFrames({1, 16, 256}, "light sample",
                             [](int n) { return lab4::makeIntegrator(Strategy::LightArea, n); })));
    }

    const std::string table = tableText(driver.runs());
    std::printf("\n%s", table.c_str());
    lab::writeOutputFile(options.outDir, "table.txt", table);
    section.tables.push_back({"Strategy, samples, time and relMSE", table});
    lab::writeSection(options.outDir, section);
    if (driver.nonFinite())
        std::printf("warning: %llu NaN/Inf samples in all; a correct directLight() has none\n",
                    (unsigned long long)driver.nonFinite());
}

#ifdef MCLAB_COURSE_REFERENCE_COMMANDS
// The solution program's --write-course-references / --check-course-references: every scene
// at the full and (always) the --quick resolution, or with --quick at the --quick one only.
void courseReferences(const lab::DriverOptions& options,
                      const mc::CourseReferenceCommand& command) {
    // Light samples (k x k) of the course's stored references, at the full and the --quick
    // resolution: 16 times the most-sampled image's (256, --quick 64).
    const int kCourseSamples = 4096, kCourseSamplesQuick = 1024;
    std::vector<mc::CourseReferenceTask> tasks;
    for (bool quick : {false, true}) {
        if (options.quick && !quick) continue;
        lab::DriverOptions o = options;
        o.quick = quick;
        for (const char* stem : kScenes) {
            const mc::Scene scene = Lab4Driver(o).load(stem);
            const int spp = quick ? kCourseSamplesQuick : kCourseSamples;
            tasks.push_back({kLab, stem, scene.camera.width(), scene.camera.height(), o.seed, spp,
                             "lab04_area_light_solution, light area, independent light samples",
                             [o, scene, spp, stem] {
                                 double cpu = 0.0;
                                 return Lab4Driver(o).lightReference(scene, stem, spp, &cpu);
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
    lab::runNamingMissing(options, 4, "its renders, table and plots", run);
}

} // namespace

int main(int argc, char** argv) {
    const mc::CourseReferenceCommand command = mc::takeCourseReferenceCommand(argc, argv);
    lab::DriverOptions options =
        lab::parseDriverOptions(argc, argv, "lab04_area_light", "out/04_area_light");
    if (command.kind != mc::CourseReferenceCommand::Kind::None) {
#ifdef MCLAB_COURSE_REFERENCE_COMMANDS
        return lab::runDriver(options, "labs/04_area_light/area_light.cpp",
                              [&](const lab::DriverOptions& o) { courseReferences(o, command); });
#else
        std::fprintf(stderr, "lab04_area_light: only the solution's program "
                             "(lab04_area_light_solution) makes or checks course references\n");
        return 2;
#endif
    }
    return lab::runDriver(options, "labs/04_area_light/area_light.cpp", runChecked);
}
