// mc/bitmap_font.h: the built-in 5 × 7 font and the titles drawn with it on the labs' panels.

#include "mc/bitmap_font.h"
#include "mclab_catch.h"

#include <algorithm>
#include <cstdlib>
#include <set>
#include <stdexcept>
#include <vector>

namespace {

std::vector<std::uint8_t> glyph(char c) {
    std::vector<std::uint8_t> rows;
    for (int r = 0; r < mc::kGlyphRows; ++r)
        rows.push_back(mc::glyphRow(c, r));
    return rows;
}

int inkPixels(const mc::Image& image, const mc::Vec3& ink) {
    int n = 0;
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x)
            n += image.at(x, y) == ink;
    return n;
}

int bitsOf(char c) {
    int n = 0;
    for (std::uint8_t row : glyph(c))
        for (int b = 0; b < mc::kGlyphColumns; ++b)
            n += (row >> b) & 1;
    return n;
}

} // namespace

TEST_CASE("bitmap font: every printable character has a glyph of its own", "[bitmap_font]") {
    std::set<std::vector<std::uint8_t>> seen;
    for (char c = ' '; c <= '~'; ++c) {
        INFO("character '" << c << "'");
        const std::vector<std::uint8_t> g = glyph(c);
        for (std::uint8_t row : g)
            CHECK(row < (1u << mc::kGlyphColumns));
        CHECK((bitsOf(c) == 0) == (c == ' '));
        CHECK(seen.insert(g).second); // no two characters look the same
    }
    CHECK(seen.size() == 95);
}

TEST_CASE("bitmap font: a byte outside printable ASCII draws as '?'", "[bitmap_font]") {
    CHECK(glyph('\t') == glyph('?'));
    CHECK(glyph('\n') == glyph('?'));
    CHECK(glyph(char(0xC3)) == glyph('?'));
    CHECK(glyph(char(127)) == glyph('?'));
    CHECK_THROWS_AS(mc::glyphRow('A', mc::kGlyphRows), std::invalid_argument);
}

TEST_CASE("bitmap font: text sizes", "[bitmap_font]") {
    CHECK(mc::textWidth("", 2) == 0);
    CHECK(mc::textWidth("A", 1) == 5);
    CHECK(mc::textWidth("AB", 1) == 11);
    CHECK(mc::textWidth("polar", 3) == (6 * 5 - 1) * 3);
    CHECK(mc::textHeight(2) == 18);
    CHECK_THROWS_AS(mc::textWidth("A", 0), std::invalid_argument);
    CHECK_THROWS_AS(mc::textHeight(-1), std::invalid_argument);
}

TEST_CASE("bitmap font: drawText sets the glyph's pixels, scaled, and nothing else",
          "[bitmap_font]") {
    const mc::Vec3 ink(1.0, 0.0, 0.0);
    mc::Image image(40, 30, mc::Vec3(0.5));
    mc::drawText(image, 3, 4, "A", ink, 2);
    CHECK(inkPixels(image, ink) == 4 * bitsOf('A'));
    // 'A' starts ".###.": its top row has ink in columns 1-3, scaled by 2 from x = 3.
    CHECK(image.at(3, 4) == mc::Vec3(0.5));
    CHECK(image.at(5, 4) == ink);
    CHECK(image.at(10, 5) == ink);
    CHECK(image.at(11, 4) == mc::Vec3(0.5));
    // Nothing drawn outside the glyph's 10 × 18 block.
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x)
            if (x < 3 || x >= 13 || y < 4 || y >= 22) CHECK(image.at(x, y) == mc::Vec3(0.5));
    CHECK_THROWS_AS(mc::drawText(image, 0, 0, "A", ink, 0), std::invalid_argument);
}

TEST_CASE("bitmap font: text over the image's edges is clipped", "[bitmap_font]") {
    const mc::Vec3 ink(1.0);
    mc::Image image(8, 8);
    mc::drawText(image, -3, -2, "WW", ink, 1);
    mc::drawText(image, 6, 5, "M", ink, 3);
    mc::drawText(image, 100, 100, "far away", ink, 2);
    mc::drawText(image, -1000, 0, "left of it", ink, 2);
    CHECK(inkPixels(image, ink) > 0);
    CHECK(inkPixels(image, ink) < 64);
}

TEST_CASE("bitmap font: withTitle puts the panel under a strip with the text centred",
          "[bitmap_font]") {
    const mc::Vec3 background(1.0), ink(0.0), fill(0.25, 0.5, 0.75);
    const mc::Image panel(101, 20, fill);
    const mc::Image titled = mc::withTitle(panel, "polar", 2, ink, background, 6);
    REQUIRE(titled.width() == 101);
    REQUIRE(titled.height() == 20 + 18 + 12);
    for (int x = 0; x < 101; ++x) {
        CHECK(titled.at(x, 30) == fill);
        CHECK(titled.at(x, 49) == fill);
    }
    CHECK(inkPixels(titled, ink) ==
          4 * (bitsOf('p') + bitsOf('o') + bitsOf('l') + bitsOf('a') + bitsOf('r')));
    // The ink's bounding box is centred, within a pixel, and inside the strip.
    int left = 1000, right = -1, top = 1000, bottom = -1;
    for (int y = 0; y < titled.height(); ++y)
        for (int x = 0; x < titled.width(); ++x)
            if (titled.at(x, y) == ink) {
                left = std::min(left, x);
                right = std::max(right, x);
                top = std::min(top, y);
                bottom = std::max(bottom, y);
            }
    CHECK(std::abs(left - (100 - right)) <= 1);
    CHECK(top >= 6);
    CHECK(bottom < 6 + 18);
    // Equal panels with titles of one scale stay of one height, whatever the text.
    CHECK(mc::withTitle(panel, "", 2).height() ==
          mc::withTitle(panel, "a much longer title", 2).height());
    CHECK_THROWS_AS(mc::withTitle(panel, "x", 2, ink, background, -1), std::invalid_argument);
}
