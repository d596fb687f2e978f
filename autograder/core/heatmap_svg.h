// Heat maps of 2D densities as SVG, for the HTML report of the sampling labs: a sampler's
// observed histogram beside the density it should follow, and a plot of its points.
#pragma once

#include "mc/math.h"

#include <string>
#include <vector>

namespace mc::grade {

/// One heat map: an nx × ny grid of cell values over the figure's rectangle, row by row from
/// the bottom (y0) up, x from left to right (value of cell (i, j) at values[j·nx + i]). A NaN
/// value is drawn as a hatched grey "no data" cell.
struct HeatMapPanel {
    std::string title;
    int nx = 0, ny = 0;
    std::vector<double> values;
};

/// Everything one figure shows, side by side: the heat maps with ONE shared colour scale (from
/// 0 to the largest finite value of any of them, or to scaleMax when it is positive), then a
/// point plot of `points` (x, y, x, y, ...; non-finite points are skipped) when it is not empty.
/// `outline` (a closed polygon, e.g. the disc as a 128-gon) is drawn over every panel.
struct HeatMapFigure {
    std::string title;
    double x0 = 0, x1 = 1, y0 = 0, y1 = 1; ///< the rectangle every panel shows
    std::vector<HeatMapPanel> maps;
    double scaleMax = 0;
    std::string pointsTitle = "samples";
    std::vector<double> points;
    std::vector<Vec2> outline;
};

/// The figure as a standalone SVG document (well-formed XML, text escaped, no scripts and no
/// external references). Throws std::invalid_argument for a panel whose values do not number
/// nx·ny or a rectangle that is not finite with x0 < x1, y0 < y1.
std::string heatMapSvg(const HeatMapFigure& figure);

/// The outline of the unit disc, as a polygon for HeatMapFigure::outline.
std::vector<Vec2> unitCircleOutline(int sides = 128);

} // namespace mc::grade
