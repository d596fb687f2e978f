// Small helpers shared by the lab driver programs: options, output folder, error handling.
#pragma once

#include "mc/demo_section.h"
#include "mc/image.h"
#include "mc/not_implemented.h"
#include "mc/render_cache.h"
#include "mc/rng.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace lab {

struct DriverOptions {
    std::string outDir;     ///< where tables and figures go
    std::uint64_t seed = 1; ///< the table's runs use this seed; plots use seeds from it
    bool quick = false;     ///< fewer repetitions (for tests)
    std::string scenesDir;  ///< --scenes: where the scene files are; "" for the program's own
    /// Set by runDriver for the body: OUT/../render-cache, shared by every lab program of one
    /// demo (mc/render_cache.h). Null outside runDriver: nothing is cached.
    std::shared_ptr<mc::RenderCache> cache;
};

/// Parse "--out DIR --seed S --quick --scenes DIR". Prints usage and exits 2 on a bad flag.
DriverOptions parseDriverOptions(int argc, char** argv, const std::string& program,
                                 const std::string& defaultOut);

/// Run a driver's body: create the output folder; hand the body the options with their render
/// cache (the folder render-cache beside the output folder), and print the cache's summary line
/// after it; turn mc::NotImplemented into a message naming the function and the file to edit
/// (exit 1); report other exceptions (exit 1).
int runDriver(const DriverOptions& options, const std::string& studentFile,
              const std::function<void(const DriverOptions&)>& body);

/// Runs a lab program's body and, when it stops at a function not written yet (mc::NotImplemented),
/// writes the demo section "<heading>: <function> not written yet" saying which file to edit and
/// that the page will then show `shows`. A function of this lab (`lab`, e.g. 4: "lab4::...") is
/// rethrown, for runDriver to name the file; an earlier lab's ("lab3::...") is named with its
/// lab's student file (from the manifests) and the program exits 1.
void runNamingMissing(const DriverOptions& options, int lab, const std::string& shows,
                      const std::function<void(const DriverOptions&)>& body);

/// options.scenesDir/<stem>.json, or defaultDir/<stem>.json when no --scenes was given.
std::string sceneFile(const DriverOptions& options, const std::string& defaultDir,
                      const std::string& stem);

/// Root-mean-square error against the lecture's exact integral of `estimate(n, rng)` over `runs`
/// independent generators derived from `seed`.
double rmseOverRuns(const std::function<double(int, mc::Rng&)>& estimate, int n, int runs,
                    std::uint64_t seed);

/// Write an image as options.outDir/<name>.png (scaled by 2^exposure) and <name>.pfm (linear);
/// throws std::runtime_error with the file and the reason on failure.
void writeImage(const DriverOptions& options, const mc::Image& image, const std::string& name,
                double exposure);

/// Write dir/name and say so on stdout; exits 1 with the reason on failure.
void writeOutputFile(const std::string& dir, const std::string& name, const std::string& contents);
void writeSection(const std::string& dir, const mc::DemoSection& section);

} // namespace lab
