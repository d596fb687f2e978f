#include "mc/point_plot.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mc {

namespace {

bool finite(Vec2 p) {
    return std::isfinite(p.x) && std::isfinite(p.y);
}

bool validSize(double s) {
    return std::isfinite(s) && s > 0.0;
}

/// Coverage of a pixel whose centre is `distance` inside (positive) or outside (negative) a
/// shape's edge: a one-pixel linear ramp.
double coverage(double inside) {
    return std::clamp(inside + 0.5, 0.0, 1.0);
}

/// Distance from p to the segment [a, b].
double distanceToSegment(Vec2 p, Vec2 a, Vec2 b) {
    Vec2 d = b - a;
    double len2 = glm::dot(d, d);
    double t = len2 > 0.0 ? std::clamp(glm::dot(p - a, d) / len2, 0.0, 1.0) : 0.0;
    return glm::length(p - (a + t * d));
}

} // namespace

PointPlot::PointPlot(int width, int height, Vec2 lo, Vec2 hi, int marginPixels,
                     const Vec3& background) {
    if (width < 1 || height < 1)
        throw std::invalid_argument("PointPlot: width and height must be at least 1");
    if (!finite(lo) || !finite(hi) || !(lo.x < hi.x) || !(lo.y < hi.y))
        throw std::invalid_argument("PointPlot: the rectangle needs finite lo < hi on both axes");
    if (marginPixels < 0 || 2 * marginPixels >= std::min(width, height))
        throw std::invalid_argument("PointPlot: the margin leaves no room for the drawing");
    image_ = Image(width, height, background);
    const double w = width - 2.0 * marginPixels, h = height - 2.0 * marginPixels;
    scale_ = std::min(w / (hi.x - lo.x), h / (hi.y - lo.y));
    lo_ = lo;
    // Centre the scaled rectangle; the plane's y axis points up, the image's down.
    origin_.x = 0.5 * (width - scale_ * (hi.x - lo.x));
    origin_.y = 0.5 * (height + scale_ * (hi.y - lo.y));
}

Vec2 PointPlot::toPixel(Vec2 p) const {
    return {origin_.x + scale_ * (p.x - lo_.x), origin_.y - scale_ * (p.y - lo_.y)};
}

void PointPlot::blend(int x, int y, double c, const Vec3& color) {
    if (c <= 0.0) return;
    image_.set(x, y, image_.at(x, y) * (1.0 - c) + color * c);
}

template <class F>
void PointPlot::forPixelsIn(Vec2 lo, Vec2 hi, const F& visit) {
    // Clamp in double before converting: a point at 1e300 must not overflow an int.
    auto first = [](double v, int n) {
        return int(std::clamp(std::ceil(v - 0.5), 0.0, double(n)));
    };
    auto last = [](double v, int n) {
        return int(std::clamp(std::floor(v - 0.5), -1.0, double(n - 1)));
    };
    const int x0 = first(lo.x, image_.width()), x1 = last(hi.x, image_.width());
    const int y0 = first(lo.y, image_.height()), y1 = last(hi.y, image_.height());
    for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x)
            visit(x, y, Vec2(x + 0.5, y + 0.5));
}

void PointPlot::dot(Vec2 p, double radiusPixels, const Vec3& color) {
    if (!finite(p) || !validSize(radiusPixels)) return;
    const Vec2 c = toPixel(p), reach(radiusPixels + 1.0);
    forPixelsIn(c - reach, c + reach, [&](int x, int y, Vec2 centre) {
        blend(x, y, coverage(radiusPixels - glm::length(centre - c)), color);
    });
}

void PointPlot::segment(Vec2 a, Vec2 b, double widthPixels, const Vec3& color) {
    if (!finite(a) || !finite(b) || !validSize(widthPixels)) return;
    const Vec2 pa = toPixel(a), pb = toPixel(b), reach(0.5 * widthPixels + 1.0);
    forPixelsIn(glm::min(pa, pb) - reach, glm::max(pa, pb) + reach, [&](int x, int y, Vec2 centre) {
        double d = distanceToSegment(centre, pa, pb);
        blend(x, y, coverage(0.5 * widthPixels - d), color);
    });
}

void PointPlot::circle(Vec2 centre, double radius, double widthPixels, const Vec3& color) {
    if (!finite(centre) || !validSize(radius) || !validSize(widthPixels)) return;
    const Vec2 c = toPixel(centre);
    const double r = radius * scale_;
    const Vec2 reach(r + 0.5 * widthPixels + 1.0);
    forPixelsIn(c - reach, c + reach, [&](int x, int y, Vec2 p) {
        double d = std::fabs(glm::length(p - c) - r);
        blend(x, y, coverage(0.5 * widthPixels - d), color);
    });
}

void PointPlot::setPixel(Vec2 p, const Vec3& color) {
    if (!finite(p)) return;
    const Vec2 q = toPixel(p);
    if (q.x >= 0.0 && q.y >= 0.0 && q.x < image_.width() && q.y < image_.height())
        image_.set(int(q.x), int(q.y), color);
}

Image sideBySide(const std::vector<Image>& panels, int gapPixels, const Vec3& background) {
    if (panels.empty()) return Image();
    if (gapPixels < 0) throw std::invalid_argument("sideBySide: gapPixels must be at least 0");
    const int height = panels.front().height();
    int width = gapPixels * int(panels.size() - 1);
    for (const Image& p : panels) {
        if (p.height() != height)
            throw std::invalid_argument("sideBySide: the panels must have the same height");
        width += p.width();
    }
    Image out(width, height, background);
    int left = 0;
    for (const Image& p : panels) {
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < p.width(); ++x)
                out.set(left + x, y, p.at(x, y));
        left += p.width() + gapPixels;
    }
    return out;
}

} // namespace mc
