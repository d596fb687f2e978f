#include "mc/lab_reference.h"

#include "mc/cpu_time.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>

namespace mc {

Integrator withIndependentSamples(const Integrator& integrator) {
    return [integrator](const Ray& ray, Tracer& tracer, Rng& rng) {
        const std::uint64_t seed = (std::uint64_t(rng.nextUInt32()) << 32) | rng.nextUInt32();
        Rng own(seed, 0x2545f4914f6cdd1dULL);
        return integrator(ray, tracer, own);
    };
}

CourseReferenceCommand takeCourseReferenceCommand(int& argc, char** argv) {
    CourseReferenceCommand command;
    int out = 1;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const bool write = a == "--write-course-references";
        if (!write && a != "--check-course-references") {
            argv[out++] = argv[i];
            continue;
        }
        if (i + 1 >= argc) {
            std::fprintf(stderr, "%s: %s needs the folder of the mclab tree (ROOT)\n", argv[0],
                         a.c_str());
            std::exit(2);
        }
        if (command.kind != CourseReferenceCommand::Kind::None) {
            std::fprintf(stderr,
                         "%s: give one of --write-course-references and "
                         "--check-course-references, once\n",
                         argv[0]);
            std::exit(2);
        }
        command.kind =
            write ? CourseReferenceCommand::Kind::Write : CourseReferenceCommand::Kind::Check;
        command.root = argv[++i];
    }
    argc = out;
    argv[argc] = nullptr;
    return command;
}

int runCourseReferenceCommand(const CourseReferenceCommand& command,
                              const std::vector<CourseReferenceTask>& tasks,
                              const std::string& scratchDir) {
    int failed = 0;
    for (const CourseReferenceTask& t : tasks) {
        const std::string path =
            courseReferencePath(command.root, t.lab, t.scene, t.width, t.height, t.seed);
        const std::string scenePath = command.root + "/scenes/" + t.scene + ".json";
        std::ifstream in(scenePath, std::ios::binary);
        if (!in) {
            std::fprintf(stderr, "error: %s: cannot read it\n", scenePath.c_str());
            ++failed;
            continue;
        }
        CourseReference fresh;
        fresh.sceneHash = sceneTextHash(
            std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()));
        fresh.spp = t.spp;
        fresh.seed = t.seed;
        fresh.producedBy = t.producedBy;
        const double start = processCpuSeconds();
        fresh.image = t.render();
        const double cpu = processCpuSeconds() - start;
        std::string error;
        if (command.kind == CourseReferenceCommand::Kind::Write) {
            if (!writeCourseReference(path, fresh, &error)) {
                std::fprintf(stderr, "error: %s\n", error.c_str());
                ++failed;
                continue;
            }
            std::printf("  wrote %s (%d samples, %.1f cpu s)\n", path.c_str(), t.spp, cpu);
            std::fflush(stdout);
            continue;
        }
        // Check: the fresh render goes through the same encoding as the stored one, so that the
        // comparison sees only a difference of renders, not the 16-bit quantisation.
        CourseReference stored, back;
        const std::string scratch = scratchDir + "/fresh_" + t.scene + "_" +
                                    std::to_string(t.width) + "x" + std::to_string(t.height) +
                                    ".mcref";
        if (!readCourseReference(path, stored, &error) ||
            !writeCourseReference(scratch, fresh, &error) ||
            !readCourseReference(scratch, back, &error)) {
            std::fprintf(stderr, "error: %s\n", error.c_str());
            ++failed;
            continue;
        }
        if (stored.image.width() != t.width || stored.image.height() != t.height ||
            stored.spp != t.spp || stored.seed != t.seed || stored.sceneHash != fresh.sceneHash) {
            std::fprintf(stderr,
                         "error: %s: stale: stored at %dx%d, %d samples, seed %llu, scene hash "
                         "%016llx; the program now renders %dx%d, %d samples, seed %llu, hash "
                         "%016llx\n",
                         path.c_str(), stored.image.width(), stored.image.height(), stored.spp,
                         (unsigned long long)stored.seed, (unsigned long long)stored.sceneHash,
                         t.width, t.height, t.spp, (unsigned long long)t.seed,
                         (unsigned long long)fresh.sceneHash);
            ++failed;
            continue;
        }
        const double e = relativeMse(back.image, stored.image);
        const bool pass = std::isfinite(e) && e <= kCourseReferenceTolerance;
        std::printf("  %s %s: relMSE %.3e against the stored reference (tolerance %.0e), %.1f "
                    "cpu s\n",
                    pass ? "ok  " : "FAIL", path.c_str(), e, kCourseReferenceTolerance, cpu);
        std::fflush(stdout);
        if (!pass) {
            std::fprintf(stderr,
                         "error: %s is not what the solution renders now (relMSE %.3e > %.0e); "
                         "regenerate it (docs/release.md, \"Course references\")\n",
                         path.c_str(), e, kCourseReferenceTolerance);
            ++failed;
        }
    }
    return failed;
}

LabReference courseOrOwnReference(const std::string& root, const std::string& lab,
                                  const std::string& stem, const Scene& scene, std::uint64_t seed,
                                  const std::string& indent, const std::string& sampleWord,
                                  int ownSamples,
                                  const std::function<Image(double* cpuSeconds)>& ownRender) {
    LabReference ref;
    std::string why;
    if (auto course = findCourseReference(root, lab, stem, scene.camera.width(),
                                          scene.camera.height(), seed, &why)) {
        ref.image = std::move(course->image);
        ref.course = true;
        ref.samples = course->spp;
        std::printf("%s%s: %s (the solution's %d %ssamples)\n", indent.c_str(), stem.c_str(),
                    kCourseReferenceLabel, ref.samples, sampleWord.c_str());
        return ref;
    }
    double cpu = 0.0;
    ref.image = ownRender(&cpu);
    ref.samples = ownSamples;
    std::printf("%s%s: %s\n%s  (%s); %d of your %ssamples: %.2f cpu s\n", indent.c_str(),
                stem.c_str(), kOwnReferenceLabel, indent.c_str(), why.c_str(), ownSamples,
                sampleWord.c_str(), cpu);
    return ref;
}

} // namespace mc
