// The comparison figure of the lab programs of labs 4-6 (compare_<scene>.png): per row, the
// student's render, the reference and their signed difference side by side, each panel titled,
// at full size (never scaled down).
//
// The difference of a pixel is relMSE's normalised error (image.h's relativeMse), averaged over
// the three channels: d = mean over RGB of (x − ref) / sqrt(ref² + 0.01). Its square is what
// relMSE averages, so a panel that looks white has a small relMSE, and one uniformly coloured
// shows a bias where noise would show as speckle. Colours: white at d = 0, towards red where the
// student's image is brighter (d > 0) and blue where darker, fully red or blue at |d| ≥ the
// figure's full scale, which the panel's legend prints. Magenta marks a pixel where either image
// holds NaN or Inf, so none reaches the PNG.
#pragma once

#include "mc/image.h"

#include <cstddef>
#include <string>
#include <vector>

namespace mc {

/// d of one pixel, as above; NaN when a channel of either is NaN or Inf.
double relativeDifference(const Vec3& image, const Vec3& reference);

/// The difference panel of two images of one size (std::invalid_argument otherwise, or for a
/// fullScale that is not finite and > 0). Display values in [0, 1], for writePng at exposure 0;
/// the ramp is linearised (about 2.2) so that it looks even after writePng's sRGB curve.
/// `nonFinite`, if non-null, gets the number of magenta pixels.
Image signedDifferenceMap(const Image& image, const Image& reference, double fullScale,
                          std::size_t* nonFinite = nullptr);

/// The render as display values: each channel × 2^exposure (stops), so that writePng(·, 0) of the
/// result shows what writePng(image, exposure) would; a pixel with a NaN or Inf channel becomes
/// magenta (1, 0, 1). exposure must be finite.
Image exposedForDisplay(const Image& image, double exposure);

/// Each pixel as a factor × factor block (factor ≥ 1, else std::invalid_argument).
Image upscaled(const Image& image, int factor);

struct ComparisonFigure {
    struct Row {
        Image image;          ///< the student's render, linear radiance
        std::string title;    ///< e.g. "yours: cone (explicit)"
        std::string subtitle; ///< e.g. "256 samples"
    };
    std::vector<Row> rows;         ///< one or more, all the reference's size
    Image reference;               ///< linear radiance
    std::string referenceTitle;    ///< e.g. "course reference"
    std::string referenceSubtitle; ///< e.g. "solution, 4096 samples"
    double exposure = 0.0;         ///< stops, for both renders (the scene's exposure)
    double fullScale = 0.25;       ///< |d| shown fully red or blue; finite, > 0
};

/// Panels narrower than this are upscaled by a whole factor until they are at least this wide,
/// so that two title lines of up to 26 characters at font scale 2 fit above each.
inline constexpr int kComparisonMinPanelWidth = 320;

/// The figure: one row per Row (its image, the reference, the difference), each panel under two
/// centred title lines at font scale 2 (the difference's second line a colour bar from −fullScale
/// to +fullScale with its end values), 6 pixels of white between panels and between rows. Every
/// pixel is finite and in [0, 1] (write it with writePng at exposure 0). `nonFinite`, if
/// non-null, gets the number of pixels of the renders and difference maps shown magenta. Throws
/// std::invalid_argument for no rows, an empty reference, sizes that differ or a bad fullScale.
Image renderComparison(const ComparisonFigure& figure, std::size_t* nonFinite = nullptr);

/// "0.25" for 0.25, "1" for 1: the shortest of %g at up to 3 significant digits.
std::string scaleLabel(double value);

} // namespace mc
