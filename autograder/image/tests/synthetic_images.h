// Synthetic Monte Carlo images for the comparison's tests: every pixel's per-sample estimate is a
// discrete distribution (a few atoms), so the mean and s² of n samples follow from multinomial
// counts, cheaply even at 8192 spp, and have the skew of real pixels.
#pragma once

#include "image/image_compare.h"

#include <cmath>
#include <random>
#include <vector>

namespace mc::grade::test {

struct PixelModel {
    std::vector<double> values, probs; ///< per-sample estimate: values[k] w.p. probs[k]
    double color[3] = {1.0, 1.0, 1.0}; ///< channel c is value × color[c]
};

/// 64×48 (by default): sky (constant), umbra (0), a penumbra of Bernoulli visibility with p from
/// 0.0025 to 1, a firefly region (400 with probability 1/400 .. 1/1600, else 0.1), a partly
/// visible small light (50 with probability 0.05), and a smooth region (uniform on [0, 2v]).
inline std::vector<PixelModel> sceneModel(int width = 64, int height = 48) {
    std::vector<PixelModel> m(std::size_t(width) * std::size_t(height));
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            PixelModel& p = m[std::size_t(y) * std::size_t(width) + std::size_t(x)];
            const double u = (x + 0.5) / width, v = (y + 0.5) / height;
            p.color[1] = 0.8;
            p.color[2] = 0.6;
            if (v < 0.25) {
                p.values = {0.25};
                p.probs = {1.0};
                p.color[1] = 1.2, p.color[2] = 2.0;
            } else if (u < 0.2) {
                p.values = {0.0};
                p.probs = {1.0};
            } else if (u < 0.5) {
                const double t = (u - 0.2) / 0.3, q = std::max(0.0025, t * t);
                p.values = {0.0, 1.0};
                p.probs = {1.0 - q, q};
            } else if (u < 0.7) {
                const double q = 1.0 / (400.0 * (1 + y % 4));
                p.values = {0.1, 400.0};
                p.probs = {1.0 - q, q};
            } else if (u < 0.8) {
                p.values = {0.0, 50.0};
                p.probs = {0.95, 0.05};
            } else {
                for (int k = 0; k < 8; ++k) {
                    p.values.push_back(2.0 * v * (k + 0.5) / 8.0);
                    p.probs.push_back(1.0 / 8.0);
                }
            }
        }
    return m;
}

/// The mean and s² of `spp` samples of every pixel, stored as floats like a render's.
inline ImageEstimate sampleImage(const std::vector<PixelModel>& model, int width, int height,
                                 int spp, std::mt19937_64& rng) {
    ImageEstimate e;
    e.width = width;
    e.height = height;
    e.spp = spp;
    e.mean.resize(model.size() * 3);
    e.variance.resize(model.size() * 3);
    std::vector<int> counts;
    for (std::size_t i = 0; i < model.size(); ++i) {
        const PixelModel& p = model[i];
        counts.assign(p.values.size(), 0);
        int left = spp;
        double probLeft = 1.0;
        for (std::size_t k = 0; k < p.values.size(); ++k) {
            if (k + 1 == p.values.size() || left == 0) {
                counts[k] = left;
                left = 0;
                continue;
            }
            const double q = std::min(1.0, p.probs[k] / probLeft);
            counts[k] = std::binomial_distribution<int>(left, q)(rng);
            left -= counts[k];
            probLeft -= p.probs[k];
        }
        double mean = 0.0;
        for (std::size_t k = 0; k < p.values.size(); ++k)
            mean += counts[k] * p.values[k];
        mean /= spp;
        double ss = 0.0;
        for (std::size_t k = 0; k < p.values.size(); ++k)
            ss += counts[k] * (p.values[k] - mean) * (p.values[k] - mean);
        const double s2 = spp > 1 ? ss / (spp - 1) : 0.0;
        for (int c = 0; c < 3; ++c) {
            e.mean[i * 3 + std::size_t(c)] = float(mean * p.color[c]);
            e.variance[i * 3 + std::size_t(c)] = float(s2 * p.color[c] * p.color[c]);
        }
    }
    return e;
}

} // namespace mc::grade::test
