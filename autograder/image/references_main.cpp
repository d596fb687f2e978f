// mclab-references: regenerate the reference images of the image tests from the reference
// solutions (see docs/image-grading.md).
#include "core/grading.h"
#include "core/probe_build.h"
#include "reference_generation.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace {

const char kUsage[] =
    "usage: mclab-references [--lab LAB ...] [--image NAME ...] [--root DIR] [--store DIR]\n"
    "                        [--probe BINARY] [--work DIR] [--seed N] [--seconds S]\n"
    "\n"
    "Renders every reference_images entry of autograder/labs/<lab>/lab.json with the probe built\n"
    "from solutions/<lab> at the entry's reference_spp and writes\n"
    "autograder/references/<lab>/<name>.{mean.pfm,variance.pfm,json}.\n"
    "  --lab LAB      only this lab (repeatable; default: every lab with reference images)\n"
    "  --image NAME   only this image (repeatable)\n"
    "  --root DIR     the mclab tree (default: the one this program was built from, or\n"
    "                 $MCLAB_ROOT)\n"
    "  --store DIR    write here instead of ROOT/autograder/references\n"
    "  --probe BIN    use this probe program instead of building solutions/<lab>\n"
    "  --work DIR     build the probes here (default: the temporary folder)\n"
    "  --seed N       base seed (default 1592614637); each image's seed is mixed from it\n"
    "  --seconds S    time limit of one render (default 3600)\n";

int usage(const std::string& problem) {
    std::fprintf(stderr, "mclab-references: %s\n\n%s", problem.c_str(), kUsage);
    return 2;
}

} // namespace

int main(int argc, char** argv) {
    mc::grade::ReferenceGenerationOptions o;
    try {
        for (int i = 1; i < argc; ++i) {
            const std::string a = argv[i];
            auto value = [&]() -> std::string {
                if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
                return argv[++i];
            };
            if (a == "--help" || a == "-h") {
                std::fputs(kUsage, stdout);
                return 0;
            } else if (a == "--lab")
                o.labs.push_back(value());
            else if (a == "--image")
                o.names.push_back(value());
            else if (a == "--root")
                o.root = value();
            else if (a == "--store")
                o.store = value();
            else if (a == "--probe")
                o.probe = value();
            else if (a == "--work")
                o.workDir = value();
            else if (a == "--seed")
                o.seed = std::stoull(value());
            else if (a == "--seconds")
                o.seconds = std::stod(value());
            else
                return usage("unknown option " + a);
        }
    } catch (const std::exception& e) {
        return usage(e.what());
    }
    if (!(o.seconds > 0.0)) return usage("--seconds must be positive");
    // The probe build finds the suite's headers through suiteRoot(), which reads MCLAB_ROOT.
    if (!o.root.empty())
        setenv("MCLAB_ROOT", o.root.c_str(), 1);
    else
        o.root = mc::grade::suiteRoot();
    for (const std::string& lab : o.labs)
        if (!std::filesystem::exists(std::filesystem::path(o.root) / "autograder" / "labs" / lab /
                                     "lab.json"))
            return usage("no lab " + lab + " (no " + o.root + "/autograder/labs/" + lab +
                         "/lab.json)");
    o.log = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
    try {
        const mc::grade::ReferenceGenerationResult r = mc::grade::generateReferences(o);
        std::printf("wrote %zu reference images; the store holds %.2f MB (budget %.0f MB)\n",
                    r.written.size(), double(r.storeBytes) / 1e6,
                    double(mc::grade::kReferenceBudgetBytes) / 1e6);
        if (r.storeBytes > mc::grade::kReferenceBudgetBytes) {
            std::fprintf(stderr,
                         "mclab-references: the store exceeds its %.0f MB budget: render the "
                         "references at a smaller resolution or drop some\n",
                         double(mc::grade::kReferenceBudgetBytes) / 1e6);
            return 1;
        }
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "mclab-references: %s\n", e.what());
        return 1;
    }
}
