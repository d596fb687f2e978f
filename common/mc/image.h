// Float RGB images, and the files they are read from and written to.
//
// Pixel (x, y): x rightwards in [0, width), y downwards in [0, height), row 0 at the top, as the
// camera's image positions are. Values are linear radiance; nothing is clamped in memory.
#pragma once

#include "mc/math.h"

#include <optional>
#include <string>
#include <vector>

namespace mc {

class Image {
public:
    Image() = default;
    /// A width × height image, all pixels `fill`. width, height ≥ 0.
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
    std::size_t index(int x, int y) const { return (std::size_t(y) * std::size_t(width_) + std::size_t(x)) * 3; }
    int width_ = 0, height_ = 0;
    std::vector<float> pixels_;
};

/// The first pixel (in row order) holding a NaN or ±Inf channel, if any.
struct PixelCoord {
    int x, y;
};
std::optional<PixelCoord> findNonFinite(const Image& image);

/// Write an 8-bit sRGB PNG: each channel times 2^exposure, clamped to [0, 1], sRGB-encoded.
/// A NaN or Inf pixel makes it fail, naming the pixel, rather than write a wrong picture.
/// Returns false and sets `error` (file and reason) on failure.
bool writePng(const std::string& path, const Image& image, double exposure, std::string* error);

/// Write a PFM (RGB "PF", little-endian, rows bottom to top as the format requires); values
/// are stored exactly as floats. Returns false and sets `error` on failure.
bool writePfm(const std::string& path, const Image& image, std::string* error);

/// Read an RGB ("PF") or grey ("Pf", replicated to RGB) PFM of either byte order. Returns
/// false and sets `error` (file, what is wrong, where) on a missing, truncated or malformed file.
bool readPfm(const std::string& path, Image& image, std::string* error);

} // namespace mc
