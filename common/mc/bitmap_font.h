// A built-in 5 × 7 bitmap font for printable ASCII, and text drawn with it into an mc::Image: the
// labels on the panels of the labs' pictures, with no font library or font file to find.
//
// The contract:
// - Glyphs cover ' ' (32) to '~' (126); any other byte (a tab, a newline, UTF-8) draws as '?'.
// - A glyph is 5 columns × 9 rows of font pixels: capitals, digits and the body of lowercase
//   letters in rows 0-6, the descenders of g, j, p, q, y in rows 7-8. Characters advance by 6
//   columns (one of space). At `scale` each font pixel is a scale × scale block of image pixels,
//   so a line of n characters is textWidth = (6n − 1)·scale pixels wide (0 for n = 0) and
//   textHeight = 9·scale tall.
// - drawText sets the glyphs' pixels to the colour (no blending, no antialiasing: pixel-exact)
//   and leaves all others alone; text partly or wholly outside the image is clipped.
// - scale ≥ 1, else std::invalid_argument.
#pragma once

#include "mc/image.h"
#include "mc/math.h"

#include <cstdint>
#include <string>

namespace mc {

constexpr int kGlyphColumns = 5;
constexpr int kGlyphRows = 9;    ///< 7 above the baseline, 2 for descenders
constexpr int kGlyphAdvance = 6; ///< font pixels from one character to the next

/// Row `row` (0 at the top, 0 ≤ row < kGlyphRows) of c's glyph: bit 4 is the leftmost column.
std::uint8_t glyphRow(char c, int row);

int textWidth(const std::string& text, int scale);
int textHeight(int scale);

/// Draw `text` in one line with its top-left corner at image pixel (x, y).
void drawText(Image& image, int x, int y, const std::string& text, const Vec3& color, int scale);

/// `panel` with a title strip of `background` added above it, `text` centred in it (clipped at
/// the panel's sides when wider), the strip textHeight(scale) + 2·padding pixels tall. Panels
/// of one height with titles of one scale and padding stay of one height (mc::sideBySide).
Image withTitle(const Image& panel, const std::string& text, int scale = 2,
                const Vec3& ink = Vec3(0.0), const Vec3& background = Vec3(1.0),
                int paddingPixels = 6);

} // namespace mc
