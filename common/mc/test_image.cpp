#include "mc/image.h"
#include "mclab_catch.h"

#if defined(__clang__)
#pragma clang diagnostic push
#pragma clang diagnostic ignored "-Wall"
#pragma clang diagnostic ignored "-Wextra"
#pragma clang diagnostic ignored "-Wpedantic"
#pragma clang diagnostic ignored "-Wshadow"
#elif defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wimplicit-fallthrough"
#endif
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#include <stb/stb_image.h>
#if defined(__clang__)
#pragma clang diagnostic pop
#elif defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using mc::Image;
using mc::Vec3;

namespace {

// A fresh folder under the system temporary directory, removed with everything in it.
struct TempDir {
    fs::path path;
    TempDir() {
        std::random_device rd;
        path = fs::temp_directory_path() /
               ("mclab_test_image_" + std::to_string(rd()) + "_" + std::to_string(rd()));
        fs::create_directories(path);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
    std::string file(const std::string& name) const { return (path / name).string(); }
};

void writeBytes(const std::string& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), std::streamsize(bytes.size()));
    REQUIRE(out.good());
}

std::string readBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    REQUIRE(in.good());
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::uint32_t bitsOf(float f) {
    std::uint32_t u;
    std::memcpy(&u, &f, sizeof u);
    return u;
}

std::string littleEndian(std::uint32_t u) {
    return {char(u & 0xff), char((u >> 8) & 0xff), char((u >> 16) & 0xff), char(u >> 24)};
}
std::string bigEndian(std::uint32_t u) {
    return {char(u >> 24), char((u >> 16) & 0xff), char((u >> 8) & 0xff), char(u & 0xff)};
}
// A byte string from a literal, embedded NUL bytes included.
template <std::size_t N>
std::string bytesOf(const char (&literal)[N]) {
    return std::string(literal, N - 1);
}

std::string le(float f) {
    return littleEndian(bitsOf(f));
}
std::string be(float f) {
    return bigEndian(bitsOf(f));
}

// Bit patterns a PFM must keep exactly: zeros, denormals, extremes, infinities and NaNs with
// payloads (quiet, signalling, negative).
const std::vector<std::uint32_t> kSpecialBits = {
    0x00000000u, 0x80000000u, 0x00000001u, 0x807fffffu, 0x00800000u, 0x7f7fffffu,
    0xff7fffffu, 0x7f800000u, 0xff800000u, 0x7fc00000u, 0x7f800001u, 0xffc12345u,
    0x7fbfffffu, 0x3f800000u, 0xc0200000u, 0x4b189680u};

} // namespace

TEST_CASE("Image constructor fills and rejects negative sizes", "[image]") {
    Image img(3, 2, Vec3(0.25, -1.0, 4.0));
    REQUIRE(img.width() == 3);
    REQUIRE(img.height() == 2);
    REQUIRE(img.data().size() == 18);
    CHECK(img.at(2, 1) == Vec3(0.25, -1.0, 4.0));
    img.set(1, 0, Vec3(7.0, 8.0, 9.0));
    CHECK(img.data()[3] == 7.0f); // pixel (1, 0) starts at float 3
    CHECK(Image(0, 5).empty());
    CHECK(Image().empty());
    CHECK_THROWS_AS(Image(-1, 2), std::invalid_argument);
    CHECK_THROWS_AS(Image(2, -1), std::invalid_argument);
}

TEST_CASE("findNonFinite returns the first bad pixel in row order", "[image]") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    CHECK_FALSE(mc::findNonFinite(Image()).has_value());
    Image img(6, 4, Vec3(1e30, -1e-30, 0.0));
    CHECK_FALSE(mc::findNonFinite(img).has_value());

    SECTION("last pixel, blue channel only") {
        img.set(5, 3, Vec3(0.0, 0.0, inf));
        auto p = mc::findNonFinite(img);
        REQUIRE(p);
        CHECK(p->x == 5);
        CHECK(p->y == 3);
    }
    SECTION("first pixel") {
        img.set(0, 0, Vec3(-inf, 0.0, 0.0));
        auto p = mc::findNonFinite(img);
        REQUIRE(p);
        CHECK(p->x == 0);
        CHECK(p->y == 0);
    }
    SECTION("the earlier row wins over a smaller x") {
        img.set(0, 2, Vec3(nan, 0.0, 0.0));
        img.set(4, 1, Vec3(0.0, nan, 0.0));
        auto p = mc::findNonFinite(img);
        REQUIRE(p);
        CHECK(p->x == 4);
        CHECK(p->y == 1);
    }
    SECTION("a float overflow counts: 1e39 is Inf as a float") {
        img.set(2, 2, Vec3(0.0, 1e39, 0.0));
        auto p = mc::findNonFinite(img);
        REQUIRE(p);
        CHECK(p->x == 2);
        CHECK(p->y == 2);
    }
}

TEST_CASE("PFM round trip is bit-exact", "[image]") {
    TempDir dir;
    std::mt19937 rng(12345);
    for (auto [w, h] : {std::pair{1, 1}, std::pair{3, 7}, std::pair{7, 3}, std::pair{16, 9}}) {
        CAPTURE(w, h);
        Image img(w, h);
        std::vector<float>& d = img.data();
        for (std::size_t i = 0; i < d.size(); ++i) {
            // Specials first, then arbitrary bit patterns (NaNs and denormals among them).
            std::uint32_t u = i < kSpecialBits.size() ? kSpecialBits[i] : std::uint32_t(rng());
            std::memcpy(&d[i], &u, sizeof u);
        }
        const std::string path = dir.file("round_trip.pfm");
        std::string error;
        REQUIRE(mc::writePfm(path, img, &error));
        CHECK(error.empty());
        CHECK_FALSE(fs::exists(path + ".tmp"));
        CHECK(
            fs::file_size(path) ==
            std::string("PF\n" + std::to_string(w) + " " + std::to_string(h) + "\n-1.0\n").size() +
                d.size() * 4);

        Image back;
        REQUIRE(mc::readPfm(path, back, &error));
        REQUIRE(back.width() == w);
        REQUIRE(back.height() == h);
        REQUIRE(back.data().size() == d.size());
        CHECK(std::memcmp(back.data().data(), d.data(), d.size() * sizeof(float)) == 0);
    }
}

TEST_CASE("PFM files store rows bottom to top, little-endian", "[image]") {
    TempDir dir;
    // 2 × 2: top row (y = 0) holds 1, 2; bottom row (y = 1) holds 3, 4 (red); green = -red,
    // blue = red / 2.
    Image img(2, 2);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 2; ++x) {
            double v = 1.0 + x + 2 * y;
            img.set(x, y, Vec3(v, -v, v / 2));
        }
    const std::string expected = bytesOf("PF\n2 2\n-1.0\n"
                                         // bottom row first: 3, 4
                                         "\x00\x00\x40\x40"
                                         "\x00\x00\x40\xc0"
                                         "\x00\x00\xc0\x3f"
                                         "\x00\x00\x80\x40"
                                         "\x00\x00\x80\xc0"
                                         "\x00\x00\x00\x40"
                                         // then the top row: 1, 2
                                         "\x00\x00\x80\x3f"
                                         "\x00\x00\x80\xbf"
                                         "\x00\x00\x00\x3f"
                                         "\x00\x00\x00\x40"
                                         "\x00\x00\x00\xc0"
                                         "\x00\x00\x80\x3f");
    REQUIRE(expected.size() == 12 + 48); // "PF\n2 2\n-1.0\n" is 12 bytes
    const std::string path = dir.file("rows.pfm");
    std::string error;
    REQUIRE(mc::writePfm(path, img, &error));
    CHECK(readBytes(path) == expected);

    // And a hand-written file reads back with its first data row at the bottom.
    const std::string handPath = dir.file("hand.pfm");
    writeBytes(handPath, std::string("PF\n1 3\n-1.0\n") + le(10) + le(11) + le(12) + le(20) +
                             le(21) + le(22) + le(30) + le(31) + le(32));
    Image back;
    REQUIRE(mc::readPfm(handPath, back, &error));
    REQUIRE(back.width() == 1);
    REQUIRE(back.height() == 3);
    CHECK(back.at(0, 2) == Vec3(10, 11, 12));
    CHECK(back.at(0, 1) == Vec3(20, 21, 22));
    CHECK(back.at(0, 0) == Vec3(30, 31, 32));
}

TEST_CASE("readPfm reads big-endian, grey and loosely spaced headers", "[image]") {
    TempDir dir;
    const std::string path = dir.file("in.pfm");
    std::string error;
    Image img;

    SECTION("big-endian RGB (positive scale; its magnitude is ignored)") {
        writeBytes(path, std::string("PF\n2 1\n4.0\n") + be(1.5f) + be(-2.0f) + be(1e-40f) +
                             be(3.0e38f) + be(0.0f) + bigEndian(0x7fc00001u));
        REQUIRE(mc::readPfm(path, img, &error));
        REQUIRE(img.width() == 2);
        REQUIRE(img.height() == 1);
        CHECK(img.data()[0] == 1.5f);
        CHECK(img.data()[1] == -2.0f);
        CHECK(bitsOf(img.data()[2]) == bitsOf(1e-40f)); // a denormal survives
        CHECK(img.data()[3] == 3.0e38f);
        CHECK(img.data()[4] == 0.0f);
        CHECK(bitsOf(img.data()[5]) == 0x7fc00001u);
    }
    SECTION("little-endian with a scale of -0.5") {
        writeBytes(path, std::string("PF\n1 1\n-0.5\n") + le(0.25f) + le(0.5f) + le(0.75f));
        REQUIRE(mc::readPfm(path, img, &error));
        CHECK(img.at(0, 0) == Vec3(0.25, 0.5, 0.75));
    }
    SECTION("grey, replicated to RGB, rows bottom to top") {
        writeBytes(path, std::string("Pf\n2 2\n-1.0\n") + le(1) + le(2) + le(3) + le(4));
        REQUIRE(mc::readPfm(path, img, &error));
        REQUIRE(img.width() == 2);
        REQUIRE(img.height() == 2);
        CHECK(img.at(0, 1) == Vec3(1.0));
        CHECK(img.at(1, 1) == Vec3(2.0));
        CHECK(img.at(0, 0) == Vec3(3.0));
        CHECK(img.at(1, 0) == Vec3(4.0));
    }
    SECTION("grey big-endian") {
        writeBytes(path, std::string("Pf\n1 1\n1\n") + be(-7.5f));
        REQUIRE(mc::readPfm(path, img, &error));
        CHECK(img.at(0, 0) == Vec3(-7.5));
    }
    SECTION("header on one line, single-space separated") {
        writeBytes(path, std::string("PF 1 1 -1 ") + le(1) + le(2) + le(3));
        REQUIRE(mc::readPfm(path, img, &error));
        CHECK(img.at(0, 0) == Vec3(1, 2, 3));
    }
    SECTION("tabs, runs of whitespace, CRLF line ends") {
        writeBytes(path, std::string("PF\r\n\t2   1 \r\n\n-1.000e0\r\n") + le(1) + le(2) + le(3) +
                             le(4) + le(5) + le(6));
        REQUIRE(mc::readPfm(path, img, &error));
        CHECK(img.at(0, 0) == Vec3(1, 2, 3));
        CHECK(img.at(1, 0) == Vec3(4, 5, 6));
    }
    SECTION("the single terminating whitespace may be followed by data starting with a space") {
        // 0x20 as the first data byte must be data, not more header whitespace.
        writeBytes(path, std::string("Pf\n1 1\n-1.0\n") + littleEndian(0x3f800020u));
        REQUIRE(mc::readPfm(path, img, &error));
        CHECK(bitsOf(img.data()[0]) == 0x3f800020u);
    }
    SECTION("data starting with a newline after a \\n ending is data") {
        writeBytes(path, std::string("Pf\n1 1\n-1.0\n") + littleEndian(0x3f80000au));
        REQUIRE(mc::readPfm(path, img, &error));
        CHECK(bitsOf(img.data()[0]) == 0x3f80000au);
    }
}

TEST_CASE("readPfm explains each malformed file", "[image]") {
    TempDir dir;
    const std::string path = dir.file("bad.pfm");
    const std::string pixel = le(1) + le(2) + le(3);
    struct Case {
        const char* name;
        std::string contents;
        std::string message;
    };
    const std::vector<Case> cases = {
        {"empty file", "", "the file is empty"},
        {"PPM magic", "P6\n1 1\n255\n\x01\x02\x03",
         "not a PFM file: it starts with \"P6\\x0a1 1\\x0a2\""},
        {"PNG signature", "\x89PNG\r\n\x1a\n",
         "not a PFM file: it starts with \"\\x89PNG\\x0d\\x0a\\x1a\\x0a\""},
        {"magic glued to more text", "PFM\n1 1\n-1.0\n" + pixel, "not a PFM file"},
        {"lower-case pf", "pf\n1 1\n-1.0\n" + pixel, "not a PFM file"},
        {"magic only", "PF", "not a PFM file"},
        {"header ends before width", "PF\n", "the header ends before the width"},
        {"header ends before height", "PF\n3", "the header ends before the height"},
        {"header ends before scale", "PF\n3 2\n", "the header ends before the scale"},
        {"negative width", "PF\n-3 2\n-1.0\n", "negative width \"-3\""},
        {"negative height", "PF\n3 -2\n-1.0\n", "negative height \"-2\""},
        {"non-numeric height", "PF\n3 abc\n-1.0\n", "height \"abc\" is not a whole number"},
        {"fractional width", "PF\n2.5 2\n-1.0\n", "width \"2.5\" is not a whole number"},
        {"lone minus", "PF\n- 2\n-1.0\n", "width \"-\" is not a whole number"},
        {"zero width", "PF\n0 5\n-1.0\n", "width is 0; a PFM image needs at least one pixel"},
        {"zero height", "PF\n5 0\n-1.0\n", "height is 0"},
        {"absurd width", "PF\n100000 2\n-1.0\n",
         "width \"100000\" is larger than the 65536 allowed; the header is probably corrupt"},
        {"width beyond 64 bits", "PF\n" + std::string(23, '9') + " 2\n-1.0\n",
         "width \"" + std::string(20, '9') + "...\" is larger than the 65536 allowed"},
        {"zero scale", "PF\n1 1\n0.0\n" + pixel, "scale is 0; its sign gives the byte order"},
        {"negative zero scale", "PF\n1 1\n-0\n" + pixel, "scale is 0"},
        {"non-numeric scale", "PF\n1 1\nabc\n" + pixel,
         "scale \"abc\" is not a number; it should be -1.0 (little-endian) or 1.0 (big-endian)"},
        {"scale with trailing junk", "PF\n1 1\n-1.0x\n" + pixel, "scale \"-1.0x\" is not a number"},
        {"NaN scale", "PF\n1 1\nnan\n" + pixel, "scale \"nan\" is not a number"},
        {"scale out of range", "PF\n1 1\n-1e999\n" + pixel, "scale \"-1e999\" is not a number"},
        {"no pixel data", "PF\n2 2\n-1.0",
         "truncated: expected 48 bytes of pixel data (2 x 2 x 3 floats), found 0"},
        {"truncated RGB", "PF\n2 2\n-1.0\n" + std::string(40, '\0'),
         "truncated: expected 48 bytes of pixel data (2 x 2 x 3 floats), found 40"},
        {"truncated by one byte", "PF\n2 2\n-1.0\n" + std::string(47, '\0'),
         "truncated: expected 48 bytes of pixel data (2 x 2 x 3 floats), found 47"},
        {"truncated grey", "Pf\n2 1\n-1.0\n" + le(1),
         "truncated: expected 8 bytes of pixel data (2 x 1 x 1 floats), found 4"},
        {"trailing bytes", "PF\n2 2\n-1.0\n" + std::string(52, '\0'),
         "expected 48 bytes of pixel data (2 x 2 x 3 floats), found 52; the header's size does "
         "not match the data"},
        {"grey header on RGB data", "Pf\n1 1\n-1.0\n" + pixel,
         "expected 4 bytes of pixel data (1 x 1 x 1 floats), found 12"},
        {"two whitespace characters ending the header", "PF\n1 1\n-1.0\n\n" + pixel,
         "expected 12 bytes of pixel data (1 x 1 x 3 floats), found 13"},
    };
    for (const Case& c : cases) {
        CAPTURE(c.name);
        writeBytes(path, c.contents);
        Image img(1, 1, Vec3(7.0));
        std::string error;
        CHECK_FALSE(mc::readPfm(path, img, &error));
        CHECK_THAT(error, Catch::Contains(c.message));
        CHECK_THAT(error, Catch::StartsWith("cannot read PFM \"" + path + "\": "));
        // A failed read leaves the image as it was.
        CHECK(img.width() == 1);
        CHECK(img.at(0, 0) == Vec3(7.0));
    }
    // A null error pointer is allowed.
    writeBytes(path, "garbage");
    Image img;
    CHECK_FALSE(mc::readPfm(path, img, nullptr));
}

TEST_CASE("readPfm reports a missing file or a folder", "[image]") {
    TempDir dir;
    const std::string path = dir.file("does_not_exist.pfm");
    Image img;
    std::string error;
    CHECK_FALSE(mc::readPfm(path, img, &error));
    CHECK(error == "cannot read PFM \"" + path + "\": " + std::strerror(ENOENT));

    error.clear();
    CHECK_FALSE(mc::readPfm(dir.path.string(), img, &error));
    CHECK_THAT(error, Catch::StartsWith("cannot read PFM \"" + dir.path.string() + "\": "));
}

TEST_CASE("writePfm refuses an empty image and reports an unwritable path", "[image]") {
    TempDir dir;
    std::string error;
    const std::string path = dir.file("empty.pfm");
    CHECK_FALSE(mc::writePfm(path, Image(0, 3), &error));
    CHECK(error == "cannot write \"" + path + "\": the image is empty (0 x 3 pixels)");
    CHECK_FALSE(fs::exists(path));
    CHECK_FALSE(fs::exists(path + ".tmp"));

    const std::string nowhere = dir.file("no_such_folder/out.pfm");
    CHECK_FALSE(mc::writePfm(nowhere, Image(1, 1), &error));
    CHECK_THAT(error, Catch::StartsWith("cannot write \"" + nowhere + "\": cannot create \"" +
                                        nowhere + ".tmp\": "));
    CHECK_THAT(error, Catch::Contains(std::strerror(ENOENT)));
}

TEST_CASE("a writer that cannot rename into place removes its temporary file", "[image]") {
    TempDir dir;
    // A non-empty folder at the target path: the temporary file is written, the rename fails.
    const std::string path = dir.file("occupied");
    fs::create_directories(fs::path(path) / "child");
    std::string error;
    CHECK_FALSE(mc::writePfm(path, Image(2, 2), &error));
    CHECK_THAT(error, Catch::StartsWith("cannot write \"" + path + "\": cannot rename \"" + path +
                                        ".tmp\" to it: "));
    CHECK_FALSE(fs::exists(path + ".tmp"));
    CHECK_FALSE(mc::writePng(path, Image(2, 2), 0.0, &error));
    CHECK_THAT(error, Catch::Contains("cannot rename"));
    CHECK_FALSE(fs::exists(path + ".tmp"));
    CHECK(fs::is_directory(fs::path(path) / "child"));
}

TEST_CASE("writePfm replaces an existing file whole and keeps NaN and Inf", "[image]") {
    TempDir dir;
    const std::string path = dir.file("out.pfm");
    writeBytes(path, std::string(1000, 'x'));
    Image img(1, 1, Vec3(std::nan(""), std::numeric_limits<double>::infinity(), -0.0));
    std::string error;
    REQUIRE(mc::writePfm(path, img, &error));
    CHECK_FALSE(fs::exists(path + ".tmp"));
    CHECK(fs::file_size(path) == 12 + 12);
    Image back;
    REQUIRE(mc::readPfm(path, back, &error));
    CHECK(std::isnan(back.data()[0]));
    CHECK(back.data()[1] == std::numeric_limits<float>::infinity());
    CHECK(bitsOf(back.data()[2]) == 0x80000000u);
}

TEST_CASE("toSrgb8 is the sRGB transfer function rounded to nearest", "[image]") {
    CHECK(mc::toSrgb8(0.0) == 0);
    CHECK(mc::toSrgb8(-0.0) == 0);
    CHECK(mc::toSrgb8(1.0) == 255);
    CHECK(mc::toSrgb8(0.5) == 188);  // 187.516
    CHECK(mc::toSrgb8(0.25) == 137); // 136.960
    CHECK(mc::toSrgb8(0.18) == 118); // 117.646
    CHECK(mc::toSrgb8(0.002) == 7);  // linear segment: 6.589
    CHECK(mc::toSrgb8(0.001) == 3);  // 3.295
    CHECK(mc::toSrgb8(1e-4) == 0);   // 0.329
    CHECK(mc::toSrgb8(-5.0) == 0);
    CHECK(mc::toSrgb8(1.0 + 1e-12) == 255);
    CHECK(mc::toSrgb8(1e300) == 255);
    CHECK(mc::toSrgb8(std::numeric_limits<double>::infinity()) == 255);
    CHECK(mc::toSrgb8(-std::numeric_limits<double>::infinity()) == 0);
    CHECK(mc::toSrgb8(std::numeric_limits<double>::denorm_min()) == 0);
    CHECK(mc::toSrgb8(std::nan("")) == 0);

    // Every code's exact linear value (sRGB decoding) encodes back to that code, and values a
    // hair either side of each rounding boundary land on the right codes.
    auto decode = [](double s) {
        return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
    };
    for (int k = 0; k <= 255; ++k) {
        CAPTURE(k);
        CHECK(mc::toSrgb8(decode(k / 255.0)) == k);
        if (k < 255) {
            double boundary = decode((k + 0.5) / 255.0);
            CHECK(mc::toSrgb8(boundary * (1 - 1e-9)) == k);
            CHECK(mc::toSrgb8(boundary * (1 + 1e-9)) == k + 1);
        }
    }
    // The two pieces meet at 0.0031308 without a jump.
    CHECK(mc::toSrgb8(0.0031308 * (1 - 1e-9)) == mc::toSrgb8(0.0031308 * (1 + 1e-9)));
}

namespace {

// Reads a PNG back with stb_image; returns its RGB bytes, or fails the test.
std::vector<unsigned char> loadPng(const std::string& path, int expectedW, int expectedH) {
    int w = 0, h = 0, comp = 0;
    unsigned char* pixels = stbi_load(path.c_str(), &w, &h, &comp, 3);
    INFO("stb_image: " << (pixels ? "ok" : stbi_failure_reason()));
    REQUIRE(pixels != nullptr);
    std::vector<unsigned char> out(pixels, pixels + std::size_t(w) * std::size_t(h) * 3);
    stbi_image_free(pixels);
    REQUIRE(w == expectedW);
    REQUIRE(h == expectedH);
    CHECK(comp == 3);
    return out;
}

} // namespace

TEST_CASE("writePng writes sRGB 8-bit values readable by stb_image", "[image]") {
    TempDir dir;
    const std::string path = dir.file("known.png");
    // 3 × 2, row 0 at the top of the PNG.
    Image img(3, 2);
    img.set(0, 0, Vec3(0.0, 1.0, 0.5));
    img.set(1, 0, Vec3(0.25, 0.18, 0.002));
    img.set(2, 0, Vec3(2.0, -1.0, 1e30));
    img.set(0, 1, Vec3(0.001, 0.75, 0.9));
    img.set(1, 1, Vec3(1e-4, 0.0031308, 1.0));
    img.set(2, 1, Vec3(0.5, 0.5, 0.5));
    std::string error;

    SECTION("exposure 0") {
        REQUIRE(mc::writePng(path, img, 0.0, &error));
        CHECK(error.empty());
        CHECK_FALSE(fs::exists(path + ".tmp"));
        const std::vector<unsigned char> expected = {0, 255, 188, 137, 118, 7,   255, 0,   255,
                                                     3, 225, 243, 0,   10,  255, 188, 188, 188};
        CHECK(loadPng(path, 3, 2) == expected);
    }
    SECTION("exposure +1 doubles, -1 halves") {
        Image quarter(2, 1, Vec3(0.25));
        quarter.set(1, 0, Vec3(0.125, 0.5, 1.0));
        REQUIRE(mc::writePng(path, quarter, 1.0, &error));
        CHECK(loadPng(path, 2, 1) == std::vector<unsigned char>{188, 188, 188, 137, 255, 255});
        REQUIRE(mc::writePng(path, quarter, -1.0, &error)); // overwrites the previous file
        CHECK(loadPng(path, 2, 1) == std::vector<unsigned char>{99, 99, 99, 71, 137, 188});
    }
    SECTION("huge and tiny exposures stay finite") {
        // 2^1000 · 0 must stay 0 (not NaN); 2^-1100 underflows to 0: all black.
        Image mixed(2, 1, Vec3(0.0));
        mixed.set(1, 0, Vec3(1e-30, 0.5, 3e38));
        REQUIRE(mc::writePng(path, mixed, 1000.0, &error));
        CHECK(loadPng(path, 2, 1) == std::vector<unsigned char>{0, 0, 0, 255, 255, 255});
        REQUIRE(mc::writePng(path, mixed, -1100.0, &error));
        CHECK(loadPng(path, 2, 1) == std::vector<unsigned char>{0, 0, 0, 0, 0, 0});
    }
    SECTION("odd sizes") {
        for (auto [w, h] : {std::pair{1, 1}, std::pair{3, 7}, std::pair{257, 1}}) {
            CAPTURE(w, h);
            REQUIRE(mc::writePng(path, Image(w, h, Vec3(1.0, 0.0, 0.5)), 0.0, &error));
            std::vector<unsigned char> px = loadPng(path, w, h);
            for (std::size_t i = 0; i < px.size(); i += 3) {
                CHECK(px[i] == 255);
                CHECK(px[i + 1] == 0);
                CHECK(px[i + 2] == 188);
            }
        }
    }
}

TEST_CASE("writePng refuses NaN and Inf pixels, names them and writes nothing", "[image]") {
    TempDir dir;
    const std::string path = dir.file("bad.png");
    Image img(5, 4, Vec3(0.5));
    std::string error;

    SECTION("NaN in green") {
        img.set(3, 2, Vec3(0.5, std::nan(""), 0.25));
        img.set(4, 3, Vec3(std::numeric_limits<double>::infinity()));
        CHECK_FALSE(mc::writePng(path, img, 0.0, &error));
        CHECK_THAT(error, Catch::StartsWith("cannot write \"" + path + "\": "));
        CHECK_THAT(error, Catch::Contains("pixel (3, 2) has channel G = nan (RGB 0.5, nan, 0.25)"));
        CHECK_THAT(error, Catch::Contains("zero pdf"));
        CHECK_THAT(error, Catch::Contains("writePfm"));
    }
    SECTION("-Inf in red") {
        img.set(0, 1, Vec3(-std::numeric_limits<double>::infinity(), 1.0, 2.0));
        CHECK_FALSE(mc::writePng(path, img, 0.0, &error));
        CHECK_THAT(error, Catch::Contains("pixel (0, 1) has channel R = -inf"));
    }
    SECTION("an existing file is left as it was") {
        writeBytes(path, "previous contents");
        img.set(4, 3, Vec3(0.0, 0.0, std::numeric_limits<double>::infinity()));
        CHECK_FALSE(mc::writePng(path, img, 0.0, &error));
        CHECK_THAT(error, Catch::Contains("pixel (4, 3) has channel B = inf"));
        CHECK(readBytes(path) == "previous contents");
        CHECK_FALSE(fs::exists(path + ".tmp"));
        return;
    }
    CHECK_FALSE(fs::exists(path));
    CHECK_FALSE(fs::exists(path + ".tmp"));
}

TEST_CASE("writePng refuses empty images, bad exposures and unwritable paths", "[image]") {
    TempDir dir;
    const std::string path = dir.file("out.png");
    std::string error;
    CHECK_FALSE(mc::writePng(path, Image(), 0.0, &error));
    CHECK(error == "cannot write \"" + path + "\": the image is empty (0 x 0 pixels)");
    CHECK_FALSE(mc::writePng(path, Image(4, 0), 0.0, &error));
    CHECK(error == "cannot write \"" + path + "\": the image is empty (4 x 0 pixels)");

    CHECK_FALSE(mc::writePng(path, Image(1, 1), std::nan(""), &error));
    CHECK_THAT(error, Catch::Contains("exposure nan is out of range"));
    CHECK_FALSE(mc::writePng(path, Image(1, 1), 2000.0, &error));
    CHECK_THAT(error, Catch::Contains("exposure 2000 is out of range"));
    CHECK_FALSE(fs::exists(path));

    const std::string nowhere = dir.file("missing_folder/out.png");
    CHECK_FALSE(mc::writePng(nowhere, Image(1, 1), 0.0, &error));
    CHECK_THAT(error, Catch::StartsWith("cannot write \"" + nowhere + "\": cannot create"));
    CHECK(mc::writePng(path, Image(1, 1), 0.0, nullptr)); // a null error pointer is allowed
}

TEST_CASE("relativeMse is tev's (x - ref)^2 / (ref^2 + 0.01), averaged over pixels and channels",
          "[image]") {
    mc::Image ref(2, 1), x(2, 1);
    ref.set(0, 0, mc::Vec3(1.0, 0.0, 0.5));
    ref.set(1, 0, mc::Vec3(0.0));
    x.set(0, 0, mc::Vec3(1.5, 0.1, 0.5));
    x.set(1, 0, mc::Vec3(0.0));
    const double expected = (0.25 / 1.01 + 0.01 / 0.01 + 0.0) / 6.0;
    CHECK(mc::relativeMse(x, ref) == Approx(expected).epsilon(1e-6));
    CHECK(mc::relativeMse(ref, ref) == 0.0);
}
