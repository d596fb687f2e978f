// Pictures of an image comparison for the HTML report.
#pragma once

#include "image_compare.h"
#include "mc/image.h"

namespace mc::grade {

/// The image's means as an mc::Image; NaN and Inf channels become magenta (1, 0, 1) pixels, so
/// the picture shows where they are and writePng accepts it.
mc::Image meanPicture(const ImageEstimate& estimate);

/// The exposure (stops) at which the reference's 99th-percentile channel value shows as white;
/// 0 for a black reference. Used for both the student's and the reference's pictures.
double pictureExposure(const ImageEstimate& reference);

/// Signed difference heat map from ImageComparison::zMap: white at z = 0, towards blue where the
/// image is below the reference and red above, saturated at |z| = zFull; NaN pixels magenta.
/// Written with exposure 0 (the colours are already display values).
mc::Image zHeatMap(const ImageComparison& comparison, double zFull = 5.0);

} // namespace mc::grade
