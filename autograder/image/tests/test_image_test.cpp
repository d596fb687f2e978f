#include "core/lab_spec.h"
#include "image/image_test.h"
#include "image/reference_generation.h"
#include "image/reference_store.h"
#include "mclab_catch.h"
#include "stats/stats.h"
#include "temp_dir.h"

#include <cstdlib>
#include <map>

using namespace mc::grade;
using namespace mc::grade::test;
using nlohmann::json;

namespace {

const std::string kLab = "99_image_test";

TestSpec testWith(const json& entries) {
    TestSpec t;
    t.id = "render_matches";
    t.params = json::object();
    t.params["reference_images"] = entries;
    return t;
}

json goodEntry() {
    return {{"name", "quad_light"},
            {"args", {"render", "scene=0"}},
            {"spp", 128},
            {"reference_spp", 8192}};
}

// Sets an environment variable for one scope.
struct ScopedEnv {
    std::string name;
    ScopedEnv(const std::string& n, const std::string& value) : name(n) {
        setenv(n.c_str(), value.c_str(), 1);
    }
    ~ScopedEnv() { unsetenv(name.c_str()); }
};

// The test lab's references, made once with the stand-in probe into ROOT/autograder/references.
const TempDir& referenceRoot() {
    static TempDir root("root");
    static bool made = false;
    if (!made) {
        ReferenceGenerationOptions o;
        o.root = MCGRADE_TEST_IMAGE_ROOT;
        o.store = referenceStoreDir(root.str());
        o.probe = MCGRADE_TEST_IMAGE_PROBE;
        const ReferenceGenerationResult r = generateReferences(o);
        REQUIRE(r.written ==
                std::vector<std::string>{kLab + "/analytic", kLab + "/analytic_small"});
        made = true;
    }
    return root;
}

} // namespace

TEST_CASE("reference_images entries are read and checked", "[image][entries]") {
    json e = goodEntry();
    e["exposure"] = -1.5;
    e["block"] = 6;
    const auto entries = referenceImageEntries(kLab, testWith(json::array({e})));
    REQUIRE(entries.size() == 1);
    CHECK(entries[0].name == "quad_light");
    CHECK(entries[0].args == std::vector<std::string>{"render", "scene=0"});
    CHECK(entries[0].spp == 128);
    CHECK(entries[0].referenceSpp == 8192);
    CHECK(*entries[0].exposure == -1.5);
    CHECK(entries[0].block == 6);
    CHECK(imageChecks()(testWith(json::array({e, e}))) == 2 * kImageStatisticalChecks);
    CHECK(referenceImageEntries(kLab, TestSpec{}).empty());

    auto rejects = [](json entry, const char* words) {
        CHECK_THROWS_WITH(referenceImageEntries(kLab, testWith(json::array({entry}))),
                          Catch::Contains("99_image_test/lab.json: test 'render_matches'") &&
                              Catch::Contains(words));
    };
    json bad = goodEntry();
    bad["reference_spp"] = 1024;
    rejects(bad, "reference_images[0].reference_spp: expected a whole number ≥ 2048");
    bad = goodEntry();
    bad["spp"] = 0;
    rejects(bad, ".spp");
    bad = goodEntry();
    bad["spp"] = 1.5;
    rejects(bad, ".spp");
    bad = goodEntry();
    bad["colour"] = 1;
    rejects(bad, "colour: unknown key");
    bad = goodEntry();
    bad["name"] = "../x";
    rejects(bad, ".name");
    bad = goodEntry();
    bad["args"] = {"render", "seed=3"};
    rejects(bad, "added by the grader");
    bad = goodEntry();
    bad.erase("args");
    rejects(bad, ".args");
    CHECK_THROWS_WITH(
        referenceImageEntries(kLab, testWith(json::array({goodEntry(), goodEntry()}))),
        Catch::Contains("used twice"));
    CHECK_THROWS_WITH(referenceImageEntries(kLab, testWith(json::array())),
                      Catch::Contains("non-empty array"));
}

TEST_CASE("the probe's arrays are read, and garbage is named", "[image][probe]") {
    std::map<std::string, std::vector<double>> arrays{{"width", {2}},
                                                      {"height", {1}},
                                                      {"spp", {64}},
                                                      {"mean", std::vector<double>(6, 0.5)},
                                                      {"variance", std::vector<double>(6, 0.1)}};
    auto lookup = [&](const std::string& n) -> const std::vector<double>* {
        auto it = arrays.find(n);
        return it == arrays.end() ? nullptr : &it->second;
    };
    ProbeImage p = probeImage(lookup, 64);
    CHECK(p.image.width == 2);
    CHECK(p.image.mean.size() == 6);
    CHECK(p.nonFiniteSamples == 0);
    CHECK_THROWS_WITH(probeImage(lookup, 128), Catch::Contains("asked for 128"));
    arrays["mean"].push_back(1.0);
    CHECK_THROWS_WITH(probeImage(lookup, 64), Catch::Contains("'mean' has 7 values"));
    arrays["mean"].pop_back();
    arrays["width"] = {2.5};
    CHECK_THROWS_WITH(probeImage(lookup, 64), Catch::Contains("'width' = 2.5"));
    arrays["width"] = {NAN};
    CHECK_THROWS_WITH(probeImage(lookup, 64), Catch::Contains("'width'"));
    arrays["width"] = {1e9};
    CHECK_THROWS(probeImage(lookup, 64));
    arrays["width"] = {2};
    arrays.erase("variance");
    CHECK_THROWS_WITH(probeImage(lookup, 64), Catch::Contains("no 'variance'"));
}

TEST_CASE("references are generated from lab.json with a probe", "[image][references]") {
    const TempDir& root = referenceRoot();
    const ReferenceImage r = loadReference(referenceStoreDir(root.str()), kLab, "analytic_small");
    CHECK(r.image.width == 16);
    CHECK(r.image.height == 12);
    CHECK(r.image.spp == 2048);
    CHECK(r.args == std::vector<std::string>{"render", "width=16", "height=12"});
    CHECK_THAT(r.producedBy, Catch::Contains("test_image_probe"));
    const ReferenceImage big = loadReference(referenceStoreDir(root.str()), kLab, "analytic");
    CHECK(big.seed != r.seed);
    CHECK(directoryBytes(referenceStoreDir(root.str())) < kReferenceBudgetBytes);
}

TEST_CASE("the mclab-references command writes the store", "[image][references]") {
    TempDir store("command");
    const std::string cmd = std::string(MCGRADE_REFERENCES_COMMAND) + " --root " +
                            MCGRADE_TEST_IMAGE_ROOT + " --lab " + kLab +
                            " --image analytic_small --store " + store.str() + " --probe " +
                            MCGRADE_TEST_IMAGE_PROBE + " > /dev/null 2>&1";
    CHECK(std::system(cmd.c_str()) == 0);
    CHECK(std::filesystem::exists(store.path / kLab / "analytic_small.json"));
    CHECK_FALSE(std::filesystem::exists(store.path / kLab / "analytic.json"));
    const std::string bad = std::string(MCGRADE_REFERENCES_COMMAND) + " --lab no_such_lab --root " +
                            MCGRADE_TEST_IMAGE_ROOT + " > /dev/null 2>&1";
    CHECK(WEXITSTATUS(std::system(bad.c_str())) == 2);
}

TEST_CASE("a failing reference probe is an error naming the image", "[image][references]") {
    TempDir store("failing");
    ScopedEnv mode("MCLAB_TEST_IMAGE_MODE", "nonfinite");
    ReferenceGenerationOptions o;
    o.root = MCGRADE_TEST_IMAGE_ROOT;
    o.store = store.str();
    o.probe = MCGRADE_TEST_IMAGE_PROBE;
    o.names = {"analytic_small"};
    CHECK_THROWS_WITH(generateReferences(o), Catch::Contains("99_image_test/analytic_small") &&
                                                 Catch::Contains("pixel (3, 4)"));
    o.probe = "/no/such/probe";
    CHECK_THROWS_WITH(generateReferences(o), Catch::Contains("analytic_small"));
}

TEST_CASE("gradeImages judges the probe's render against the stored reference", "[image][grade]") {
    const TempDir& root = referenceRoot();
    ScopedEnv suite("MCLAB_ROOT", root.str());
    const LabSpec lab = loadLabSpec(std::string(MCGRADE_TEST_IMAGE_ROOT) + "/autograder/labs/" +
                                    kLab + "/lab.json");
    TempDir figures("figures");
    const double alpha = sidakPerTestAlpha(1e-4, 30);

    auto grade = [&](const std::string& mode, std::size_t test, std::uint64_t seed) {
        ScopedEnv m("MCLAB_TEST_IMAGE_MODE", mode);
        TestContext ctx(lab, lab.tests[test], MCGRADE_TEST_IMAGE_PROBE, seed, alpha, {});
        ctx.setAttachments(figures.str(), "figs/");
        TestResult r;
        r.lab = kLab;
        r.id = lab.tests[test].id;
        try {
            gradeImages(ctx, r);
        } catch (const ProbeFailure& f) {
            r.status = f.status;
            r.summary = f.what();
        }
        return r;
    };

    SECTION("a correct render passes, with three pictures") {
        for (std::uint64_t seed : {1, 2, 3}) {
            const TestResult r = grade("", 0, seed);
            INFO(r.summary);
            CHECK(r.status == Status::Passed);
            REQUIRE(r.attachments.size() == 3);
            CHECK(r.attachments[0].file ==
                  "figs/99_image_test_render_matches_analytic_student.png");
            CHECK(std::filesystem::exists(figures.path /
                                          "99_image_test_render_matches_analytic_z.png"));
        }
        CHECK(grade("", 1, 4).status == Status::Passed);
    }
    SECTION("0.97 x the image fails") {
        const TestResult r = grade("scale", 0, 5);
        CHECK(r.status == Status::Failed);
        CHECK_THAT(r.summary, Catch::Contains("zero variance")); // the sky is exact
    }
    SECTION("a 6x6 region 30% too bright fails") {
        const TestResult r = grade("blob", 0, 6);
        INFO(r.summary);
        CHECK(r.status == Status::Failed);
        CHECK_THAT(r.summary, Catch::Contains("blocks"));
    }
    SECTION("a NaN pixel fails, naming it, and the pictures are still written") {
        const TestResult r = grade("nan", 0, 7);
        CHECK(r.status == Status::Failed);
        CHECK_THAT(r.summary, Catch::Contains("(10, 7)"));
        CHECK(r.attachments.size() == 3);
    }
    SECTION("NaN samples fail, naming the first pixel") {
        const TestResult r = grade("nonfinite", 0, 8);
        CHECK(r.status == Status::Failed);
        CHECK_THAT(r.summary, Catch::Contains("NaN or Inf") && Catch::Contains("(3, 4)"));
    }
    SECTION("a render of the wrong size is garbage") {
        const TestResult r = grade("small", 0, 9);
        CHECK(r.status == Status::Error);
        CHECK_THAT(r.summary, Catch::Contains("32×24") && Catch::Contains("64×48"));
    }
    SECTION("a stale or missing reference is a grader error naming the command") {
        LabSpec edited = lab;
        edited.tests[0].params["reference_images"][0]["args"] = {"render", "width=64"};
        TestContext ctx(edited, edited.tests[0], MCGRADE_TEST_IMAGE_PROBE, 1, alpha, {});
        TestResult r;
        r.lab = kLab;
        gradeImages(ctx, r);
        CHECK(r.status == Status::Error);
        CHECK_THAT(r.summary, Catch::Contains("stale") &&
                                  Catch::Contains("mclab-references --lab 99_image_test"));
        edited.tests[0].params["reference_images"][0]["name"] = "absent";
        TestContext ctx2(edited, edited.tests[0], MCGRADE_TEST_IMAGE_PROBE, 1, alpha, {});
        TestResult r2;
        r2.lab = kLab;
        gradeImages(ctx2, r2);
        CHECK(r2.status == Status::Error);
        CHECK_THAT(r2.summary, Catch::Contains("absent.json") && Catch::Contains("missing"));
    }
}
