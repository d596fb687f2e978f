#include "heatmap_svg.h"

#include "mc/markup.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace mc::grade {

namespace {

constexpr double kPanel = 260.0, kGap = 24.0, kTop = 44.0, kBottom = 46.0, kSide = 12.0;

std::string fmt(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", v);
    return buf;
}

std::string label(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", v);
    return buf;
}

// A perceptually ordered ramp (viridis, five stops), t in [0, 1].
std::string colour(double t) {
    static const double stops[5][3] = {
        {68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
    t = std::clamp(t, 0.0, 1.0) * 4.0;
    const int k = std::min(3, int(t));
    const double f = t - k;
    char buf[16];
    int c[3];
    for (int i = 0; i < 3; ++i)
        c[i] = int(std::lround(stops[k][i] + f * (stops[k + 1][i] - stops[k][i])));
    std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c[0], c[1], c[2]);
    return buf;
}

} // namespace

std::vector<Vec2> unitCircleOutline(int sides) {
    std::vector<Vec2> out;
    for (int k = 0; k < sides; ++k)
        out.push_back({std::cos(kTwoPi * k / sides), std::sin(kTwoPi * k / sides)});
    return out;
}

std::string heatMapSvg(const HeatMapFigure& f) {
    if (!(std::isfinite(f.x0) && std::isfinite(f.x1) && std::isfinite(f.y0) &&
          std::isfinite(f.y1) && f.x0 < f.x1 && f.y0 < f.y1))
        throw std::invalid_argument("heatMapSvg: the rectangle needs finite x0 < x1, y0 < y1");
    double vmax = f.scaleMax;
    for (const HeatMapPanel& p : f.maps) {
        if (p.nx < 1 || p.ny < 1 || p.values.size() != std::size_t(p.nx) * std::size_t(p.ny))
            throw std::invalid_argument("heatMapSvg: panel '" + p.title + "' needs nx*ny values");
        if (f.scaleMax <= 0.0)
            for (double v : p.values)
                if (std::isfinite(v)) vmax = std::max(vmax, v);
    }
    if (!(vmax > 0.0)) vmax = 1.0;

    // Each panel is a square; the rectangle keeps its aspect ratio inside it.
    const double w = f.x1 - f.x0, h = f.y1 - f.y0, s = kPanel / std::max(w, h);
    const int panels = int(f.maps.size()) + (f.points.empty() ? 0 : 1);
    const double width = 2 * kSide + panels * kPanel + std::max(0, panels - 1) * kGap;
    const double height = kTop + kPanel + kBottom;
    auto px = [&](int panel, double x) { return kSide + panel * (kPanel + kGap) + (x - f.x0) * s; };
    auto py = [&](double y) { return kTop + kPanel - (y - f.y0) * s; };

    std::string svg = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg "
                      "xmlns=\"http://www.w3.org/2000/svg\" width=\"" +
                      fmt(width) + "\" height=\"" + fmt(height) + "\" viewBox=\"0 0 " + fmt(width) +
                      " " + fmt(height) +
                      "\" font-family=\"sans-serif\" font-size=\"12\">\n"
                      "<defs><pattern id=\"nodata\" width=\"4\" height=\"4\" "
                      "patternUnits=\"userSpaceOnUse\"><rect width=\"4\" height=\"4\" "
                      "fill=\"#ddd\"/><path d=\"M0 4L4 0\" stroke=\"#999\"/></pattern></defs>\n"
                      "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<text x=\"" +
                      fmt(kSide) + "\" y=\"16\" font-size=\"14\" font-weight=\"bold\">" +
                      escapeMarkup(f.title) + "</text>\n";
    auto outline = [&](int panel) {
        if (f.outline.size() < 2) return;
        svg += "<polygon fill=\"none\" stroke=\"#d62728\" stroke-width=\"1\" points=\"";
        for (const Vec2& p : f.outline)
            svg += fmt(px(panel, p.x)) + "," + fmt(py(p.y)) + " ";
        svg += "\"/>\n";
    };
    auto caption = [&](int panel, const std::string& title) {
        svg += "<text x=\"" + fmt(px(panel, f.x0)) + "\" y=\"" + fmt(kTop - 8) + "\">" +
               escapeMarkup(title) + "</text>\n";
    };

    for (std::size_t m = 0; m < f.maps.size(); ++m) {
        const HeatMapPanel& p = f.maps[m];
        const int panel = int(m);
        caption(panel, p.title);
        const double cw = w / p.nx, ch = h / p.ny;
        svg += "<g shape-rendering=\"crispEdges\">\n";
        for (int j = 0; j < p.ny; ++j)
            for (int i = 0; i < p.nx; ++i) {
                const double v = p.values[std::size_t(j) * p.nx + i];
                // Cells overlap by a hair so that no background shows between them.
                svg += "<rect x=\"" + fmt(px(panel, f.x0 + i * cw)) + "\" y=\"" +
                       fmt(py(f.y0 + (j + 1) * ch)) + "\" width=\"" + fmt(cw * s + 0.3) +
                       "\" height=\"" + fmt(ch * s + 0.3) + "\" fill=\"" +
                       (std::isfinite(v) ? colour(v / vmax) : std::string("url(#nodata)")) +
                       "\"/>\n";
            }
        svg += "</g>\n";
        outline(panel);
    }
    if (!f.points.empty()) {
        const int panel = int(f.maps.size());
        caption(panel, f.pointsTitle);
        svg += "<rect x=\"" + fmt(px(panel, f.x0)) + "\" y=\"" + fmt(py(f.y1)) + "\" width=\"" +
               fmt(w * s) + "\" height=\"" + fmt(h * s) +
               "\" fill=\"none\" stroke=\"#bbb\"/>\n<g fill=\"#1f77b4\">\n";
        for (std::size_t k = 0; k + 1 < f.points.size(); k += 2) {
            const double x = f.points[k], y = f.points[k + 1];
            if (!std::isfinite(x) || !std::isfinite(y)) continue;
            // Points outside the rectangle are drawn at its edge, so that they show.
            const double cx = std::clamp(x, f.x0, f.x1), cy = std::clamp(y, f.y0, f.y1);
            svg += "<circle cx=\"" + fmt(px(panel, cx)) + "\" cy=\"" + fmt(py(cy)) +
                   "\" r=\"1.1\"/>\n";
        }
        svg += "</g>\n";
        outline(panel);
    }
    // The colour scale under the heat maps.
    if (!f.maps.empty()) {
        const double bx = kSide, by = kTop + kPanel + 14, bw = kPanel;
        for (int k = 0; k < 32; ++k)
            svg += "<rect x=\"" + fmt(bx + k * bw / 32) + "\" y=\"" + fmt(by) + "\" width=\"" +
                   fmt(bw / 32 + 0.3) + "\" height=\"10\" fill=\"" + colour((k + 0.5) / 32) +
                   "\"/>\n";
        svg += "<text x=\"" + fmt(bx) + "\" y=\"" + fmt(by + 24) + "\">0</text>\n<text x=\"" +
               fmt(bx + bw) + "\" y=\"" + fmt(by + 24) + "\" text-anchor=\"end\">" + label(vmax) +
               "</text>\n<text x=\"" + fmt(bx + bw / 2) + "\" y=\"" + fmt(by + 24) +
               "\" text-anchor=\"middle\">density (shared scale)</text>\n";
    }
    svg += "</svg>\n";
    return svg;
}

} // namespace mc::grade
