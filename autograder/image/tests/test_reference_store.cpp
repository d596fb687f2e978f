#include "image/reference_store.h"
#include "mclab_catch.h"
#include "temp_dir.h"

#include <fstream>

using namespace mc::grade;
using namespace mc::grade::test;

namespace {

ReferenceImage sample() {
    ReferenceImage r;
    r.lab = "04_area_light";
    r.name = "quad_light";
    r.image = {3, 2, 8192, {}, {}};
    for (int j = 0; j < 18; ++j) {
        r.image.mean.push_back(0.125 * j);
        r.image.variance.push_back(j % 3 == 0 ? 0.0 : 1.5 * j);
    }
    r.seed = 123456789012345ULL;
    r.args = {"render", "scene=0"};
    r.producedBy = "mclab-references from solutions/04_area_light";
    r.created = "2024-01-01T00:00:00Z";
    return r;
}

void overwrite(const std::string& path, const std::string& text) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

} // namespace

TEST_CASE("a reference survives the round trip", "[image][reference]") {
    TempDir dir("store");
    const ReferenceImage r = sample();
    writeReference(dir.str(), r);
    const ReferenceImage back = loadReference(dir.str(), r.lab, r.name);
    CHECK(back.image.width == 3);
    CHECK(back.image.height == 2);
    CHECK(back.image.spp == 8192);
    CHECK(back.image.mean == r.image.mean); // exact in float
    CHECK(back.image.variance == r.image.variance);
    CHECK(back.seed == r.seed);
    CHECK(back.args == r.args);
    CHECK(back.producedBy == r.producedBy);
    CHECK(back.created == r.created);
    CHECK(std::filesystem::exists(dir.path / "04_area_light" / "quad_light.mean.pfm"));
    CHECK(std::filesystem::exists(dir.path / "04_area_light" / "quad_light.variance.pfm"));
}

TEST_CASE("a missing reference names the file and the command", "[image][reference]") {
    TempDir dir("missing");
    try {
        loadReference(dir.str(), "05_env", "sky");
        FAIL("no throw");
    } catch (const ReferenceError& e) {
        const std::string m = e.what();
        CHECK_THAT(m, Catch::Contains("05_env/sky.json") && Catch::Contains("missing") &&
                          Catch::Contains("mclab-references --lab 05_env"));
    }
}

TEST_CASE("a corrupt reference is reported, naming the file", "[image][reference]") {
    TempDir dir("corrupt");
    const ReferenceImage r = sample();
    const std::string base = referenceBasePath(dir.str(), r.lab, r.name);

    writeReference(dir.str(), r);
    overwrite(base + ".json", "{\"lab\": ");
    CHECK_THROWS_WITH(loadReference(dir.str(), r.lab, r.name),
                      Catch::Contains("quad_light.json: corrupt metadata") &&
                          Catch::Contains("mclab-references --lab 04_area_light"));

    writeReference(dir.str(), r);
    overwrite(base + ".mean.pfm", "PF\n3 2\n-1.0\nshort");
    CHECK_THROWS_WITH(loadReference(dir.str(), r.lab, r.name),
                      Catch::Contains("quad_light.mean.pfm") && Catch::Contains("regenerate"));

    writeReference(dir.str(), r);
    std::filesystem::remove(base + ".variance.pfm");
    CHECK_THROWS_WITH(loadReference(dir.str(), r.lab, r.name),
                      Catch::Contains("quad_light.variance.pfm"));

    // Dimensions that disagree with the metadata.
    ReferenceImage wide = r;
    wide.image = {6, 1, 8192, r.image.mean, r.image.variance};
    writeReference(dir.str(), wide);
    writeReference(dir.str(), r);
    ReferenceImage other = r;
    other.name = "other";
    other.image = wide.image;
    writeReference(dir.str(), other);
    std::filesystem::copy_file(referenceBasePath(dir.str(), r.lab, "other") + ".mean.pfm",
                               base + ".mean.pfm",
                               std::filesystem::copy_options::overwrite_existing);
    CHECK_THROWS_WITH(loadReference(dir.str(), r.lab, r.name),
                      Catch::Contains("the metadata says 3×2"));

    // A negative variance is not a reference.
    ReferenceImage negative = r;
    negative.image.variance[4] = -1.0;
    writeReference(dir.str(), negative);
    CHECK_THROWS_WITH(loadReference(dir.str(), r.lab, r.name),
                      Catch::Contains("pixel (1, 0)") && Catch::Contains("variance"));

    // Metadata of another image.
    writeReference(dir.str(), r);
    std::filesystem::copy_file(referenceBasePath(dir.str(), r.lab, "other") + ".json",
                               base + ".json", std::filesystem::copy_options::overwrite_existing);
    CHECK_THROWS_WITH(loadReference(dir.str(), r.lab, r.name), Catch::Contains("describes"));
}

TEST_CASE("a malformed image is not stored", "[image][reference]") {
    TempDir dir("malformed");
    ReferenceImage r = sample();
    r.image.mean.pop_back();
    CHECK_THROWS_AS(writeReference(dir.str(), r), ReferenceError);
    CHECK_FALSE(std::filesystem::exists(dir.path / "04_area_light" / "quad_light.json"));
}
