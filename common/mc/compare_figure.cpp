#include "mc/compare_figure.h"

#include "mc/bitmap_font.h"
#include "mc/point_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace mc {

namespace {

constexpr int kTitleScale = 2;
constexpr int kTitlePadding = 4;
constexpr int kGap = 6;
const Vec3 kMagenta(1.0, 0.0, 1.0);
const Vec3 kWhite(1.0);
const Vec3 kInk(0.0);

bool finite3(const Vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// The ramp's colour at t in [-1, 1]: writePng applies the sRGB curve, so undo it approximately
// (as the grader's z maps do) for an even-looking fade.
Vec3 rampColour(double t) {
    const double a = std::min(1.0, std::fabs(t));
    const double fade = std::pow(1.0 - a, 2.2);
    return t >= 0.0 ? Vec3(1.0, fade, fade) : Vec3(fade, fade, 1.0);
}

void checkScale(double fullScale) {
    if (!(std::isfinite(fullScale) && fullScale > 0.0))
        throw std::invalid_argument("comparison figure: the full scale must be finite and > 0");
}

// A strip of one panel's width: the legend "-S [blue-white-red bar] +S", centred.
Image legendStrip(int width, double fullScale) {
    const std::string lo = "-" + scaleLabel(fullScale), hi = "+" + scaleLabel(fullScale);
    const int h = textHeight(kTitleScale), strip = h + 2 * kTitlePadding;
    Image out(width, strip, kWhite);
    const int space = kGlyphAdvance * kTitleScale;
    const int bar = std::max(8, std::min(120, width - textWidth(lo, kTitleScale) -
                                                  textWidth(hi, kTitleScale) - 2 * space - 8));
    const int total = textWidth(lo, kTitleScale) + space + bar + space + textWidth(hi, kTitleScale);
    int x = (width - total) / 2;
    drawText(out, x, kTitlePadding, lo, kInk, kTitleScale);
    x += textWidth(lo, kTitleScale) + space;
    for (int i = 0; i < bar; ++i) {
        const double t = bar == 1 ? 0.0 : -1.0 + 2.0 * i / double(bar - 1);
        for (int y = kTitlePadding; y < kTitlePadding + h - 2 * kTitleScale; ++y)
            if (x + i >= 0 && x + i < width) out.set(x + i, y + kTitleScale, rampColour(t));
    }
    x += bar + space;
    drawText(out, x, kTitlePadding, hi, kInk, kTitleScale);
    return out;
}

Image above(const Image& top, const Image& bottom) {
    Image out(top.width(), top.height() + bottom.height(), kWhite);
    for (int y = 0; y < top.height(); ++y)
        for (int x = 0; x < top.width(); ++x)
            out.set(x, y, top.at(x, y));
    for (int y = 0; y < bottom.height(); ++y)
        for (int x = 0; x < bottom.width() && x < out.width(); ++x)
            out.set(x, top.height() + y, bottom.at(x, y));
    return out;
}

// Display values clamped to [0, 1], so the figure is a picture and nothing else.
Image clamped(Image image) {
    for (float& v : image.data())
        v = std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : 0.0f;
    return image;
}

} // namespace

double relativeDifference(const Vec3& x, const Vec3& r) {
    if (!finite3(x) || !finite3(r)) return std::nan("");
    double sum = 0.0;
    for (int c = 0; c < 3; ++c)
        sum += (x[c] - r[c]) / std::sqrt(r[c] * r[c] + 0.01);
    return sum / 3.0;
}

Image signedDifferenceMap(const Image& image, const Image& reference, double fullScale,
                          std::size_t* nonFinite) {
    checkScale(fullScale);
    if (image.width() != reference.width() || image.height() != reference.height())
        throw std::invalid_argument("signedDifferenceMap: the images differ in size");
    Image out(image.width(), image.height());
    std::size_t bad = 0;
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x) {
            const double d = relativeDifference(image.at(x, y), reference.at(x, y));
            if (std::isfinite(d))
                out.set(x, y, rampColour(d / fullScale));
            else {
                out.set(x, y, kMagenta);
                ++bad;
            }
        }
    if (nonFinite) *nonFinite = bad;
    return out;
}

Image exposedForDisplay(const Image& image, double exposure) {
    if (!std::isfinite(exposure))
        throw std::invalid_argument("exposedForDisplay: exposure must be finite");
    const double gain = std::exp2(exposure);
    Image out(image.width(), image.height());
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x) {
            const Vec3 v = image.at(x, y) * gain;
            out.set(x, y, finite3(v) ? v : kMagenta);
        }
    return out;
}

Image upscaled(const Image& image, int factor) {
    if (factor < 1) throw std::invalid_argument("upscaled: the factor must be at least 1");
    Image out(image.width() * factor, image.height() * factor);
    for (int y = 0; y < out.height(); ++y)
        for (int x = 0; x < out.width(); ++x)
            out.set(x, y, image.at(x / factor, y / factor));
    return out;
}

std::string scaleLabel(double value) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", value);
    return buf;
}

Image renderComparison(const ComparisonFigure& f, std::size_t* nonFinite) {
    checkScale(f.fullScale);
    if (f.rows.empty()) throw std::invalid_argument("renderComparison: no rows");
    if (f.reference.empty()) throw std::invalid_argument("renderComparison: no reference");
    const int w = f.reference.width(), h = f.reference.height();
    for (const ComparisonFigure::Row& r : f.rows)
        if (r.image.width() != w || r.image.height() != h)
            throw std::invalid_argument("renderComparison: '" + r.title +
                                        "' is not the reference's size");
    const int factor = std::max(1, (kComparisonMinPanelWidth + w - 1) / w);
    auto titled = [&](const Image& panel, const std::string& title, const std::string& subtitle) {
        return withTitle(withTitle(panel, subtitle, kTitleScale, kInk, kWhite, kTitlePadding),
                         title, kTitleScale, kInk, kWhite, kTitlePadding);
    };
    auto countMagenta = [](const Image& im) {
        std::size_t n = 0;
        for (int y = 0; y < im.height(); ++y)
            for (int x = 0; x < im.width(); ++x)
                if (!finite3(im.at(x, y))) ++n;
        return n;
    };
    std::size_t bad = countMagenta(f.reference);
    const Image reference =
        titled(upscaled(clamped(exposedForDisplay(f.reference, f.exposure)), factor),
               f.referenceTitle, f.referenceSubtitle);
    std::vector<Image> rows;
    for (const ComparisonFigure::Row& r : f.rows) {
        bad += countMagenta(r.image);
        std::size_t diffBad = 0;
        const Image diff =
            upscaled(signedDifferenceMap(r.image, f.reference, f.fullScale, &diffBad), factor);
        bad += diffBad;
        const Image diffPanel =
            withTitle(above(legendStrip(diff.width(), f.fullScale), diff), "yours - reference",
                      kTitleScale, kInk, kWhite, kTitlePadding);
        rows.push_back(
            sideBySide({titled(upscaled(clamped(exposedForDisplay(r.image, f.exposure)), factor),
                               r.title, r.subtitle),
                        reference, diffPanel},
                       kGap));
    }
    Image out = rows.front();
    for (std::size_t i = 1; i < rows.size(); ++i)
        out = above(above(out, Image(out.width(), kGap, kWhite)), rows[i]);
    if (nonFinite) *nonFinite = bad;
    return out;
}

} // namespace mc
