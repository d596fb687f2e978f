#include "mc/plot.h"

#include "mc/markup.h"
#include "mc/text_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace mc {

PlotSeries guideLine(const std::string& label, double c, double exponent, double xMin, double xMax,
                     const std::string& color) {
    PlotSeries s;
    s.label = label;
    s.color = color;
    s.dashed = true;
    s.markers = false;
    s.x = {xMin, xMax};
    s.y = {c * std::pow(xMin, exponent), c * std::pow(xMax, exponent)};
    return s;
}

namespace {

bool plottable(double x, double y) {
    return std::isfinite(x) && std::isfinite(y) && x > 0 && y > 0;
}

} // namespace

std::string toSvg(const LogLogPlot& plot, int width, int height) {
    // Data range in decades.
    double lx0 = 1e300, lx1 = -1e300, ly0 = 1e300, ly1 = -1e300;
    for (const PlotSeries& s : plot.series)
        for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i)
            if (plottable(s.x[i], s.y[i])) {
                lx0 = std::min(lx0, std::log10(s.x[i])), lx1 = std::max(lx1, std::log10(s.x[i]));
                ly0 = std::min(ly0, std::log10(s.y[i])), ly1 = std::max(ly1, std::log10(s.y[i]));
            }
    if (lx0 > lx1) lx0 = 0, lx1 = 1, ly0 = 0, ly1 = 1; // nothing to plot: an empty frame
    lx0 = std::floor(lx0), lx1 = std::max(std::ceil(lx1), lx0 + 1);
    ly0 = std::floor(ly0), ly1 = std::max(std::ceil(ly1), ly0 + 1);

    const double left = 70, right = 20, top = 36, bottom = 50;
    const double pw = width - left - right, ph = height - top - bottom;
    auto px = [&](double x) { return left + (std::log10(x) - lx0) / (lx1 - lx0) * pw; };
    auto py = [&](double y) { return top + (ly1 - std::log10(y)) / (ly1 - ly0) * ph; };

    std::ostringstream svg;
    svg.precision(5);
    svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
        << "\" viewBox=\"0 0 " << width << ' ' << height
        << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
        << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
        << "<text x=\"" << width / 2 << "\" y=\"20\" text-anchor=\"middle\" font-size=\"14\">"
        << escapeMarkup(plot.title) << "</text>\n";
    // Decade grid and labels.
    for (int d = int(lx0); d <= int(lx1); ++d) {
        double x = left + (d - lx0) / (lx1 - lx0) * pw;
        svg << "<line x1=\"" << x << "\" y1=\"" << top << "\" x2=\"" << x << "\" y2=\"" << top + ph
            << "\" stroke=\"#e4e4e4\"/>\n<text x=\"" << x << "\" y=\"" << top + ph + 16
            << "\" text-anchor=\"middle\">10<tspan dy=\"-5\" font-size=\"9\">" << d
            << "</tspan></text>\n";
    }
    for (int d = int(ly0); d <= int(ly1); ++d) {
        double y = top + (ly1 - d) / (ly1 - ly0) * ph;
        svg << "<line x1=\"" << left << "\" y1=\"" << y << "\" x2=\"" << left + pw << "\" y2=\""
            << y << "\" stroke=\"#e4e4e4\"/>\n<text x=\"" << left - 6 << "\" y=\"" << y + 4
            << "\" text-anchor=\"end\">10<tspan dy=\"-5\" font-size=\"9\">" << d
            << "</tspan></text>\n";
    }
    svg << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << pw << "\" height=\"" << ph
        << "\" fill=\"none\" stroke=\"#444\"/>\n"
        << "<text x=\"" << left + pw / 2 << "\" y=\"" << height - 12 << "\" text-anchor=\"middle\">"
        << escapeMarkup(plot.xLabel) << "</text>\n"
        << "<text transform=\"translate(16," << top + ph / 2
        << ") rotate(-90)\" text-anchor=\"middle\">" << escapeMarkup(plot.yLabel) << "</text>\n";
    // Series, then the legend in the lower left, where decreasing error curves leave room.
    std::ostringstream legend;
    legend.precision(5);
    const double rowHeight = 16, legendX = left + 10;
    const double legendY = top + ph - 10 - rowHeight * double(plot.series.size());
    std::size_t longest = 0;
    for (const PlotSeries& s : plot.series)
        longest = std::max(longest, s.label.size());
    legend << "<rect x=\"" << legendX - 4 << "\" y=\"" << legendY - 4 << "\" width=\""
           << 40 + 6.5 * double(longest) << "\" height=\""
           << rowHeight * double(plot.series.size()) + 6
           << "\" fill=\"white\" fill-opacity=\"0.85\" stroke=\"#ccc\"/>\n";
    int legendRow = 0;
    for (const PlotSeries& s : plot.series) {
        std::ostringstream points;
        points.precision(6);
        std::string dots;
        for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
            if (!plottable(s.x[i], s.y[i])) continue;
            points << px(s.x[i]) << ',' << py(s.y[i]) << ' ';
            if (s.markers) {
                char dot[128];
                std::snprintf(dot, sizeof dot,
                              "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"3\" fill=\"%s\"/>\n", px(s.x[i]),
                              py(s.y[i]), s.color.c_str());
                dots += dot;
            }
        }
        svg << "<polyline fill=\"none\" stroke=\"" << s.color << "\" stroke-width=\"1.8\""
            << (s.dashed ? " stroke-dasharray=\"6,4\"" : "") << " points=\"" << points.str()
            << "\"/>\n"
            << dots;
        double ly = legendY + rowHeight * legendRow++ + 8;
        legend << "<line x1=\"" << legendX << "\" y1=\"" << ly - 4 << "\" x2=\"" << legendX + 24
               << "\" y2=\"" << ly - 4 << "\" stroke=\"" << s.color << "\" stroke-width=\"2\""
               << (s.dashed ? " stroke-dasharray=\"6,4\"" : "") << "/>\n<text x=\"" << legendX + 30
               << "\" y=\"" << ly << "\">" << escapeMarkup(s.label) << "</text>\n";
    }
    svg << legend.str();
    svg << "</svg>\n";
    return svg.str();
}

bool writeSvg(const std::string& path, const LogLogPlot& plot, std::string* error) {
    return writeTextFileAtomically(path, toSvg(plot), error);
}

} // namespace mc
