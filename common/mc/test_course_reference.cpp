// mc/course_reference.h: the course's stored reference images of the lab programs (their
// 16-bit log encoding, its precision, the checks of the reader, the lookup a lab program makes),
// and mc/compare_figure.h: the comparison figure the programs write beside them.

#include "mc/bitmap_font.h"
#include "mc/compare_figure.h"
#include "mc/course_reference.h"
#include "mc/lab_reference.h"
#include "mclab_catch.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>

namespace fs = std::filesystem;
using mc::Image;
using mc::Vec3;

namespace {

struct TempDir {
    fs::path path;
    TempDir() {
        std::random_device rd;
        path = fs::temp_directory_path() /
               ("mclab_test_course_ref_" + std::to_string(rd()) + "_" + std::to_string(rd()));
        fs::create_directories(path);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
    std::string file(const std::string& name) const { return (path / name).string(); }
};

std::string readBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void writeBytes(const std::string& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), std::streamsize(bytes.size()));
    REQUIRE(out.good());
}

// Radiance over many stops, a black pixel and a light far brighter than the rest.
Image testImage(int w, int h) {
    Image im(w, h);
    std::mt19937 gen(7);
    std::uniform_real_distribution<double> stops(-18.0, 12.0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            im.set(x, y, Vec3(std::exp2(stops(gen)), std::exp2(stops(gen)), std::exp2(stops(gen))));
    im.set(0, 0, Vec3(0.0));
    im.set(1, 0, Vec3(3200.0, 0.0, 1e-5));
    return im;
}

mc::CourseReference reference(const Image& image) {
    mc::CourseReference r;
    r.image = image;
    r.spp = 4096;
    r.seed = 1;
    r.sceneHash = 0x0123456789abcdefULL;
    r.producedBy = "test";
    return r;
}

} // namespace

TEST_CASE("course reference: round trip within the stated precision", "[course_reference]") {
    TempDir dir;
    const Image im = testImage(37, 23);
    const std::string path = dir.file("r.mcref");
    std::string error;
    REQUIRE(mc::writeCourseReference(path, reference(im), &error));
    mc::CourseReference back;
    REQUIRE(mc::readCourseReference(path, back, &error));
    CHECK(back.spp == 4096);
    CHECK(back.seed == 1);
    CHECK(back.sceneHash == 0x0123456789abcdefULL);
    CHECK(back.producedBy == "test");
    REQUIRE(back.image.width() == 37);
    REQUIRE(back.image.height() == 23);
    double worst = 0.0;
    for (std::size_t i = 0; i < im.data().size(); ++i) {
        const double v = im.data()[i], b = back.image.data()[i];
        if (v == 0.0)
            CHECK(b == 0.0); // black stays exactly black
        else
            worst = std::fmax(worst, std::fabs(b / v - 1.0));
    }
    // The header promises < 2.2e-4 for a span up to 40 stops; this image spans 36.
    CHECK(worst < 2.2e-4);
    CHECK(worst > 0.0); // it is an encoding, not a copy: the bound above is what is tested
    CHECK(mc::relativeMse(back.image, im) < 5e-8);
}

TEST_CASE("course reference: a constant image and an all-black one", "[course_reference]") {
    TempDir dir;
    for (double value : {0.0, 0.37}) {
        const std::string path = dir.file("c.mcref");
        std::string error;
        REQUIRE(mc::writeCourseReference(path, reference(Image(4, 3, Vec3(value))), &error));
        mc::CourseReference back;
        REQUIRE(mc::readCourseReference(path, back, &error));
        for (float v : back.image.data())
            CHECK(std::fabs(v - value) <= 2.2e-4 * value);
    }
}

TEST_CASE("course reference: the writer refuses what is not radiance", "[course_reference]") {
    TempDir dir;
    const std::string path = dir.file("bad.mcref");
    std::string error;
    for (double bad : {std::nan(""), HUGE_VAL, -1.0}) {
        Image im(3, 2, Vec3(1.0));
        im.set(2, 1, Vec3(1.0, bad, 1.0));
        error.clear();
        CHECK_FALSE(mc::writeCourseReference(path, reference(im), &error));
        CHECK(error.find("pixel (2, 1)") != std::string::npos);
        CHECK_FALSE(fs::exists(path));
    }
    CHECK_FALSE(mc::writeCourseReference(path, reference(Image()), &error));
    mc::CourseReference r = reference(Image(2, 2));
    r.spp = 0;
    CHECK_FALSE(mc::writeCourseReference(path, r, &error));
    r.spp = 1;
    r.producedBy = "two\nlines";
    CHECK_FALSE(mc::writeCourseReference(path, r, &error));
    CHECK_FALSE(fs::exists(path));
}

TEST_CASE("course reference: the reader refuses damaged files", "[course_reference]") {
    TempDir dir;
    const std::string good = dir.file("good.mcref");
    std::string error;
    REQUIRE(mc::writeCourseReference(good, reference(testImage(16, 8)), &error));
    const std::string bytes = readBytes(good);
    const std::size_t data = bytes.find("\nend\n") + 5;

    auto refused = [&](const std::string& damaged, const std::string& expected) {
        const std::string path = dir.file("damaged.mcref");
        writeBytes(path, damaged);
        mc::CourseReference r;
        r.spp = 99;
        std::string why;
        const bool ok = mc::readCourseReference(path, r, &why);
        CHECK_FALSE(ok);
        CHECK(r.spp == 99); // left unchanged
        CHECK(why.find(path) != std::string::npos);
        INFO(why);
        CHECK(why.find(expected) != std::string::npos);
    };
    refused("P6\n16 8\n", "not a course reference");
    refused(bytes.substr(0, data - 4), "no \"end\" line");
    refused(bytes.substr(0, data + (bytes.size() - data) / 2), "pixel data");
    std::string header = bytes;
    header.replace(header.find("width 16"), 8, "width 0x");
    refused(header, "not a valid number");
    header = bytes;
    header.replace(header.find("width 16"), 8, "width 17");
    refused(header, "values; a 17x8 RGB image has 408");
    header = bytes;
    header.replace(header.find("spp 4096"), 8, "spp 0000");
    refused(header, "spp must be at least 1");
    header = bytes;
    header.replace(header.find("seed 1"), 6, "sead 1");
    refused(header, "unknown header field");
    mc::CourseReference r;
    CHECK_FALSE(mc::readCourseReference(dir.file("missing.mcref"), r, &error));
    CHECK(error.find("no such file") != std::string::npos);
}

TEST_CASE("course reference: lookup by scene, resolution and seed, stale scenes refused",
          "[course_reference]") {
    TempDir dir;
    const std::string root = dir.path.string();
    fs::create_directories(dir.path / "scenes");
    const std::string scene = "{\"name\": \"s\"}\n";
    writeBytes(root + "/scenes/s.json", scene);
    CHECK(mc::courseReferencePath(root, "05_sphere_light", "s", 160, 120, 1) ==
          root + "/autograder/references/course/05_sphere_light/s_160x120_seed1.mcref");
    mc::CourseReference r = reference(testImage(8, 6));
    r.sceneHash = mc::sceneTextHash(scene);
    std::string error, why;
    REQUIRE(
        mc::writeCourseReference(mc::courseReferencePath(root, "lab", "s", 8, 6, 1), r, &error));
    auto found = mc::findCourseReference(root, "lab", "s", 8, 6, 1, &why);
    REQUIRE(found);
    CHECK(found->image.width() == 8);
    // Another seed, resolution or scene: none, and why.
    CHECK_FALSE(mc::findCourseReference(root, "lab", "s", 8, 6, 2, &why));
    CHECK(why.find("seed 2") != std::string::npos);
    CHECK_FALSE(mc::findCourseReference(root, "lab", "s", 16, 12, 1, &why));
    CHECK(why.find("16x12") != std::string::npos);
    // A CRLF checkout of the same scene is the same scene; an edited scene is not.
    writeBytes(root + "/scenes/s.json", "{\"name\": \"s\"}\r\n");
    CHECK(mc::findCourseReference(root, "lab", "s", 8, 6, 1, &why));
    writeBytes(root + "/scenes/s.json", "{\"name\": \"t\"}\n");
    CHECK_FALSE(mc::findCourseReference(root, "lab", "s", 8, 6, 1, &why));
    CHECK(why.find("another version") != std::string::npos);
}

TEST_CASE("course reference: the command-line flags are taken off argv", "[course_reference]") {
    std::string a0 = "prog", a1 = "--quick", a2 = "--check-course-references", a3 = "/root",
                a4 = "--out", a5 = "dir";
    char* argv[] = {a0.data(), a1.data(), a2.data(), a3.data(), a4.data(), a5.data(), nullptr};
    int argc = 6;
    const mc::CourseReferenceCommand c = mc::takeCourseReferenceCommand(argc, argv);
    CHECK(c.kind == mc::CourseReferenceCommand::Kind::Check);
    CHECK(c.root == "/root");
    REQUIRE(argc == 4);
    CHECK(std::string(argv[1]) == "--quick");
    CHECK(std::string(argv[2]) == "--out");
    CHECK(argv[4] == nullptr);
}

TEST_CASE("course reference: the check passes the same render and fails another",
          "[course_reference]") {
    TempDir dir;
    const std::string root = dir.path.string();
    fs::create_directories(dir.path / "scenes");
    writeBytes(root + "/scenes/s.json", "{}\n");
    const Image im = testImage(12, 9);
    Image darker = im;
    for (float& v : darker.data())
        v *= 0.9f;
    mc::CourseReferenceTask task{"lab", "s", 12, 9, 1, 64, "test", [&] { return im; }};
    mc::CourseReferenceCommand write{mc::CourseReferenceCommand::Kind::Write, root};
    mc::CourseReferenceCommand check{mc::CourseReferenceCommand::Kind::Check, root};
    // Nothing stored yet: the check fails.
    CHECK(mc::runCourseReferenceCommand(check, {task}, root) == 1);
    CHECK(mc::runCourseReferenceCommand(write, {task}, root) == 0);
    CHECK(mc::runCourseReferenceCommand(check, {task}, root) == 0);
    task.render = [&] { return darker; };
    CHECK(mc::runCourseReferenceCommand(check, {task}, root) == 1);
    task.render = [&] { return im; };
    task.spp = 128; // stale: made at another sample count
    CHECK(mc::runCourseReferenceCommand(check, {task}, root) == 1);
}

TEST_CASE("comparison figure: signed difference colours and scale", "[compare_figure]") {
    Image ref(3, 1, Vec3(1.0)), im(3, 1, Vec3(1.0));
    im.set(0, 0, Vec3(2.0));                    // brighter: red
    im.set(1, 0, Vec3(0.99));                   // slightly darker: pale blue
    im.set(2, 0, Vec3(std::nan(""), 1.0, 1.0)); // NaN: magenta
    std::size_t bad = 0;
    const Image d = mc::signedDifferenceMap(im, ref, 0.25, &bad);
    CHECK(bad == 1);
    CHECK(d.at(0, 0) == Vec3(1.0, 0.0, 0.0));
    CHECK(d.at(1, 0).z == 1.0);
    CHECK(d.at(1, 0).x < 1.0);
    CHECK(d.at(1, 0).x > 0.9);
    CHECK(d.at(2, 0) == Vec3(1.0, 0.0, 1.0));
    CHECK(mc::relativeDifference(Vec3(2.0), Vec3(1.0)) == Approx(1.0 / std::sqrt(1.01)));
    CHECK(std::isnan(mc::relativeDifference(Vec3(HUGE_VAL), Vec3(1.0))));
    CHECK_THROWS_AS(mc::signedDifferenceMap(im, Image(2, 1), 0.25), std::invalid_argument);
    CHECK_THROWS_AS(mc::signedDifferenceMap(im, ref, 0.0), std::invalid_argument);
    CHECK_THROWS_AS(mc::signedDifferenceMap(im, ref, std::nan("")), std::invalid_argument);
    CHECK(mc::scaleLabel(0.25) == "0.25");
    CHECK(mc::scaleLabel(1.0) == "1");
}

TEST_CASE("comparison figure: full size, three titled panels a row, no NaN", "[compare_figure]") {
    Image ref(160, 120, Vec3(0.5)), im(160, 120, Vec3(0.5));
    im.set(3, 4, Vec3(HUGE_VAL));
    mc::ComparisonFigure f;
    f.rows.push_back({im, "yours: cone", "16 samples"});
    f.rows.push_back({ref, "yours: area", "16 samples"});
    f.reference = ref;
    f.referenceTitle = "course reference";
    f.referenceSubtitle = "1024 cone samples";
    std::size_t bad = 0;
    const Image fig = mc::renderComparison(f, &bad);
    CHECK(bad == 2); // the Inf pixel, and its difference
    // 160 pixels are upscaled twice to 320; three panels and two 6-pixel gaps.
    CHECK(fig.width() == 3 * 320 + 2 * 6);
    const int title = 2 * (mc::textHeight(2) + 2 * 4);
    CHECK(fig.height() == 2 * (240 + title) + 6);
    for (float v : fig.data()) {
        REQUIRE(std::isfinite(v));
        REQUIRE(v >= 0.0f);
        REQUIRE(v <= 1.0f);
    }
    // Full size: the reference's pixels are there, each a 2 x 2 block, below its titles.
    CHECK(fig.at(320 + 6 + 10, title + 10) == Vec3(0.5f));
    // A panel 320 wide or more is not scaled at all.
    mc::ComparisonFigure g = f;
    g.rows.resize(1);
    g.rows[0].image = Image(400, 10, Vec3(0.25));
    g.reference = Image(400, 10, Vec3(0.25));
    CHECK(mc::renderComparison(g).width() == 3 * 400 + 2 * 6);
    g.rows[0].image = Image(399, 10);
    CHECK_THROWS_AS(mc::renderComparison(g), std::invalid_argument);
    g.rows.clear();
    CHECK_THROWS_AS(mc::renderComparison(g), std::invalid_argument);
}
