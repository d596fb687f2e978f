// Float RGB images, and the files they are read from and written to.
//
// Pixel (x, y): x rightwards in [0, width), y downwards in [0, height), row 0 at the top, as the
// camera's image positions are. Values are linear radiance; nothing is clamped in memory.
#pragma once

#include "mc/math.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace mc {

class Image {
public:
    Image() = default;
    /// A width × height image, all pixels `fill`. width, height ≥ 0 (std::invalid_argument if not).
    Image(int width, int height, const Vec3& fill = Vec3(0.0));

    int width() const { return width_; }
    int height() const { return height_; }
    bool empty() const { return width_ == 0 || height_ == 0; }

    Vec3 at(int x, int y) const {
        const float* p = &pixels_[index(x, y)];
        return {p[0], p[1], p[2]};
    }
    void set(int x, int y, const Vec3& rgb) {
        float* p = &pixels_[index(x, y)];
        p[0] = float(rgb.x);
        p[1] = float(rgb.y);
        p[2] = float(rgb.z);
    }
    /// width·height·3 floats, row-major from the top row, RGB interleaved.
    const std::vector<float>& data() const { return pixels_; }
    std::vector<float>& data() { return pixels_; }

private:
    std::size_t index(int x, int y) const {
        return (std::size_t(y) * std::size_t(width_) + std::size_t(x)) * 3;
    }
    int width_ = 0, height_ = 0;
    std::vector<float> pixels_;
};

/// The first pixel (in row order) holding a NaN or ±Inf channel, if any.
struct PixelCoord {
    int x, y;
};
std::optional<PixelCoord> findNonFinite(const Image& image);

/// Encode one linear value in [0, 1] (values outside are clamped) to 8-bit sRGB: the exact
/// piecewise sRGB transfer function (12.92·v up to 0.0031308, else 1.055·v^(1/2.4) − 0.055),
/// rounded to the nearest integer. 0 → 0, 0.5 → 188, 1 → 255. NaN gives 0 (writePng refuses NaN
/// pixels before they get here).
std::uint8_t toSrgb8(double linear);

// The writers and the reader return false and, if `error` is non-null, set it to a message
// naming the file and what is wrong. The writers write to `path` + ".tmp" and rename it over
// `path` only once it is complete, so a failure or crash never leaves a partial file at `path`.

/// Write an 8-bit sRGB PNG: each channel times 2^exposure, then toSrgb8. exposure is in stops
/// (+1 doubles the brightness) and must be finite with 2^exposure a finite double.
/// A NaN or Inf pixel makes it fail, naming the pixel, rather than write a wrong picture; an
/// empty image fails too. Nothing is written on failure.
bool writePng(const std::string& path, const Image& image, double exposure, std::string* error);

/// The relative mean squared error of `image` against `reference` (same size): the mean over
/// pixels and channels of (x − ref)² / (ref² + 0.01), tev's convention (pbrt-v4 divides by
/// (ref + 0.01)² instead). The 0.01 keeps black reference pixels from dominating.
double relativeMse(const Image& image, const Image& reference);

/// Write a PFM: "PF\n<w> <h>\n-1.0\n", then little-endian 32-bit floats, RGB interleaved, rows
/// bottom to top as the format requires. Values are stored bit for bit, NaN and Inf included
/// (PFM is a data format; deciding what a NaN means is the caller's business). An empty image
/// fails.
bool writePfm(const std::string& path, const Image& image, std::string* error);

/// Largest width or height readPfm accepts: a larger one is taken as a corrupt header.
inline constexpr int kMaxPfmDimension = 1 << 16;

/// Read an RGB ("PF") or grey ("Pf", replicated to RGB) PFM of either byte order (negative
/// scale: little-endian; positive: big-endian). The scale's magnitude is ignored: values are
/// returned bit for bit. Header fields may be separated by any whitespace; exactly one whitespace
/// character ends the header (a "\r\n" ending is accepted when the data size shows it is one).
/// Fails, leaving `image` unchanged, on a missing file, bad magic, dimensions that are not
/// positive integers up to kMaxPfmDimension, a scale that is zero, non-finite or not a number,
/// or pixel data whose size does not match the dimensions (truncated or with trailing bytes).
bool readPfm(const std::string& path, Image& image, std::string* error);

} // namespace mc
