#include "reference_generation.h"

#include "core/grading.h"
#include "core/lab_spec.h"
#include "core/probe_build.h"
#include "image_test.h"
#include "mc/rng.h"
#include "reference_store.h"
#include "runner/child_process.h"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>

namespace mc::grade {

namespace fs = std::filesystem;

namespace {

std::uint64_t imageSeed(std::uint64_t seed, const std::string& lab, const std::string& name) {
    std::uint64_t h = 1469598103934665603ULL; // FNV-1a over the names
    for (char c : lab + "/" + name)
        h = (h ^ std::uint8_t(c)) * 1099511628211ULL;
    return mc::mixBits(seed ^ mc::mixBits(h)) >> 1; // < 2^63: JSON readers keep it exact
}

} // namespace

std::uintmax_t directoryBytes(const std::string& dir) {
    std::uintmax_t total = 0;
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(dir, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
        if (it->is_regular_file(ec)) total += it->file_size(ec);
    return total;
}

ReferenceGenerationResult generateReferences(const ReferenceGenerationOptions& o) {
    auto log = [&](const std::string& line) {
        if (o.log) o.log(line);
    };
    const std::string store = o.store.empty() ? referenceStoreDir(o.root) : o.store;
    std::vector<std::string> labs = o.labs.empty() ? availableLabs(o.root) : o.labs;
    ReferenceGenerationResult result;
    for (const std::string& lab : labs) {
        const LabSpec spec =
            loadLabSpec((fs::path(o.root) / "autograder" / "labs" / lab / "lab.json").string());
        std::vector<ReferenceImageEntry> entries;
        for (const TestSpec& t : spec.tests)
            for (const ReferenceImageEntry& e : referenceImageEntries(lab, t)) {
                for (const ReferenceImageEntry& seen : entries)
                    if (seen.name == e.name)
                        throw std::runtime_error(lab + "/lab.json: the reference image '" + e.name +
                                                 "' is named by tests '" + seen.test + "' and '" +
                                                 e.test + "'; rename one");
                if (o.names.empty() ||
                    std::find(o.names.begin(), o.names.end(), e.name) != o.names.end())
                    entries.push_back(e);
            }
        if (entries.empty()) {
            if (!o.labs.empty()) log(lab + ": no reference images to make");
            continue;
        }

        std::string probe = o.probe;
        std::string producedBy = "mclab-references with the probe " + o.probe;
        if (probe.empty()) {
            const std::string solutions = (fs::path(o.root) / "solutions").string();
            log(lab + ": building the reference probe from " + solutions + "/" + lab + " ...");
            const std::string work =
                (fs::path(o.workDir.empty() ? fs::temp_directory_path().string() : o.workDir) /
                 ("mclab-references-" + lab))
                    .string();
            const ProbeBuild build = buildProbe(spec, solutions, work);
            if (!build.ok)
                throw std::runtime_error(lab + ": the reference solution does not build:\n" +
                                         build.log);
            probe = build.binary;
            producedBy = "mclab-references from solutions/" + lab;
        }

        for (const ReferenceImageEntry& e : entries) {
            const std::uint64_t seed = imageSeed(o.seed, lab, e.name);
            std::vector<std::string> argv{probe};
            argv.insert(argv.end(), e.args.begin(), e.args.end());
            argv.push_back("spp=" + std::to_string(e.referenceSpp));
            argv.push_back("seed=" + std::to_string(seed));
            log(lab + "/" + e.name + ": rendering at " + std::to_string(e.referenceSpp) +
                " spp ...");
            ChildLimits limits;
            limits.wallSeconds = o.seconds;
            limits.memoryBytes = std::size_t(spec.memoryMiB * 1024.0 * 1024.0);
            const ChildResult run = runChild(argv, limits);
            const std::string where = lab + "/" + e.name + ": ";
            if (run.outcome != ChildResult::Outcome::Completed)
                throw std::runtime_error(where + "the reference probe " + run.explanation());
            ProbeImage got;
            try {
                got = probeImage(
                    [&](const std::string& name) -> const std::vector<double>* {
                        auto it = run.data.values.find(name);
                        return it == run.data.values.end() ? nullptr : &it->second;
                    },
                    e.referenceSpp);
            } catch (const std::runtime_error& err) {
                throw std::runtime_error(where +
                                         "the reference probe handed over garbage: " + err.what());
            }
            if (got.nonFiniteSamples > 0)
                throw std::runtime_error(where + "the reference solution made " +
                                         std::to_string(got.nonFiniteSamples) +
                                         " NaN or Inf samples, the first in pixel (" +
                                         std::to_string(got.firstNonFiniteX) + ", " +
                                         std::to_string(got.firstNonFiniteY) + ")");
            const ImageEstimate& im = got.image;
            for (std::size_t j = 0; j < im.mean.size(); ++j)
                if (!std::isfinite(im.mean[j]) || !std::isfinite(im.variance[j]) ||
                    im.variance[j] < 0.0)
                    throw std::runtime_error(
                        where +
                        "the reference image has a NaN, Inf or negative variance at pixel (" +
                        std::to_string(j / 3 % std::size_t(im.width)) + ", " +
                        std::to_string(j / 3 / std::size_t(im.width)) + ")");
            ReferenceImage ref;
            ref.lab = lab;
            ref.name = e.name;
            ref.image = got.image;
            ref.seed = seed;
            ref.args = e.args;
            ref.producedBy = producedBy;
            ref.created = isoTimeNow();
            writeReference(store, ref);
            result.written.push_back(lab + "/" + e.name);
            log(lab + "/" + e.name + ": wrote " + referenceBasePath(store, lab, e.name) +
                ".{mean.pfm,variance.pfm,json}");
        }
    }
    result.storeBytes = directoryBytes(store);
    return result;
}

} // namespace mc::grade
