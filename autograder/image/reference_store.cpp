#include "reference_store.h"

#include "mc/image.h"
#include "mc/text_file.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace mc::grade {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

[[noreturn]] void fail(const std::string& file, const std::string& problem,
                       const std::string& lab) {
    throw ReferenceError(file + ": " + problem + "; regenerate it with `" + regenerateCommand(lab) +
                         "`");
}

void readPfmInto(const std::string& file, const std::string& lab, std::vector<double>& out,
                 int& width, int& height, bool variance) {
    mc::Image image;
    std::string error;
    if (!mc::readPfm(file, image, &error)) fail(file, error, lab);
    width = image.width();
    height = image.height();
    out.assign(image.data().begin(), image.data().end());
    for (std::size_t j = 0; j < out.size(); ++j)
        if (!std::isfinite(out[j]) || (variance && out[j] < 0.0)) {
            const std::size_t p = j / 3;
            fail(file,
                 "pixel (" + std::to_string(p % std::size_t(width)) + ", " +
                     std::to_string(p / std::size_t(width)) + ") holds " + std::to_string(out[j]) +
                     ", not a finite" + (variance ? " non-negative variance" : " value"),
                 lab);
        }
}

mc::Image toImage(const std::vector<double>& values, int width, int height) {
    mc::Image image(width, height);
    for (std::size_t j = 0; j < values.size() && j < image.data().size(); ++j)
        image.data()[j] = float(values[j]);
    return image;
}

} // namespace

std::string referenceStoreDir(const std::string& root) {
    return (fs::path(root) / "autograder" / "references").string();
}

std::string referenceBasePath(const std::string& store, const std::string& lab,
                              const std::string& name) {
    return (fs::path(store) / lab / name).string();
}

std::string regenerateCommand(const std::string& lab) {
    return "mclab-references --lab " + lab;
}

ReferenceImage loadReference(const std::string& store, const std::string& lab,
                             const std::string& name) {
    const std::string base = referenceBasePath(store, lab, name);
    const std::string metaFile = base + ".json";
    ReferenceImage ref;
    std::ifstream in(metaFile);
    if (!in) fail(metaFile, "the reference image '" + name + "' of " + lab + " is missing", lab);
    std::stringstream text;
    text << in.rdbuf();
    json meta;
    try {
        meta = json::parse(text.str());
        ref.lab = meta.at("lab").get<std::string>();
        ref.name = meta.at("name").get<std::string>();
        ref.image.width = meta.at("width").get<int>();
        ref.image.height = meta.at("height").get<int>();
        ref.image.spp = meta.at("spp").get<int>();
        ref.seed = meta.at("seed").get<std::uint64_t>();
        ref.args = meta.at("args").get<std::vector<std::string>>();
        ref.producedBy = meta.value("produced_by", "");
        ref.created = meta.value("created", "");
    } catch (const json::exception& e) {
        fail(metaFile, std::string("corrupt metadata (") + e.what() + ")", lab);
    }
    if (ref.lab != lab || ref.name != name)
        fail(metaFile, "describes " + ref.lab + "/" + ref.name + ", not " + lab + "/" + name, lab);
    if (ref.image.spp < 1) fail(metaFile, "spp must be ≥ 1", lab);

    int w = 0, h = 0, vw = 0, vh = 0;
    readPfmInto(base + ".mean.pfm", lab, ref.image.mean, w, h, false);
    readPfmInto(base + ".variance.pfm", lab, ref.image.variance, vw, vh, true);
    if (w != ref.image.width || h != ref.image.height || vw != w || vh != h)
        fail(base + ".*",
             "the metadata says " + std::to_string(ref.image.width) + "×" +
                 std::to_string(ref.image.height) + " but the mean is " + std::to_string(w) + "×" +
                 std::to_string(h) + " and the variance " + std::to_string(vw) + "×" +
                 std::to_string(vh),
             lab);
    return ref;
}

void writeReference(const std::string& store, const ReferenceImage& ref) {
    const std::string base = referenceBasePath(store, ref.lab, ref.name);
    std::error_code ec;
    fs::create_directories(fs::path(base).parent_path(), ec);
    const ImageEstimate& im = ref.image;
    const std::size_t n = im.pixels() * 3;
    if (im.width < 1 || im.height < 1 || im.mean.size() != n || im.variance.size() != n)
        throw ReferenceError(base + ": cannot store a malformed image (" +
                             std::to_string(im.width) + "×" + std::to_string(im.height) + ")");
    std::string error;
    if (!mc::writePfm(base + ".mean.pfm", toImage(im.mean, im.width, im.height), &error) ||
        !mc::writePfm(base + ".variance.pfm", toImage(im.variance, im.width, im.height), &error))
        throw ReferenceError(error);
    json meta = {{"format", 1},           {"lab", ref.lab},      {"name", ref.name},
                 {"width", im.width},     {"height", im.height}, {"spp", im.spp},
                 {"seed", ref.seed},      {"args", ref.args},    {"produced_by", ref.producedBy},
                 {"created", ref.created}};
    if (!mc::writeTextFileAtomically(base + ".json", meta.dump(2) + "\n", &error))
        throw ReferenceError(error);
}

} // namespace mc::grade
