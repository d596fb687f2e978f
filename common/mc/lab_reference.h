// What the lab programs of labs 4-6 share about their reference images: the high-sample render
// whose light samples are independent of the images' own, the choice between the course's
// stored reference (course_reference.h) and the program's own render, and the solution
// programs' commands that write and check the stored references.
#pragma once

#include "mc/course_reference.h"
#include "mc/render.h"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace mc {

/// `integrator` with the camera ray of the images (mc::render draws it before the call) and
/// light samples of its own: it seeds a generator from two draws of the pixel's and hands that to
/// `integrator`. A reference made with it has the images' camera rays but independent noise.
Integrator withIndependentSamples(const Integrator& integrator);

/// The line a lab program prints when it measures against the course's reference...
inline constexpr const char* kCourseReferenceLabel = "reference: course";
/// ... and when it found none and renders its own.
inline constexpr const char* kOwnReferenceLabel =
    "reference: your own high-sample render (no course reference for this scene)";

/// A lab program's reference image for one scene: the course's stored one, or its own render.
struct LabReference {
    Image image;
    bool course = false; ///< the course's stored reference, not the student's own render
    int samples = 0;     ///< samples per pixel it was made with
};

/// The course's stored reference of `stem` at the scene's resolution and `seed` under `root`
/// (findCourseReference) when there is one, else `ownRender(&cpuSeconds)`, the program's own
/// high-sample render with `ownSamples` samples of the student's estimator. Prints which, on
/// stdout: "<indent><stem>: reference: course (the solution's N <sampleWord>samples)", or the
/// kOwnReferenceLabel line with why there is no course reference and the render's CPU time.
LabReference courseOrOwnReference(const std::string& root, const std::string& lab,
                                  const std::string& stem, const Scene& scene, std::uint64_t seed,
                                  const std::string& indent, const std::string& sampleWord,
                                  int ownSamples,
                                  const std::function<Image(double* cpuSeconds)>& ownRender);

/// The solution programs' reference commands, taken off the command line before the program's
/// own options are parsed:
///   --write-course-references ROOT   render the course references and write them under ROOT
///   --check-course-references ROOT   render them and compare with those stored under ROOT
struct CourseReferenceCommand {
    enum class Kind { None, Write, Check } kind = Kind::None;
    std::string root;
};
/// Removes the command's flag and value from argv (argc shrinks). A flag without a value, or
/// both flags, print a message to stderr and exit 2.
CourseReferenceCommand takeCourseReferenceCommand(int& argc, char** argv);

/// One stored reference: a scene at one resolution and seed, rendered by `render` at `spp`.
struct CourseReferenceTask {
    std::string lab, scene; ///< the lab's folder, the scene file's stem
    int width = 0, height = 0;
    std::uint64_t seed = 1;
    int spp = 1;
    std::string producedBy;
    std::function<Image()> render; ///< the reference solution's render; finite, ≥ 0
};

/// The tolerance of the check: relMSE (image.h) of the fresh render, stored and read back the
/// same way, against the stored reference. The same program on the same platform gives exactly
/// 0; another compiler's rounding may move a few of the thousands of samples of a few pixels,
/// which stays orders of magnitude below this; a wrong estimator (a factor 2π, a missing
/// cosine) gives relMSE above 1e-2.
inline constexpr double kCourseReferenceTolerance = 1e-7;

/// Run `command` over `tasks` under command.root: Write renders and writes each (creating
/// folders); Check renders each into `scratchDir`, reads it back and compares it with the stored
/// one, printing one line per task with its relMSE and the tolerance. Returns the number of
/// tasks that failed (a write error, a missing or unreadable stored reference, a relMSE above
/// kCourseReferenceTolerance or not finite), each named on stderr.
int runCourseReferenceCommand(const CourseReferenceCommand& command,
                              const std::vector<CourseReferenceTask>& tasks,
                              const std::string& scratchDir);

} // namespace mc
