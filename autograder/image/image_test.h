// Image tests for a lab's judge: one call renders each of a test's images with the student's
// code (in the probe, a child process), compares it with the stored reference and fills the
// TestResult.
//
// A test lists its images in lab.json, in its params:
//   "reference_images": [{"name": "quad_light", "args": ["render", "scene=0"], "spp": 128,
//                         "reference_spp": 8192, "exposure": 0, "block": 8}]
//   name           [A-Za-z0-9_-]+, unique in the lab: the reference's file name
//   args           the probe's arguments; the grader appends "spp=<spp>" and "seed=<seed>"
//   spp            samples per pixel of the student's render (≥ 1)
//   reference_spp  samples per pixel of the reference (≥ 16 × spp: the checks take the
//                  reference's variance as exact)
//   exposure       optional, stops for the report's pictures (default: the reference's 99th
//                  percentile shows as white)
//   block          optional, block size of the block check (default 8, ≥ 2)
//
// The probe answers those arguments with (probe_image.h's putRenderedImage does it):
//   "width", "height", "spp"  one value each: whole numbers ≥ 1 (spp as asked)
//   "mean", "variance"        width·height·3 values each, row-major from the top row, RGB
//                             interleaved; variance = the unbiased s² of one sample
//   "nonfinite_samples"       optional: how many samples were NaN/Inf (mc::render counts them as
//                             black); > 0 fails the test
//   "first_nonfinite"         optional: (x, y) of the first such pixel
#pragma once

#include "core/lab_test.h"
#include "image_compare.h"

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace mc::grade {

struct ReferenceImageEntry {
    std::string test; ///< the test's id
    std::string name;
    std::vector<std::string> args;
    int spp = 0, referenceSpp = 0;
    std::optional<double> exposure;
    int block = 8;
};

/// The reference_images entries of one test (empty when it has none). Throws std::runtime_error
/// naming "<lab>/lab.json: test '<id>': reference_images[i].<key>" and the fix for a bad entry.
std::vector<ReferenceImageEntry> referenceImageEntries(const std::string& lab,
                                                       const TestSpec& test);

/// CheckCount for a test made of image comparisons: kImageStatisticalChecks per entry.
CheckCount imageChecks();

/// The probe's rendered image from its channel arrays, found with `lookup(name)` (nullptr when
/// absent). Throws std::runtime_error for garbage: a missing array, wrong sizes, a spp other
/// than `expectedSpp`. NaN and Inf values pass through, for the comparison to judge.
struct ProbeImage {
    ImageEstimate image;
    double nonFiniteSamples = 0.0;
    int firstNonFiniteX = -1, firstNonFiniteY = -1;
};
using ArrayLookup = std::function<const std::vector<double>*(const std::string& name)>;
ProbeImage probeImage(const ArrayLookup& lookup, int expectedSpp);

/// The one call of an image test's body: for each reference_images entry of ctx's test, run the
/// probe (entry args + spp= + seed=), read its image (garbage: ProbeFailure), load the reference
/// from suiteRoot()/autograder/references (missing, corrupt or stale: Status::Error naming the
/// file and the regeneration command), compare at ctx.alpha(), attach the student's picture, the
/// reference's and the z heat map, and fill result's summary, details and status (Passed only
/// when every image passes).
void gradeImages(TestContext& ctx, TestResult& result);

} // namespace mc::grade
