#include "driver.h"

#include "mc/integrand.h"
#include "mc/text_file.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <stdexcept>

namespace lab {

DriverOptions parseDriverOptions(int argc, char** argv, const std::string& program,
                                 const std::string& defaultOut) {
    DriverOptions o;
    o.outDir = defaultOut;
    auto usage = [&](const std::string& problem) {
        std::fprintf(stderr, "%s: %s\nusage: %s [--out DIR] [--seed S] [--quick] [--scenes DIR]\n",
                     program.c_str(), problem.c_str(), program.c_str());
        std::exit(2);
    };
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        if (a == "--quick") {
            o.quick = true;
        } else if (a == "--out" || a == "--seed" || a == "--scenes") {
            if (i + 1 >= argc) usage(a + " needs a value");
            std::string v = argv[++i];
            if (a == "--out") {
                o.outDir = v;
            } else if (a == "--scenes") {
                o.scenesDir = v;
            } else {
                char* end = nullptr;
                o.seed = std::strtoull(v.c_str(), &end, 10);
                if (v.empty() || *end != '\0')
                    usage("--seed needs a whole number, got '" + v + "'");
            }
        } else if (a == "-h" || a == "--help") {
            usage("options");
        } else {
            usage("unknown option '" + a + "'");
        }
    }
    return o;
}

int runDriver(const DriverOptions& options, const std::string& studentFile,
              const std::function<void(const DriverOptions&)>& body) {
    std::error_code ec;
    std::filesystem::create_directories(options.outDir, ec);
    if (ec) {
        std::fprintf(stderr, "%s: cannot create the output folder: %s\n", options.outDir.c_str(),
                     ec.message().c_str());
        return 1;
    }
    DriverOptions withCache = options;
    withCache.cache = std::make_shared<mc::RenderCache>(mc::renderCacheBeside(options.outDir));
    try {
        body(withCache);
        // A reused render's times are measurements of an earlier run: the tables say which.
        std::printf("%s%s\n", withCache.cache->summary().c_str(),
                    withCache.cache->reused() ? " (their times are an earlier run's: the tables' "
                                                "column \"measured\" says which)"
                                              : "");
    } catch (const mc::NotImplemented& e) {
        std::fprintf(stderr, "%s: write it in %s (its contract is in the header beside it).\n",
                     e.what(), studentFile.c_str());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 1;
    }
    return 0;
}

std::string sceneFile(const DriverOptions& options, const std::string& defaultDir,
                      const std::string& stem) {
    return (options.scenesDir.empty() ? defaultDir : options.scenesDir) + "/" + stem + ".json";
}

double rmseOverRuns(const std::function<double(int, mc::Rng&)>& estimate, int n, int runs,
                    std::uint64_t seed) {
    double sum = 0.0;
    for (int r = 0; r < runs; ++r) {
        mc::Rng rng(seed + 1000003ULL * std::uint64_t(r), std::uint64_t(n));
        double error = estimate(n, rng) - mc::kLectureIntegral;
        sum += error * error;
    }
    return std::sqrt(sum / runs);
}

namespace {

// Lab N's student file ("labs/0N_name/file.cpp"), from MCLAB_STUDENT_FILES; "" when unknown.
std::string studentFileOf(int lab) {
    char key[8];
    std::snprintf(key, sizeof key, "%02d=", lab);
    const std::string all = MCLAB_STUDENT_FILES;
    const std::size_t at = all.find(key);
    if (at == std::string::npos) return "";
    const std::size_t start = at + 3, end = all.find(',', start);
    return all.substr(start, end == std::string::npos ? std::string::npos : end - start);
}

} // namespace

void runNamingMissing(const DriverOptions& options, int lab, const std::string& shows,
                      const std::function<void(const DriverOptions&)>& body) {
    try {
        body(options);
    } catch (const mc::NotImplemented& e) {
        const std::string& f = e.function(); // "labN::name"
        const std::string name = f.substr(f.rfind(':') + 1);
        const int owner = f.rfind("lab", 0) == 0 ? std::atoi(f.c_str() + 3) : lab;
        const std::string heading = "Lab " + std::to_string(lab) + ": ";
        const std::string then = ", then run ./mclab demo again to see " + shows + " here.";
        if (owner == lab || owner <= 0) {
            writeSection(options.outDir,
                         {heading + name + " not written yet",
                          std::string(e.what()) + ": write it in " + studentFileOf(lab) + then,
                          {},
                          {}});
            throw;
        }
        const std::string message = std::string(e.what()) + ": lab " + std::to_string(lab) +
                                    " uses it; write it in " + studentFileOf(owner) + " first";
        std::fprintf(stderr, "%s.\n", message.c_str());
        writeSection(options.outDir,
                     {heading + "lab " + std::to_string(owner) + "'s " + name + " not written yet",
                      message + then,
                      {},
                      {}});
        std::exit(1);
    }
}

void writeImage(const DriverOptions& options, const mc::Image& image, const std::string& name,
                double exposure) {
    std::string error;
    const std::string base = options.outDir + "/" + name;
    if (!mc::writePng(base + ".png", image, exposure, &error) ||
        !mc::writePfm(base + ".pfm", image, &error))
        throw std::runtime_error(error);
}

void writeOutputFile(const std::string& dir, const std::string& name, const std::string& contents) {
    std::string error;
    if (!mc::writeTextFileAtomically(dir + "/" + name, contents, &error)) {
        std::fprintf(stderr, "%s\n", error.c_str());
        std::exit(1);
    }
    std::printf("wrote %s/%s\n", dir.c_str(), name.c_str());
}

void writeSection(const std::string& dir, const mc::DemoSection& section) {
    std::string error;
    if (!mc::writeDemoSection(dir, section, &error)) {
        std::fprintf(stderr, "%s\n", error.c_str());
        std::exit(1);
    }
}

} // namespace lab
