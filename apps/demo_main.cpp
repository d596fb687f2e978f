// mclab-demo: renders the scenes of scenes/ into OUT/scenes/ and writes OUT/index.html, showing
// them after the sections the lab drivers left in OUT/<lab>/section.json (in lab order), and
// OUT/lecture.html, the lecture's slides (lecture_page.h). Every lab of labs/ (--labs) is on
// the page: one that left no section is listed as not shown.
//
//   mclab-demo [--out DIR] [--scenes DIR] [--labs DIR] [--spp N] [--threads N]

#include "html_page.h"
#include "lecture_page.h"
#include "mc/render.h"
#include "mc/scene_file.h"
#include "scene_preview.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Options {
    std::string outDir = "out";
    std::string scenesDir = MCLAB_SOURCE_DIR "/scenes";
    std::string labsDir = MCLAB_SOURCE_DIR "/labs"; // every lab here gets a section
    int spp = 0;                                    // 0: the scene file's own
    int threads = 0;
};

[[noreturn]] void usage(const std::string& problem) {
    std::fprintf(stderr,
                 "mclab-demo: %s\nusage: mclab-demo [--out DIR] [--scenes DIR] [--labs DIR] [--spp "
                 "N] [--threads N]\n",
                 problem.c_str());
    std::exit(2);
}

int positiveInt(const std::string& flag, const char* text) {
    char* end = nullptr;
    long v = std::strtol(text, &end, 10);
    if (*text == '\0' || *end != '\0' || v < 1 || v > 1000000)
        usage(flag + " needs a whole number from 1 to 1000000, got '" + text + "'");
    return int(v);
}

Options parseArgs(int argc, char** argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        auto value = [&]() -> const char* {
            if (i + 1 >= argc) usage(a + " needs a value");
            return argv[++i];
        };
        if (a == "--out")
            o.outDir = value();
        else if (a == "--scenes")
            o.scenesDir = value();
        else if (a == "--labs")
            o.labsDir = value();
        else if (a == "--spp")
            o.spp = positiveInt(a, value());
        else if (a == "--threads")
            o.threads = positiveInt(a, value());
        else
            usage("unknown option '" + a + "'");
    }
    return o;
}

/// The folders of the page's sections, sorted: those of outDir that hold a section.json (the
/// labs' and the benchmarks'), and every lab folder of labsDir (NN_name), written or not.
std::vector<std::string> sectionFolders(const std::string& outDir, const std::string& labsDir) {
    std::set<std::string> folders;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(outDir, ec))
        if (entry.is_directory() && fs::exists(entry.path() / "section.json"))
            folders.insert(entry.path().filename().string());
    for (const auto& entry : fs::directory_iterator(labsDir, ec)) {
        const std::string name = entry.path().filename().string();
        if (entry.is_directory() && name.size() > 3 && std::isdigit((unsigned char)name[0]) &&
            std::isdigit((unsigned char)name[1]) && name[2] == '_')
            folders.insert(name);
    }
    return {folders.begin(), folders.end()};
}

/// The section of a lab that left none: "01_integrate" is "Lab 1 (01_integrate): not shown".
mc::DemoSection notShown(const std::string& lab) {
    const std::string number = std::to_string(std::atoi(lab.c_str()));
    return {"Lab " + number + " (" + lab + "): not shown",
            "Its program did not build, or stopped before it wrote anything for this page: the "
            "output of ./mclab demo says why. A compile error in labs/" +
                lab + "/ is reported by ./mclab grade --lab " + number + " too.",
            {},
            {}};
}

std::vector<fs::path> sceneFiles(const std::string& dir) {
    std::vector<fs::path> files;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec))
        if (entry.is_regular_file() && entry.path().extension() == ".json")
            files.push_back(entry.path());
    if (ec) {
        std::fprintf(stderr, "mclab-demo: %s: cannot list scenes: %s\n", dir.c_str(),
                     ec.message().c_str());
        std::exit(1);
    }
    std::sort(files.begin(), files.end());
    return files;
}

} // namespace

int main(int argc, char** argv) {
    const Options options = parseArgs(argc, argv);
    std::error_code ec;
    fs::create_directories(options.outDir, ec);
    if (ec) {
        std::fprintf(stderr, "mclab-demo: %s: cannot create the output folder: %s\n",
                     options.outDir.c_str(), ec.message().c_str());
        return 1;
    }

    const fs::path sceneOut = fs::path(options.outDir) / "scenes";
    fs::create_directories(sceneOut, ec);
    mc::DemoSection previews{"The shared ray tracer",
                             "Each scene of scenes/ rendered with the preview shading: every light "
                             "approximated by a point at its centre, so shadows are hard. The labs "
                             "replace it with Monte Carlo estimates of the light over its area.",
                             {},
                             {}};
    int failures = 0;
    // Shared with the lab programs, which write their renders into OUT/render-cache too.
    mc::RenderCache cache((fs::path(options.outDir) / "render-cache").string());
    for (const fs::path& file : sceneFiles(options.scenesDir)) {
        mc::Scene scene;
        try {
            scene = mc::loadScene(file.string());
        } catch (const std::exception& e) {
            std::fprintf(stderr, "%s\n", e.what());
            ++failures;
            continue;
        }
        mc::RenderOptions ro = mc::RenderOptions::from(scene.render);
        if (options.spp) ro.samplesPerPixel = options.spp;
        if (options.threads) ro.threads = options.threads;

        const std::string stem = file.stem().string();
        const ScenePreview r = previewScene(cache, file.string(), scene, ro);
        std::fprintf(stderr, "%s %s (%dx%d, %d spp)\n", r.reused ? "reused" : "rendered",
                     file.filename().c_str(), scene.camera.width(), scene.camera.height(),
                     ro.samplesPerPixel);
        if (r.nonFiniteSamples)
            std::fprintf(
                stderr,
                "warning: %llu NaN/Inf samples, the first at pixel (%d, %d); counted as black\n",
                (unsigned long long)r.nonFiniteSamples, r.firstNonFinite.x, r.firstNonFinite.y);

        std::string error;
        const std::string png = stem + ".png";
        if (!mc::writePng((sceneOut / png).string(), r.image, scene.render.exposure, &error) ||
            !mc::writePfm((sceneOut / (stem + ".pfm")).string(), r.image, &error)) {
            std::fprintf(stderr, "mclab-demo: %s\n", error.c_str());
            ++failures;
            continue;
        }
        // The time in the summary is a measurement: say when an earlier run made it.
        const std::string summary =
            r.summary + (r.reused ? " (an earlier run's render, reused from the cache)" : "");
        std::fprintf(stderr, "  %s\n", summary.c_str());
        previews.figures.push_back({png, scene.name.empty() ? stem : scene.name,
                                    file.filename().string() + ", " +
                                        std::to_string(ro.samplesPerPixel) + " spp. " + summary});
    }
    std::fprintf(stderr, "%s\n", cache.summary().c_str());

    // The labs' sections, in lab order, then the tracer's previews. Every lab of labs/ is listed:
    // a lab whose program stopped at a function not written yet left a section saying so, and a
    // lab that left none (it did not build, or its program failed) is listed as not shown.
    std::vector<mc::PageSection> sections;
    for (const std::string& folder : sectionFolders(options.outDir, options.labsDir)) {
        const fs::path dir = fs::path(options.outDir) / folder;
        mc::PageSection ps{folder, {}};
        if (!fs::exists(dir / "section.json")) {
            ps.section = notShown(folder);
        } else if (std::string error; !mc::readDemoSection(dir.string(), ps.section, &error)) {
            std::fprintf(stderr, "mclab-demo: %s\n", error.c_str());
            ++failures;
            continue;
        }
        sections.push_back(ps);
    }
    sections.push_back({"scenes", previews});

    const std::string page = (fs::path(options.outDir) / "index.html").string();
    const std::string lecture = (fs::path(options.outDir) / "lecture.html").string();
    std::string error;
    if (!mc::writeLecturePage(lecture, MCLAB_SOURCE_DIR "/apps/lecture/slides.json",
                              MCLAB_SOURCE_DIR "/apps/lecture", sections, &error) ||
        !mc::writeHtmlPage(page, "mclab: Monte Carlo rendering labs", sections, &error,
                           {{"lecture.html", "The lecture, as slides for a projector"}})) {
        std::fprintf(stderr, "mclab-demo: %s\n", error.c_str());
        return 1;
    }
    std::printf("%s\n%s\n", page.c_str(), lecture.c_str());
    return failures ? 1 : 0;
}
