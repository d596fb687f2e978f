// The reference images of the image tests: per (lab, image name) a mean and a variance image
// rendered by the reference solution at a high sample count, and what produced them.
//
//   autograder/references/<lab>/<name>.mean.pfm      per-pixel mean (float RGB PFM)
//   autograder/references/<lab>/<name>.variance.pfm  per-pixel sample variance s² of one sample
//   autograder/references/<lab>/<name>.json          {"format": 1, "lab", "name", "width",
//                                                    "height", "spp", "seed", "args",
//                                                    "produced_by", "created"}
// `mclab-references` (reference_generation.h) writes them; the image tests read them.
#pragma once

#include "image_compare.h"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace mc::grade {

/// A missing, unreadable or inconsistent reference. what() names the file, the problem and the
/// command that regenerates it.
struct ReferenceError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct ReferenceImage {
    std::string lab, name;
    ImageEstimate image; ///< width, height, spp, mean and variance
    std::uint64_t seed = 0;
    std::vector<std::string> args; ///< the probe's arguments, without spp= and seed=
    std::string producedBy;        ///< e.g. "mclab-references from solutions/04_area_light"
    std::string created;           ///< ISO 8601, UTC
};

/// ROOT/autograder/references.
std::string referenceStoreDir(const std::string& root);
/// STORE/<lab>/<name> (append ".mean.pfm", ".variance.pfm", ".json").
std::string referenceBasePath(const std::string& store, const std::string& lab,
                              const std::string& name);

/// The command that regenerates the references of `lab`, for messages.
std::string regenerateCommand(const std::string& lab);

/// Read one reference. Throws ReferenceError for a missing file, bad JSON, a missing key, a PFM
/// that does not read, sizes that disagree, a negative or non-finite value.
ReferenceImage loadReference(const std::string& store, const std::string& lab,
                             const std::string& name);

/// Write one reference (three files, each atomically). Throws ReferenceError on failure.
/// Values are stored as 32-bit floats.
void writeReference(const std::string& store, const ReferenceImage& reference);

} // namespace mc::grade
