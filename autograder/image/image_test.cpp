#include "image_test.h"

#include "core/probe_build.h"
#include "image_figures.h"
#include "mc/rng.h"
#include "reference_store.h"
#include "stats/stats.h"

#include <cmath>
#include <regex>
#include <set>

namespace mc::grade {

using nlohmann::json;

namespace {

[[noreturn]] void badEntry(const std::string& lab, const TestSpec& test, std::size_t k,
                           const std::string& key, const std::string& problem) {
    throw std::runtime_error(lab + "/lab.json: test '" + test.id + "': reference_images[" +
                             std::to_string(k) + "]" + (key.empty() ? "" : "." + key) + ": " +
                             problem);
}

int wholeNumber(const json& e, const std::string& key, const std::string& lab, const TestSpec& test,
                std::size_t k, int minimum) {
    if (!e.contains(key)) badEntry(lab, test, k, key, "missing; add it");
    const json& v = e[key];
    if (!v.is_number_integer() || v.get<long long>() < minimum || v.get<long long>() > (1 << 30))
        badEntry(lab, test, k, key,
                 "expected a whole number ≥ " + std::to_string(minimum) + ", got " + v.dump());
    return v.get<int>();
}

// A whole number of at least `minimum` among the probe's arrays, or garbage.
int countValue(const ArrayLookup& lookup, const std::string& name, int minimum) {
    const std::vector<double>* v = lookup(name);
    if (!v) throw std::runtime_error("the probe handed over no '" + name + "'");
    if (v->size() != 1)
        throw std::runtime_error("'" + name + "' should be 1 value, got " +
                                 std::to_string(v->size()));
    const double x = v->front();
    if (!(x >= minimum && x <= double(1 << 30)) || x != std::floor(x))
        throw std::runtime_error("'" + name + "' = " + num(x) + " is not a whole number ≥ " +
                                 std::to_string(minimum));
    return int(x);
}

} // namespace

std::vector<ReferenceImageEntry> referenceImageEntries(const std::string& lab,
                                                       const TestSpec& test) {
    std::vector<ReferenceImageEntry> entries;
    auto it = test.params.find("reference_images");
    if (it == test.params.end()) return entries;
    if (!it->is_array() || it->empty())
        throw std::runtime_error(lab + "/lab.json: test '" + test.id +
                                 "': params.reference_images: expected a non-empty array of "
                                 "{\"name\", \"args\", \"spp\", \"reference_spp\"} objects");
    static const std::regex namePattern("[A-Za-z0-9_-]+");
    static const std::set<std::string> keys{"name",          "args",     "spp",
                                            "reference_spp", "exposure", "block"};
    std::set<std::string> names;
    for (std::size_t k = 0; k < it->size(); ++k) {
        const json& e = (*it)[k];
        if (!e.is_object()) badEntry(lab, test, k, "", "expected an object");
        for (auto kv = e.begin(); kv != e.end(); ++kv)
            if (!keys.count(kv.key()))
                badEntry(lab, test, k, kv.key(),
                         "unknown key; expected name, args, spp, reference_spp, exposure, block");
        ReferenceImageEntry r;
        r.test = test.id;
        if (!e.contains("name") || !e["name"].is_string() ||
            !std::regex_match(e["name"].get<std::string>(), namePattern))
            badEntry(lab, test, k, "name", "expected a name of letters, digits, '_' and '-'");
        r.name = e["name"].get<std::string>();
        if (!names.insert(r.name).second) badEntry(lab, test, k, "name", "used twice");
        if (!e.contains("args") || !e["args"].is_array())
            badEntry(lab, test, k, "args", "expected an array of strings (the probe's arguments)");
        for (const json& a : e["args"]) {
            if (!a.is_string()) badEntry(lab, test, k, "args", "expected strings only");
            const std::string s = a.get<std::string>();
            if (s.rfind("spp=", 0) == 0 || s.rfind("seed=", 0) == 0)
                badEntry(lab, test, k, "args",
                         "'" + s + "' is added by the grader; use the spp key and drop seed=");
            r.args.push_back(s);
        }
        r.spp = wholeNumber(e, "spp", lab, test, k, 1);
        r.referenceSpp = wholeNumber(e, "reference_spp", lab, test, k, 16 * r.spp);
        if (e.contains("exposure")) {
            if (!e["exposure"].is_number() || !std::isfinite(e["exposure"].get<double>()) ||
                std::fabs(e["exposure"].get<double>()) > 40)
                badEntry(lab, test, k, "exposure", "expected a number of stops in [-40, 40]");
            r.exposure = e["exposure"].get<double>();
        }
        if (e.contains("block")) r.block = wholeNumber(e, "block", lab, test, k, 2);
        entries.push_back(r);
    }
    return entries;
}

CheckCount imageChecks() {
    return [](const TestSpec& t) {
        auto it = t.params.find("reference_images");
        return it != t.params.end() && it->is_array() ? kImageStatisticalChecks * int(it->size())
                                                      : 0;
    };
}

ProbeImage probeImage(const ArrayLookup& lookup, int expectedSpp) {
    ProbeImage p;
    ImageEstimate& im = p.image;
    im.width = countValue(lookup, "width", 1);
    im.height = countValue(lookup, "height", 1);
    if (im.width > kMaxImageDimension || im.height > kMaxImageDimension)
        throw std::runtime_error("the image is " + std::to_string(im.width) + "×" +
                                 std::to_string(im.height) + " pixels, larger than " +
                                 std::to_string(kMaxImageDimension));
    im.spp = countValue(lookup, "spp", 1);
    if (im.spp != expectedSpp)
        throw std::runtime_error("rendered at " + std::to_string(im.spp) +
                                 " samples per pixel, asked for " + std::to_string(expectedSpp));
    const std::size_t n = im.pixels() * 3;
    for (const char* name : {"mean", "variance"}) {
        const std::vector<double>* v = lookup(name);
        if (!v) throw std::runtime_error(std::string("the probe handed over no '") + name + "'");
        if (v->size() != n)
            throw std::runtime_error(std::string("'") + name + "' has " +
                                     std::to_string(v->size()) + " values; a " +
                                     std::to_string(im.width) + "×" + std::to_string(im.height) +
                                     " RGB image has " + std::to_string(n));
        (std::string(name) == "mean" ? im.mean : im.variance) = *v;
    }
    if (const std::vector<double>* v = lookup("nonfinite_samples"); v && v->size() == 1)
        p.nonFiniteSamples = std::isfinite(v->front()) ? v->front() : 1.0;
    if (const std::vector<double>* v = lookup("first_nonfinite"); v && v->size() == 2) {
        p.firstNonFiniteX = int(std::clamp((*v)[0], -1.0, double(kMaxImageDimension)));
        p.firstNonFiniteY = int(std::clamp((*v)[1], -1.0, double(kMaxImageDimension)));
    }
    return p;
}

void gradeImages(TestContext& ctx, TestResult& result) {
    const std::vector<ReferenceImageEntry> entries = referenceImageEntries(result.lab, ctx.spec());
    if (entries.empty())
        throw std::runtime_error(result.lab + "/lab.json: test '" + ctx.spec().id +
                                 "' has no params.reference_images");
    const std::string store = referenceStoreDir(suiteRoot());
    Verdicts verdicts;
    std::string firstFailure, figures;
    int passedImages = 0;
    for (std::size_t k = 0; k < entries.size(); ++k) {
        const ReferenceImageEntry& entry = entries[k];
        ReferenceImage ref;
        try {
            ref = loadReference(store, result.lab, entry.name);
            if (ref.args != entry.args || ref.image.spp != entry.referenceSpp)
                throw ReferenceError(referenceBasePath(store, result.lab, entry.name) +
                                     ".json: stale: made with other args or spp than lab.json "
                                     "asks for; regenerate it with `" +
                                     regenerateCommand(result.lab) + "`");
        } catch (const ReferenceError& e) {
            result.status = Status::Error;
            result.summary = std::string("grader error: ") + e.what();
            return;
        }

        std::vector<std::string> args = entry.args;
        args.push_back("spp=" + std::to_string(entry.spp));
        args.push_back("seed=" + std::to_string(mc::mixBits(ctx.seed() + k)));
        ctx.run(args);
        ProbeImage got;
        try {
            got = probeImage(
                [&](const std::string& name) -> const std::vector<double>* {
                    try {
                        return &ctx.values(name);
                    } catch (const ProbeFailure&) {
                        return nullptr;
                    }
                },
                entry.spp);
        } catch (const std::runtime_error& e) {
            throw ProbeFailure(Status::Error,
                               entry.name + ": the probe handed over garbage: " + e.what());
        }
        if (got.image.width != ref.image.width || got.image.height != ref.image.height)
            throw ProbeFailure(Status::Error, entry.name + ": the probe rendered " +
                                                  std::to_string(got.image.width) + "×" +
                                                  std::to_string(got.image.height) +
                                                  " pixels but the reference is " +
                                                  std::to_string(ref.image.width) + "×" +
                                                  std::to_string(ref.image.height) + " (garbage)");

        ImageCompareOptions options;
        options.blockSize = entry.block;
        ImageComparison c = compareImages(got.image, ref.image, ctx.alpha(), options);
        const std::string tag = entries.size() > 1 ? entry.name + ": " : "";
        if (got.nonFiniteSamples > 0) {
            c.passed = false;
            const std::string line = num(got.nonFiniteSamples) +
                                     " samples were NaN or Inf (rendered as black), the first in "
                                     "pixel (" +
                                     std::to_string(got.firstNonFiniteX) + ", " +
                                     std::to_string(got.firstNonFiniteY) + ")";
            verdicts.check(false, tag + line, result.details);
            c.summary = line;
        }
        for (const ImageCheck& check : c.checks)
            verdicts.check(check.pass, tag + check.text, result.details);
        result.details.push_back("      " + tag + "relMSE " + formatNumber(c.relMse) +
                                 " (mean (x-ref)^2/(ref^2+0.01), tev's convention; not judged), " +
                                 std::to_string(entry.spp) + " spp vs the reference's " +
                                 std::to_string(ref.image.spp));
        if (c.passed)
            ++passedImages;
        else if (firstFailure.empty())
            firstFailure = tag + c.summary;
        if (figures.empty()) figures = tag + c.summary;

        const double exposure = entry.exposure ? *entry.exposure : pictureExposure(ref.image);
        ctx.attachImage(result, entry.name + "_student", entry.name + ": your image",
                        meanPicture(got.image), exposure);
        ctx.attachImage(result, entry.name + "_reference", entry.name + ": reference",
                        meanPicture(ref.image), exposure);
        ctx.attachImage(result, entry.name + "_z", entry.name + ": z (blue below, red above)",
                        zHeatMap(c), 0.0);
    }
    result.status = verdicts.passed ? Status::Passed : Status::Failed;
    if (entries.size() == 1)
        result.summary = verdicts.passed ? figures : firstFailure;
    else
        result.summary = std::to_string(passedImages) + " of " + std::to_string(entries.size()) +
                         " images match the reference" +
                         (verdicts.passed ? "" : "; " + firstFailure);
}

} // namespace mc::grade
