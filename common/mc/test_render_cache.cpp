// mc/render_cache.h: entries read back as stored, keys that change with every part, one entry per
// name, and damaged entries (truncated, altered, half-written) taken as misses, never as results.

#include "mc/render_cache.h"
#include "mclab_catch.h"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

namespace fs = std::filesystem;

namespace {

struct TempDir {
    fs::path path;
    TempDir() {
        std::random_device rd;
        path = fs::temp_directory_path() /
               ("mclab_test_render_cache_" + std::to_string(rd()) + "_" + std::to_string(rd()));
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
    std::string file(const std::string& name) const { return (path / name).string(); }
};

std::string readBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeBytes(const std::string& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

// A 3 × 2 image whose every value differs, and an entry holding it and two values.
mc::CacheEntry sampleEntry() {
    mc::CacheEntry entry;
    entry.image = mc::Image(3, 2);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 3; ++x)
            entry.image.set(x, y, mc::Vec3(x + 0.25, y + 0.5, x * y + 1.0));
    entry.values = {{"cpuSeconds", "0.125"}, {"summary", "0.1 s on 2 threads: 6 camera rays"}};
    return entry;
}

bool sameImage(const mc::Image& a, const mc::Image& b) {
    return a.width() == b.width() && a.height() == b.height() && a.data() == b.data();
}

// How many files of the folder start with `prefix`.
int filesStartingWith(const fs::path& dir, const std::string& prefix) {
    int n = 0;
    for (const auto& f : fs::directory_iterator(dir))
        if (f.path().filename().string().rfind(prefix, 0) == 0) ++n;
    return n;
}

} // namespace

TEST_CASE("a stored entry reads back bit for bit, with its values, and counts as reused",
          "[render_cache]") {
    TempDir dir;
    mc::RenderCache cache(dir.path.string(), "0123456789abcdef");
    const std::string key = cache.key({"scene text", "320x240", "seed 1"});
    mc::CacheEntry missing;
    CHECK_FALSE(cache.load("lab4_quad_light_n0016", key, missing));

    const mc::CacheEntry stored = sampleEntry();
    std::string error;
    REQUIRE(cache.store("lab4_quad_light_n0016", key, stored, &error));
    mc::CacheEntry read;
    REQUIRE(cache.load("lab4_quad_light_n0016", key, read));
    CHECK(sameImage(read.image, stored.image));
    CHECK(read.values == stored.values);
    CHECK(cache.rendered() == 1);
    CHECK(cache.reused() == 1);
    CHECK(cache.summary() == "render cache: 1 rendered, 1 reused from " + dir.path.string());

    // Another program (its executable hashed to another key) reads the same folder: a miss.
    mc::RenderCache other(dir.path.string(), "fedcba9876543210");
    CHECK_FALSE(
        other.load("lab4_quad_light_n0016", other.key({"scene text", "320x240", "seed 1"}), read));
}

TEST_CASE("an entry without an image holds its values alone", "[render_cache]") {
    TempDir dir;
    mc::RenderCache cache(dir.path.string(), "0123456789abcdef");
    mc::CacheEntry timed;
    timed.values = {{"secondsPerEstimate", "1.5e-06"}};
    const std::string key = cache.key({"n = 10"});
    std::string error;
    REQUIRE(cache.store("bench_row", key, timed, &error));
    CHECK_FALSE(fs::exists(dir.file("bench_row-" + key + ".pfm")));
    mc::CacheEntry read;
    REQUIRE(cache.load("bench_row", key, read));
    CHECK(read.image.empty());
    CHECK(read.values == timed.values);
}

TEST_CASE("the key changes with the program and with every part, and parts do not run together",
          "[render_cache]") {
    mc::RenderCache a("unused", "0123456789abcdef"), b("unused", "0123456789abcdee");
    const std::string base = a.key({"scene", "320x240", "1"});
    CHECK(base.size() == 16);
    CHECK(base == a.key({"scene", "320x240", "1"}));
    CHECK(base != b.key({"scene", "320x240", "1"}));
    CHECK(base != a.key({"scene ", "320x240", "1"}));
    CHECK(base != a.key({"scene", "160x120", "1"}));
    CHECK(base != a.key({"scene", "320x240", "2"}));
    CHECK(a.key({"ab", "c"}) != a.key({"a", "bc"}));
}

TEST_CASE("storing a new key of a name removes the old key's files and the first layout's, and "
          "no other name's",
          "[render_cache]") {
    TempDir dir;
    mc::RenderCache cache(dir.path.string(), "0123456789abcdef");
    std::string error;
    const std::string oldKey = cache.key({"old scene"}), newKey = cache.key({"new scene"});
    REQUIRE(cache.store("lab4_quad_light_n0016", oldKey, sampleEntry(), &error));
    REQUIRE(cache.store("lab4_quad_light_n0001", oldKey, sampleEntry(), &error));
    REQUIRE(cache.store("lab4_quad", oldKey, sampleEntry(), &error)); // a prefix of the others
    const std::string firstLayout = dir.file("lab4_quad-n0016-0123456789abcdef.pfm");
    writeBytes(firstLayout, "PF\n1 1\n-1.0\n0000");
    REQUIRE(cache.store("lab4_quad_light_n0016", newKey, sampleEntry(), &error));
    CHECK_FALSE(fs::exists(firstLayout));
    CHECK(filesStartingWith(dir.path, "lab4_quad_light_n0016-") == 2); // .pfm and .entry
    CHECK(filesStartingWith(dir.path, "lab4_quad_light_n0016-" + newKey) == 2);
    CHECK(filesStartingWith(dir.path, "lab4_quad_light_n0001-") == 2);
    CHECK(filesStartingWith(dir.path, "lab4_quad-") == 2);
    mc::CacheEntry read;
    CHECK_FALSE(cache.load("lab4_quad_light_n0016", oldKey, read));
    CHECK(cache.load("lab4_quad_light_n0016", newKey, read));
}

TEST_CASE("a damaged entry is a miss, never a result", "[render_cache]") {
    TempDir dir;
    mc::RenderCache cache(dir.path.string(), "0123456789abcdef");
    const std::string key = cache.key({"scene"});
    const std::string pfm = dir.file("frame-" + key + ".pfm"),
                      entryFile = dir.file("frame-" + key + ".entry");
    std::string error;
    REQUIRE(cache.store("frame", key, sampleEntry(), &error));
    const std::string goodPfm = readBytes(pfm), goodEntry = readBytes(entryFile);
    mc::CacheEntry read;
    REQUIRE(cache.load("frame", key, read));

    SECTION("the image truncated") {
        writeBytes(pfm, goodPfm.substr(0, goodPfm.size() - 4));
    }
    SECTION("one byte of the image's pixels altered, the size kept") {
        std::string altered = goodPfm;
        altered[altered.size() - 3] ^= 0x10;
        writeBytes(pfm, altered);
    }
    SECTION("the image missing") {
        fs::remove(pfm);
    }
    SECTION("the record cut before its end line") {
        writeBytes(entryFile, goodEntry.substr(0, goodEntry.rfind("end ")));
    }
    SECTION("the record cut inside its end line") {
        writeBytes(entryFile, goodEntry.substr(0, goodEntry.size() - 5));
    }
    SECTION("a value altered in the record") {
        std::string altered = goodEntry;
        altered.replace(altered.find("0.125"), 5, "0.124");
        writeBytes(entryFile, altered);
    }
    SECTION("the record empty") {
        writeBytes(entryFile, "");
    }

    mc::CacheEntry after;
    after.values = {{"untouched", "yes"}};
    CHECK_FALSE(cache.load("frame", key, after));
    CHECK(after.values.at("untouched") == "yes");
    CHECK(after.image.empty());
    CHECK(cache.reused() == 1); // only the sound read before the damage
}

TEST_CASE("the cache refuses names and values it could not read back, and is off without a "
          "program key",
          "[render_cache]") {
    TempDir dir;
    mc::RenderCache cache(dir.path.string(), "0123456789abcdef");
    const std::string key = cache.key({"scene"});
    std::string error;
    CHECK_FALSE(cache.store("lab4-quad", key, sampleEntry(), &error));
    CHECK(error.find("lab4-quad") != std::string::npos);
    mc::CacheEntry twoLines = sampleEntry();
    twoLines.values["summary"] = "line one\nline two";
    CHECK_FALSE(cache.store("frame", key, twoLines, &error));

    mc::RenderCache off(dir.path.string(), "");
    CHECK_FALSE(off.enabled());
    CHECK_FALSE(off.store("frame", key, sampleEntry(), &error));
    CHECK_FALSE(fs::exists(dir.path));
}

TEST_CASE("the running program has a key of 16 hex digits", "[render_cache]") {
    const std::string& key = mc::runningProgramKey();
    REQUIRE(key.size() == 16);
    CHECK(key.find_first_not_of("0123456789abcdef") == std::string::npos);
}
