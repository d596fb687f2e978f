// Lab 7 driver (given): renders the Cornell box with your path tracers and compares the three
// strategies at equal time on it and on Veach's plates.
//
//   lab07_path_tracing [--out DIR] [--seed S] [--quick]
//
// Renders lab7_cornell.json with pathTraceMis() at 1 to 1024 samples a pixel (--quick: 1 and 4,
// at a quarter of the size); then, on lab7_cornell and lab7_veach, BSDF sampling, next-event
// estimation and MIS each for the same CPU time (4 s; --quick 0.05 s), the sample count of each
// set by a 4-sample pilot render. relMSE (mean (x − ref)² / (ref² + 0.01)) is against renders of
// your own pathTraceMis() with random numbers of their own. Outputs:
// <scene>_<strategy>_nNNNN[_equal_time].{png,pfm}, <scene>_reference.{png,pfm},
// compare_<scene>.png (the three strategies, the reference and their signed differences),
// table.txt and section.json.

#include "../common/driver.h"
#include "../common/timed_render.h"
#include "integrators.h"
#include "mc/compare_figure.h"
#include "mc/cpu_time.h"
#include "mc/lab_reference.h"
#include "mc/scene_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

const char* const kCornell = "lab7_cornell";
const char* const kVeach = "lab7_veach";
const lab7::Strategy kStrategies[] = {lab7::Strategy::Bsdf, lab7::Strategy::Nee,
                                      lab7::Strategy::Mis};

std::string samplesLabel(int n) {
    return std::to_string(n) + (n == 1 ? " sample" : " samples");
}

std::string renderName(const std::string& stem, lab7::Strategy strategy, int spp) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s_%s_n%04d", stem.c_str(), lab7::strategyName(strategy), spp);
    return buf;
}

std::string sceneFile(const lab::DriverOptions& options, const std::string& stem) {
    return lab::sceneFile(options, MCLAB_SOURCE_DIR "/scenes", stem);
}

mc::Scene loadScene(const lab::DriverOptions& options, const std::string& stem) {
    mc::Scene scene = mc::loadScene(sceneFile(options, stem));
    if (options.quick) {
        const mc::Camera& c = scene.camera;
        scene.camera =
            mc::Camera(c.eye(), c.lookAt(), c.up(), c.fovY(), c.width() / 4, c.height() / 4);
    }
    return scene;
}

// One render of `strategy` at `spp` samples a pixel, through the render cache. `independent`:
// random numbers of its own (mc::withIndependentSamples), for a reference that shares no sample
// with the images it measures.
lab::TimedRender renderWith(const lab::DriverOptions& options, const mc::Scene& scene,
                            const std::string& stem, lab7::Strategy strategy, int spp,
                            const std::string& name, bool independent = false) {
    std::vector<std::string> key = lab::renderKeyParts(options, sceneFile(options, stem), scene);
    key.push_back(lab7::strategyName(strategy));
    key.push_back(std::to_string(spp));
    if (independent) key.push_back("independent");
    lab::TimedRender t = lab::cachedRender(options, name, key, [&] {
        mc::RenderOptions ro;
        ro.samplesPerPixel = spp;
        ro.seed = options.seed;
        ro.progress = mc::RenderOptions::Progress::Never;
        const double start = mc::processCpuSeconds();
        const mc::Integrator integrator =
            lab7::makeIntegrator(strategy, scene, scene.render.maxDepth);
        mc::RenderResult r = mc::render(
            scene, independent ? mc::withIndependentSamples(integrator) : integrator, ro);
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

std::string relMseRow(const std::string& scene, lab7::Strategy s, int spp,
                      const lab::TimedRender& t, const mc::Image& reference) {
    const double e = mc::relativeMse(t.image, reference);
    char line[160];
    std::snprintf(line, sizeof line, "%-13s  %-8s  %7d  %8.2f  %10.3g  %12.3g  %s\n", scene.c_str(),
                  lab7::strategyName(s), spp, t.cpuSeconds, e, e * t.cpuSeconds,
                  lab::measuredWhen(t.reused));
    return line;
}

// The three strategies at equal CPU time on one scene: each renders the samples a pixel that a
// 4-sample pilot render (cached with its timing, so a rerun reuses the same counts) says fit in
// `budget` CPU seconds; then an independent MIS reference at 4 times MIS's count. Adds the rows
// to `table` and returns the comparison figure's file.
std::string equalTime(const lab::DriverOptions& options, const std::string& stem, double budget,
                      std::string& table, std::string& note) {
    const mc::Scene scene = loadScene(options, stem);
    std::vector<lab::TimedRender> renders;
    std::vector<int> spps;
    for (lab7::Strategy s : kStrategies) {
        const lab::TimedRender pilot =
            renderWith(options, scene, stem, s, 4, renderName(stem, s, 4) + "_pilot");
        const double perSample = std::max(pilot.cpuSeconds / 4.0, 1e-6);
        spps.push_back(std::clamp(int(std::lround(budget / perSample)), 1, 1 << 16));
        const std::string name = renderName(stem, s, spps.back()) + "_equal_time";
        renders.push_back(renderWith(options, scene, stem, s, spps.back(), name));
        lab::writeImage(options, renders.back().image, name, scene.render.exposure);
    }
    const int referenceSpp = 4 * spps.back();
    const lab::TimedRender reference = renderWith(options, scene, stem, lab7::Strategy::Mis,
                                                  referenceSpp, stem + "_reference", true);
    lab::writeImage(options, reference.image, stem + "_reference", scene.render.exposure);
    mc::ComparisonFigure f;
    for (std::size_t i = 0; i < renders.size(); ++i) {
        table += relMseRow(stem, kStrategies[i], spps[i], renders[i], reference.image);
        char sub[64];
        std::snprintf(sub, sizeof sub, "%s, %.1f cpu s", samplesLabel(spps[i]).c_str(),
                      renders[i].cpuSeconds);
        f.rows.push_back({renders[i].image, lab7::strategyName(kStrategies[i]), sub});
    }
    f.reference = reference.image;
    f.referenceTitle = "your reference";
    f.referenceSubtitle = "MIS, " + samplesLabel(referenceSpp);
    f.exposure = scene.render.exposure;
    const std::string compare = "compare_" + stem + ".png";
    std::string error;
    if (!mc::writePng(options.outDir + "/" + compare, mc::renderComparison(f), 0.0, &error))
        throw std::runtime_error(error);
    note += " " + stem + ": reference MIS, " + samplesLabel(referenceSpp) + ".";
    return compare;
}

void run(const lab::DriverOptions& options) {
    const mc::Scene scene = loadScene(options, kCornell);
    const double exposure = scene.render.exposure;
    const std::vector<int> counts =
        options.quick ? std::vector<int>{1, 4} : std::vector<int>{1, 4, 16, 64, 256, 1024};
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
        const std::string name = renderName(kCornell, lab7::Strategy::Mis, n);
        mis.push_back(renderWith(options, scene, kCornell, lab7::Strategy::Mis, n, name));
        lab::writeImage(options, mis.back().image, name, exposure);
        series.series.push_back({name + ".png", samplesLabel(n)});
    }
    series.file = series.series.front().file;
    // The reference of the series: as many samples as its last image, drawn independently, so
    // the last image's relMSE counts the reference's noise as much as its own.
    const lab::TimedRender reference =
        renderWith(options, scene, kCornell, lab7::Strategy::Mis, most,
                   std::string(kCornell) + "_series_reference", true);

    const char* header = "%-13s  %-8s  %7s  %8s  %10s  %12s  %s\n";
    char line[160];
    std::snprintf(line, sizeof line, header, "scene", "strategy", "samples", "cpu s", "relMSE",
                  "relMSE x s", "measured");
    std::string table = line;
    for (std::size_t i = 0; i < counts.size(); ++i)
        table += relMseRow(kCornell, lab7::Strategy::Mis, counts[i], mis[i], reference.image);
    std::string equalTable = line, note;
    const double budget = options.quick ? 0.05 : 4.0;
    const std::string cornell = equalTime(options, kCornell, budget, equalTable, note);
    const std::string veach = equalTime(options, kVeach, budget, equalTable, note);
    std::printf("\n%s\nequal time:\n%s", table.c_str(), equalTable.c_str());
    lab::writeOutputFile(options.outDir, "table.txt", table + "\nequal time:\n" + equalTable);

    const std::string diffCaption =
        "Each row: one strategy's image at the same CPU time, the reference, and (image - "
        "reference) / sqrt(reference^2 + 0.01), red where brighter, blue where darker. ";
    char budgetText[32];
    std::snprintf(budgetText, sizeof budgetText, "%.2g", budget);
    lab::writeSection(
        options.outDir,
        {"Lab 7: global illumination, a path tracer",
         "The rendering equation by path tracing, three ways: BSDF sampling alone (light is "
         "found only when a path hits it), next-event estimation (a light sample at every "
         "vertex) and both combined by multiple importance sampling with the power heuristic. "
         "relMSE is mean (x - ref)^2 / (ref^2 + 0.01) against your own MIS renders with "
         "random numbers of their own: for the series, one of " +
             samplesLabel(most) + ";" + note +
             " cpu s is CPU time summed over threads; equal time is " + budgetText +
             " cpu s a strategy, its sample count set by a 4-sample pilot render.",
         {{"The Cornell box by MIS: samples, time and relMSE", table},
          {"BSDF sampling, NEE and MIS at equal time", equalTable}},
         {series,
          {cornell, "The Cornell box: BSDF sampling, NEE and MIS at equal time",
           diffCaption + "BSDF sampling alone is the noisiest: the small ceiling light is found "
                         "by chance. NEE and MIS are close: every surface is diffuse."},
          {veach, "Veach's plates: BSDF sampling, NEE and MIS at equal time",
           diffCaption + "Four plates of Phong exponent 10 (front) to 10^4 (back) mirror four "
                         "lights of equal power and radii 0.01 to 1. Light sampling fails on "
                         "the sharp plates and the big light, BSDF sampling on the rough "
                         "plates and the small lights; MIS is good everywhere."}}});
}

// A function not written yet stops the program; the demo page still lists the lab, saying which
// function and which file (lab::runNamingMissing).
void runChecked(const lab::DriverOptions& options) {
    lab::runNamingMissing(options, 7, "the renders", run);
}

} // namespace

int main(int argc, char** argv) {
    lab::DriverOptions options =
        lab::parseDriverOptions(argc, argv, "lab07_path_tracing", "out/07_path_tracing");
    return lab::runDriver(options, "labs/07_path_tracing/path_tracing.cpp", runChecked);
}
