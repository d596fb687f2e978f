#include "image_figures.h"

#include <algorithm>
#include <cmath>

namespace mc::grade {

mc::Image meanPicture(const ImageEstimate& e) {
    mc::Image image(e.width, e.height);
    for (std::size_t i = 0; i < e.pixels() && i * 3 + 2 < e.mean.size(); ++i) {
        const double* m = &e.mean[i * 3];
        const bool finite = std::isfinite(m[0]) && std::isfinite(m[1]) && std::isfinite(m[2]);
        const mc::Vec3 rgb = finite ? mc::Vec3(m[0], m[1], m[2]) : mc::Vec3(1.0, 0.0, 1.0);
        image.set(int(i % std::size_t(e.width)), int(i / std::size_t(e.width)), rgb);
    }
    return image;
}

double pictureExposure(const ImageEstimate& reference) {
    std::vector<double> values;
    for (double v : reference.mean)
        if (std::isfinite(v) && v > 0.0) values.push_back(v);
    if (values.empty()) return 0.0;
    const std::size_t k = std::min(values.size() - 1, std::size_t(0.99 * double(values.size())));
    std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(k), values.end());
    return std::clamp(-std::log2(values[k]), -40.0, 40.0);
}

mc::Image zHeatMap(const ImageComparison& c, double zFull) {
    mc::Image image(c.width, c.height);
    // writePng applies the sRGB curve; undo it approximately so the ramp looks even.
    auto linear = [](double v) { return std::pow(v, 2.2); };
    for (std::size_t i = 0; i < c.zMap.size(); ++i) {
        const double z = c.zMap[i];
        mc::Vec3 rgb(1.0, 0.0, 1.0);
        if (std::isfinite(z)) {
            const double t = std::min(1.0, std::fabs(z) / zFull), fade = linear(1.0 - t);
            rgb = z >= 0.0 ? mc::Vec3(1.0, fade, fade) : mc::Vec3(fade, fade, 1.0);
        }
        image.set(int(i % std::size_t(c.width)), int(i / std::size_t(c.width)), rgb);
    }
    return image;
}

} // namespace mc::grade
