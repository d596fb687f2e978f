// Dot plots of 2D point sets as images: the sampling labs' pictures of where their points land.
//
// A PointPlot is an mc::Image over a rectangle of the plane, y up, with antialiased dots, line
// segments and circle outlines drawn over a background. Colours are linear RGB (as everywhere
// in mc), so writePng's sRGB encoding applies: 0.02 is a near-black dot, 1.0 is white.
#pragma once

#include "mc/image.h"
#include "mc/math.h"

#include <vector>

namespace mc {

class PointPlot {
public:
    /// A width × height image of `background` showing the rectangle [lo, hi] of the plane. The
    /// rectangle is scaled by the same factor on both axes (a circle stays round) to the largest
    /// size that leaves `marginPixels` free on every side, and centred. width, height ≥ 1,
    /// 0 ≤ marginPixels with room left for the drawing, lo < hi in both coordinates, all finite;
    /// std::invalid_argument otherwise.
    PointPlot(int width, int height, Vec2 lo, Vec2 hi, int marginPixels = 8,
              const Vec3& background = Vec3(1.0));

    /// Continuous image coordinates of a point of the plane: x rightwards, y downwards, pixel
    /// (i, j) covering [i, i + 1) × [j, j + 1), as mc::Image counts them.
    Vec2 toPixel(Vec2 p) const;
    /// Pixels per unit length of the plane.
    double scale() const { return scale_; }

    // Drawing. Sizes are in pixels; a shape's edge is antialiased over one pixel by its
    // coverage, blended over what is there. Parts outside the image are clipped. A non-finite
    // point, or a size that is not finite and positive, draws nothing: a sampler's NaN must not
    // turn into NaN pixels (writePng would refuse the whole picture).

    /// A filled disc of radius `radiusPixels` centred at p.
    void dot(Vec2 p, double radiusPixels, const Vec3& color);
    /// The segment from a to b, `widthPixels` wide, with round ends.
    void segment(Vec2 a, Vec2 b, double widthPixels, const Vec3& color);
    /// The outline of the circle of radius `radius` (plane units) about `centre`.
    void circle(Vec2 centre, double radius, double widthPixels, const Vec3& color);
    /// Set the one pixel containing p (no blending): for filling regions by dense splatting.
    void setPixel(Vec2 p, const Vec3& color);

    const Image& image() const { return image_; }

private:
    /// Blend `color` over pixel (x, y) with coverage in [0, 1].
    void blend(int x, int y, double coverage, const Vec3& color);
    /// Visit the pixels whose centres lie within [lo, hi] (image coordinates, clipped).
    template <class F>
    void forPixelsIn(Vec2 lo, Vec2 hi, const F& visit);

    Image image_;
    Vec2 origin_; ///< image coordinates of the plane's point lo
    Vec2 lo_;
    double scale_ = 1.0;
};

/// Images of equal height placed left to right with `gapPixels` of `background` between them.
/// An empty list gives an empty image; unequal heights or gapPixels < 0 throw
/// std::invalid_argument.
Image sideBySide(const std::vector<Image>& panels, int gapPixels,
                 const Vec3& background = Vec3(1.0));

} // namespace mc
