#include "mc/point_plot.h"
#include "mclab_catch.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace {

const mc::Vec3 kWhite(1.0), kInk(0.0, 0.0, 0.0);

bool isWhite(const mc::Image& image, int x, int y) {
    return image.at(x, y) == kWhite;
}

int inkedPixels(const mc::Image& image) {
    int n = 0;
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x)
            n += isWhite(image, x, y) ? 0 : 1;
    return n;
}

} // namespace

TEST_CASE("PointPlot maps the rectangle into the margin, y up, same scale on both axes",
          "[point_plot]") {
    // 100 × 60 pixels, margin 10: 80 × 40 free. The rectangle [-1, 1] × [-1, 1] fits at 20
    // pixels a unit, centred: x in [30, 70], y in [10, 50].
    mc::PointPlot plot(100, 60, {-1.0, -1.0}, {1.0, 1.0}, 10);
    CHECK(plot.scale() == Approx(20.0));
    CHECK(plot.toPixel({0.0, 0.0}).x == Approx(50.0));
    CHECK(plot.toPixel({0.0, 0.0}).y == Approx(30.0));
    CHECK(plot.toPixel({-1.0, 1.0}).x == Approx(30.0)); // top left of the plane ...
    CHECK(plot.toPixel({-1.0, 1.0}).y == Approx(10.0)); // ... is near the image's top
    CHECK(plot.toPixel({1.0, -1.0}).x == Approx(70.0));
    CHECK(plot.toPixel({1.0, -1.0}).y == Approx(50.0));
    CHECK(plot.image().width() == 100);
    CHECK(plot.image().height() == 60);
    CHECK(inkedPixels(plot.image()) == 0);
}

TEST_CASE("PointPlot rejects sizes and rectangles it cannot draw", "[point_plot]") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_AS(mc::PointPlot(0, 10, {0, 0}, {1, 1}), std::invalid_argument);
    CHECK_THROWS_AS(mc::PointPlot(10, -1, {0, 0}, {1, 1}), std::invalid_argument);
    CHECK_THROWS_AS(mc::PointPlot(10, 10, {0, 0}, {0, 1}), std::invalid_argument);
    CHECK_THROWS_AS(mc::PointPlot(10, 10, {1, 0}, {0, 1}), std::invalid_argument);
    CHECK_THROWS_AS(mc::PointPlot(10, 10, {0, nan}, {1, 1}), std::invalid_argument);
    CHECK_THROWS_AS(mc::PointPlot(10, 10, {0, 0}, {1, 1}, 5), std::invalid_argument);
    CHECK_THROWS_AS(mc::PointPlot(10, 10, {0, 0}, {1, 1}, -1), std::invalid_argument);
    CHECK_NOTHROW(mc::PointPlot(1, 1, {0, 0}, {1e-6, 1e6}, 0));
}

TEST_CASE("A dot covers the pixels within its radius and blends its edge", "[point_plot]") {
    mc::PointPlot plot(40, 40, {0.0, 0.0}, {40.0, 40.0}, 0); // one unit a pixel
    // Centre at image (20, 20): pixel corners meet there; radius 3.
    plot.dot({20.0, 20.0}, 3.0, kInk);
    const mc::Image& im = plot.image();
    CHECK(im.at(19, 19) == kInk); // centre distance 0.71: fully inside
    CHECK(im.at(20, 20) == kInk);
    CHECK(isWhite(im, 25, 20)); // centre distance 5.5: outside
    CHECK(isWhite(im, 0, 0));
    // Pixel (22, 19): centre (22.5, 19.5), distance √6.5 = 2.55 from the dot's centre:
    // coverage 3 + 0.5 - √6.5, so white shows through by the rest.
    CHECK(im.at(22, 19).x == Approx(1.0 - (3.5 - std::sqrt(6.5))).margin(1e-6));
    // About π·3² = 28 pixels of ink, counting the partly covered edge.
    CHECK(inkedPixels(im) >= 28);
    CHECK(inkedPixels(im) <= 50);
}

TEST_CASE("Drawing blends over what is there in linear RGB", "[point_plot]") {
    mc::PointPlot plot(10, 10, {0.0, 0.0}, {10.0, 10.0}, 0, mc::Vec3(0.0));
    plot.dot({5.0, 5.0}, 2.0, mc::Vec3(1.0, 0.5, 0.25));
    CHECK(plot.image().at(4, 4) == mc::Vec3(1.0, 0.5, 0.25));
    plot.setPixel({4.5, 5.5}, mc::Vec3(0.0, 1.0, 0.0)); // plane (4.5, 5.5) is pixel (4, 4)
    CHECK(plot.image().at(4, 4) == mc::Vec3(0.0, 1.0, 0.0));
}

TEST_CASE("Shapes outside the image, non-finite points and bad sizes draw nothing",
          "[point_plot]") {
    const double inf = std::numeric_limits<double>::infinity();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    mc::PointPlot plot(20, 20, {-1.0, -1.0}, {1.0, 1.0}, 2);
    plot.dot({5.0, 5.0}, 2.0, kInk);
    plot.dot({-1e300, 1e300}, 2.0, kInk); // must not overflow an int
    plot.dot({nan, 0.0}, 2.0, kInk);
    plot.dot({0.0, inf}, 2.0, kInk);
    plot.dot({0.0, 0.0}, 0.0, kInk);
    plot.dot({0.0, 0.0}, -1.0, kInk);
    plot.dot({0.0, 0.0}, nan, kInk);
    plot.segment({nan, 0.0}, {0.5, 0.5}, 1.0, kInk);
    plot.segment({0.0, 0.0}, {0.5, 0.5}, inf, kInk);
    plot.circle({0.0, 0.0}, nan, 1.0, kInk);
    plot.circle({0.0, 0.0}, 0.5, 0.0, kInk);
    plot.setPixel({nan, nan}, kInk);
    plot.setPixel({1e300, 0.0}, kInk);
    plot.setPixel({-2.0, 0.0}, kInk);
    CHECK(inkedPixels(plot.image()) == 0);
    CHECK_FALSE(mc::findNonFinite(plot.image()).has_value());
}

TEST_CASE("A dot on the image's border is clipped, not dropped", "[point_plot]") {
    mc::PointPlot plot(20, 20, {0.0, 0.0}, {20.0, 20.0}, 0);
    plot.dot({0.0, 0.0}, 3.0, kInk); // the bottom-left corner: a quarter disc is inside
    CHECK(plot.image().at(0, 19) == kInk);
    CHECK(isWhite(plot.image(), 10, 10));
    CHECK(inkedPixels(plot.image()) >= 7);
    CHECK(inkedPixels(plot.image()) <= 16);
}

TEST_CASE("A segment inks the pixels along it and none beside it", "[point_plot]") {
    mc::PointPlot plot(30, 30, {0.0, 0.0}, {30.0, 30.0}, 0);
    plot.segment({5.0, 15.0}, {25.0, 15.0}, 2.0, kInk); // image row boundary y = 15
    const mc::Image& im = plot.image();
    for (int x = 5; x < 25; ++x) {
        CHECK(im.at(x, 14) == kInk); // centre 0.5 from the line, inside the half width 1
        CHECK(im.at(x, 15) == kInk);
        CHECK(isWhite(im, x, 12));
        CHECK(isWhite(im, x, 17));
    }
    CHECK(isWhite(im, 1, 14)); // beyond the round end
    CHECK(isWhite(im, 28, 14));
    // A zero-length segment is a dot.
    mc::PointPlot point(10, 10, {0.0, 0.0}, {10.0, 10.0}, 0);
    point.segment({5.0, 5.0}, {5.0, 5.0}, 3.0, kInk);
    CHECK(point.image().at(4, 4) == kInk);
}

TEST_CASE("A circle inks its outline, not its inside", "[point_plot]") {
    mc::PointPlot plot(50, 50, {-1.0, -1.0}, {1.0, 1.0}, 5); // 20 pixels a unit
    plot.circle({0.0, 0.0}, 1.0, 1.5, kInk);
    const mc::Image& im = plot.image();
    CHECK(isWhite(im, 25, 25)); // the centre
    CHECK(isWhite(im, 25, 15)); // half way out
    CHECK(isWhite(im, 1, 1));   // the corner, outside
    // The rightmost point (45, 25) of the circle lies on pixel corners of (44, 24) and (44, 25).
    CHECK(im.at(44, 24).x < 0.5);
    CHECK(im.at(44, 25).x < 0.5);
    CHECK(im.at(5, 25).x < 0.5); // and the leftmost
}

TEST_CASE("sideBySide joins panels left to right with a gap", "[point_plot]") {
    mc::Image a(3, 2, mc::Vec3(0.1)), b(4, 2, mc::Vec3(0.2));
    mc::Image joined = mc::sideBySide({a, b}, 2, mc::Vec3(1.0));
    REQUIRE(joined.width() == 9);
    REQUIRE(joined.height() == 2);
    CHECK(joined.at(2, 1) == a.at(0, 0));
    CHECK(joined.at(3, 0) == mc::Vec3(1.0)); // gap
    CHECK(joined.at(4, 1) == mc::Vec3(1.0));
    CHECK(joined.at(5, 0) == b.at(0, 0));
    CHECK(joined.at(8, 1) == b.at(0, 0));
    CHECK(mc::sideBySide({}, 2).empty());
    CHECK(mc::sideBySide({a}, 0).width() == 3);
    CHECK_THROWS_AS(mc::sideBySide({a, mc::Image(3, 3)}, 1), std::invalid_argument);
    CHECK_THROWS_AS(mc::sideBySide({a, b}, -1), std::invalid_argument);
}
