// Regenerating the stored reference images (the `mclab-references` command).
//
// For each lab, every test's params.reference_images entry (image_test.h) is rendered by the
// probe built from the reference solution (solutions/<lab>, the way the grader builds a
// submission's probe) with "spp=<reference_spp>" and a fixed seed, and written to the store
// (reference_store.h).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace mc::grade {

/// All labs' references together may take at most this many bytes (the repository's budget).
inline constexpr std::uintmax_t kReferenceBudgetBytes = 20u * 1000u * 1000u;

struct ReferenceGenerationOptions {
    std::string root;  ///< the suite: ROOT/autograder/labs/<lab>/lab.json, ROOT/solutions
    std::string store; ///< where to write; "" for referenceStoreDir(root)
    std::vector<std::string> labs;  ///< lab folders; empty: every lab with reference images
    std::vector<std::string> names; ///< only these images; empty: all
    std::string probe;              ///< a probe binary to use instead of building solutions/<lab>
    std::string workDir;            ///< where probes are built
    std::uint64_t seed = 0x5EED5EEDULL; ///< each image's seed is mixed from this and its name
    double seconds = 3600.0;            ///< wall-clock limit of one reference render
    std::function<void(const std::string&)> log; ///< progress lines (may be empty)
};

struct ReferenceGenerationResult {
    std::vector<std::string> written; ///< "<lab>/<name>" of each image written
    std::uintmax_t storeBytes = 0;    ///< size of the whole store afterwards
};

/// Throws std::runtime_error naming the lab, the image and what went wrong (a bad lab.json entry,
/// a probe that did not build or failed, a non-finite reference pixel). Exceeding
/// kReferenceBudgetBytes is not an error here; the command reports it.
ReferenceGenerationResult generateReferences(const ReferenceGenerationOptions& options);

/// Total bytes of the regular files under `dir` (0 if it does not exist).
std::uintmax_t directoryBytes(const std::string& dir);

} // namespace mc::grade
