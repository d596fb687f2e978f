// Log-log line plots as SVG: the labs' convergence plots (error against samples or seconds).
//
// SVG because it is text: it needs no font library, stays sharp on a projector, and the demo
// page can inline it or link it.
#pragma once

#include <string>
#include <vector>

namespace mc {

struct PlotSeries {
    std::string label;
    std::vector<double> x, y; ///< points; those with x ≤ 0, y ≤ 0 or non-finite are left out
    std::string color = "#1f77b4";
    bool dashed = false; ///< guide lines are dashed
    bool markers = true; ///< a dot at each point
};

struct LogLogPlot {
    std::string title;
    std::string xLabel, yLabel;
    std::vector<PlotSeries> series;
};

/// A guide line y = c·x^exponent between xMin and xMax, e.g. the N^-1/2 of plain Monte Carlo.
PlotSeries guideLine(const std::string& label, double c, double exponent, double xMin, double xMax,
                     const std::string& color = "#888888");

/// The plot as a standalone SVG document, axes spanning whole decades around the data.
std::string toSvg(const LogLogPlot& plot, int width = 640, int height = 420);

/// Write toSvg(plot) to `path` (through a temporary file). Returns false and sets `error`.
bool writeSvg(const std::string& path, const LogLogPlot& plot, std::string* error);

} // namespace mc
