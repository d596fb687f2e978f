#include "image_compare.h"

#include "core/lab_test.h"
#include "stats/stats.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mc::grade {

namespace {

std::string pixelName(std::size_t pixel, int width) {
    return "(" + std::to_string(pixel % std::size_t(width)) + ", " +
           std::to_string(pixel / std::size_t(width)) + ")";
}

std::string sizeName(const ImageEstimate& e) {
    return std::to_string(e.width) + "×" + std::to_string(e.height);
}

// Why an image cannot be compared at all, or "".
std::string malformed(const ImageEstimate& e, const char* which) {
    const std::string w = which;
    if (e.width < 1 || e.height < 1) return w + " image is empty (" + sizeName(e) + " pixels)";
    if (e.spp < 1) return w + " image has " + std::to_string(e.spp) + " samples per pixel";
    const std::size_t n = e.pixels() * 3;
    if (e.mean.size() != n || e.variance.size() != n)
        return w + " image is " + sizeName(e) + " but has " + std::to_string(e.mean.size()) +
               " mean and " + std::to_string(e.variance.size()) + " variance values (expected " +
               std::to_string(n) + " each)";
    return "";
}

ImageComparison unusable(const std::string& why) {
    ImageComparison c;
    c.summary = why;
    c.checks.push_back({"size", false, false, 0.0, "FAIL: " + why});
    return c;
}

std::string verdictText(const HypothesisTest& t, double alpha) {
    return judge(t, alpha).text;
}

} // namespace

double relativeMse(const std::vector<double>& mean, const std::vector<double>& reference) {
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t j = 0; j < std::min(mean.size(), reference.size()); ++j) {
        if (!std::isfinite(mean[j]) || !std::isfinite(reference[j])) continue;
        const double d = mean[j] - reference[j];
        sum += d * d / (reference[j] * reference[j] + 0.01);
        ++n;
    }
    return n ? sum / double(n) : 0.0;
}

ImageComparison compareImages(const ImageEstimate& student, const ImageEstimate& reference,
                              double alpha, const ImageCompareOptions& options) {
    if (!(alpha > 0.0 && alpha < 1.0))
        throw std::invalid_argument("compareImages: alpha must be in (0, 1)");
    if (options.blockSize < 2) throw std::invalid_argument("compareImages: blockSize must be ≥ 2");
    for (const std::string& why :
         {malformed(reference, "the reference"), malformed(student, "the student's")})
        if (!why.empty()) return unusable(why);
    if (student.width != reference.width || student.height != reference.height)
        return unusable("the image is " + sizeName(student) + " pixels but the reference is " +
                        sizeName(reference));

    ImageComparison c;
    c.width = student.width;
    c.height = student.height;
    const std::size_t pixels = student.pixels();
    const double ns = student.spp, nr = reference.spp;
    c.zMap.assign(pixels, 0.0);
    // Per pixel: D, its conservative sd S, and the reference-only weight W (see the header).
    std::vector<double> pixelD(pixels, 0.0), pixelS(pixels, 0.0), pixelW(pixels, 0.0);
    std::vector<std::size_t> badPixels, mismatchPixels;
    std::string firstMismatch;

    for (std::size_t i = 0; i < pixels; ++i) {
        bool bad = false, mismatch = false;
        double D = 0.0, S = 0.0, R = 0.0;
        for (int ch = 0; ch < 3; ++ch) {
            const std::size_t j = i * 3 + std::size_t(ch);
            const double x = student.mean[j], s2 = student.variance[j];
            const double r = reference.mean[j], r2 = reference.variance[j];
            if (!std::isfinite(x) || !std::isfinite(s2) || s2 < 0.0) {
                bad = true;
                ++c.nonFinite;
                continue;
            }
            const double scale = std::max(std::fabs(x), std::fabs(r));
            if (s2 == 0.0 && r2 == 0.0) {
                if (std::fabs(x - r) > options.zeroVarianceTolerance * scale) {
                    mismatch = true;
                    ++c.zeroVarianceMismatches;
                    if (firstMismatch.empty())
                        firstMismatch = "pixel " + pixelName(i, c.width) + " channel " + "RGB"[ch] +
                                        " is " + num(x) + ", the reference " + num(r);
                }
                continue;
            }
            const double floor = options.zeroVarianceTolerance * scale;
            const double var = std::max(s2, r2) / ns + r2 / nr + floor * floor;
            D += x - r;
            S += std::sqrt(var);
            R += std::sqrt(r2 / ns + r2 / nr + floor * floor);
        }
        if (bad) {
            badPixels.push_back(i);
            c.zMap[i] = std::nan("");
            continue;
        }
        pixelD[i] = D;
        pixelS[i] = S;
        pixelW[i] = R > 0.0 ? R : S;
        if (S > 0.0) c.zMap[i] = D / S;
        if (mismatch) {
            mismatchPixels.push_back(i);
            c.zMap[i] = student.mean[i * 3] + student.mean[i * 3 + 1] + student.mean[i * 3 + 2] >=
                                reference.mean[i * 3] + reference.mean[i * 3 + 1] +
                                    reference.mean[i * 3 + 2]
                            ? 1e3
                            : -1e3;
        }
    }
    c.relMse = relativeMse(student.mean, reference.mean);

    auto listPixels = [&](const std::vector<std::size_t>& list) {
        std::string s;
        for (std::size_t k = 0; k < list.size() && int(k) < options.namedPixels; ++k)
            s += (k ? ", " : "") + pixelName(list[k], c.width);
        if (list.size() > std::size_t(options.namedPixels)) s += ", ...";
        return s;
    };

    // Exact checks.
    {
        ImageCheck k{"finite", badPixels.empty(), false, 1.0, ""};
        k.text = k.pass ? "every pixel is finite"
                        : std::to_string(badPixels.size()) +
                              " pixels have a NaN or Inf value (or a negative variance), at " +
                              listPixels(badPixels);
        c.checks.push_back(k);
    }
    {
        ImageCheck k{"zero variance", mismatchPixels.empty(), false, 1.0, ""};
        k.text = k.pass ? "pixels of zero variance in both images agree"
                        : std::to_string(mismatchPixels.size()) +
                              " pixels of zero variance in both images differ, at " +
                              listPixels(mismatchPixels) + "; " + firstMismatch;
        c.checks.push_back(k);
    }

    // Σ D/W and Σ (S/W)² over a set of pixels.
    auto addPixel = [&](std::size_t i, double& sum, double& sumVar) {
        if (!(pixelW[i] > 0.0)) return;
        const double u = pixelS[i] / pixelW[i];
        sum += pixelD[i] / pixelW[i];
        sumVar += u * u;
    };

    // 1. Bias over the whole image.
    double sumD = 0.0, sumS2 = 0.0;
    for (std::size_t i = 0; i < pixels; ++i)
        addPixel(i, sumD, sumS2);
    {
        ImageCheck k{"bias", true, true, 1.0, ""};
        if (sumS2 > 0.0) {
            const HypothesisTest t = zTest(sumD, 0.0, std::sqrt(sumS2));
            c.biasZ = t.statistic;
            k.p = t.p;
            k.pass = judge(t, alpha).pass;
            const double ratio = [&] {
                double a = 0.0, b = 0.0;
                for (std::size_t j = 0; j < pixels * 3; ++j)
                    if (std::isfinite(student.mean[j]))
                        a += student.mean[j], b += reference.mean[j];
                return b != 0.0 ? a / b : 1.0;
            }();
            k.text = "whole image: mean ratio to the reference " + num(ratio) + ", " +
                     verdictText(t, alpha);
        } else {
            k.text = "whole image: no pixel has noise (the exact check covers it)";
        }
        c.checks.push_back(k);
    }

    // 2. Blocks at stride b/2.
    {
        const int b = options.blockSize, stride = std::max(1, options.blockSize / 2);
        double pMin = 1.0;
        HypothesisTest worst;
        for (int y0 = 0; y0 == 0 || y0 + stride < c.height; y0 += stride)
            for (int x0 = 0; x0 == 0 || x0 + stride < c.width; x0 += stride) {
                double bd = 0.0, bs2 = 0.0;
                for (int y = y0; y < std::min(c.height, y0 + b); ++y)
                    for (int x = x0; x < std::min(c.width, x0 + b); ++x) {
                        addPixel(std::size_t(y) * std::size_t(c.width) + std::size_t(x), bd, bs2);
                    }
                if (!(bs2 > 0.0)) continue;
                ++c.blocks;
                const HypothesisTest t = zTest(bd, 0.0, std::sqrt(bs2));
                if (t.p < pMin || c.blocks == 1) {
                    pMin = t.p;
                    worst = t;
                    c.worstBlockZ = t.statistic;
                    c.worstBlockX = x0;
                    c.worstBlockY = y0;
                }
            }
        ImageCheck k{"blocks", true, true, 1.0, ""};
        if (c.blocks > 0) {
            k.p = pMin >= 1.0 ? 1.0 : -std::expm1(double(c.blocks) * std::log1p(-pMin));
            k.pass = k.p >= alpha;
            k.text = std::to_string(b) + "×" + std::to_string(b) + " blocks: worst of " +
                     std::to_string(c.blocks) + " at (" + std::to_string(c.worstBlockX) + ", " +
                     std::to_string(c.worstBlockY) + "), z = " + formatNumber(c.worstBlockZ) +
                     " (p = " + formatNumber(k.p) + (k.pass ? " ≥" : " <") +
                     " α = " + formatNumber(alpha) + " over all blocks)";
        } else {
            k.text = "blocks: no pixel has noise (the exact check covers it)";
        }
        c.checks.push_back(k);
    }

    // 3. Spread: mean z² against 1.
    {
        RunningSummary q;
        for (std::size_t i = 0; i < pixels; ++i)
            if (pixelS[i] > 0.0) {
                const double z = pixelD[i] / pixelS[i];
                q.add(z * z);
            }
        const Summary s = q.summary();
        ImageCheck k{"spread", true, true, 1.0, ""};
        if (s.n >= 2) {
            const double se = std::max(std::sqrt(s.variance), 0.5) / std::sqrt(double(s.n));
            const HypothesisTest t = zTest(s.mean, 1.0, se, Tail::Greater);
            c.meanZ2 = s.mean;
            c.spreadT = t.statistic;
            k.p = t.p;
            k.pass = judge(t, alpha).pass;
            k.text = "per-pixel spread: mean z² = " + formatNumber(s.mean) + " over " +
                     std::to_string(s.n) + " pixels (at most 1 expected), " + verdictText(t, alpha);
        } else {
            k.text = "per-pixel spread: fewer than 2 noisy pixels, nothing to test";
        }
        c.checks.push_back(k);
    }

    c.passed = true;
    for (const ImageCheck& k : c.checks)
        c.passed = c.passed && k.pass;
    const std::string figures = "relMSE " + formatNumber(c.relMse) +
                                ", bias z = " + formatNumber(c.biasZ) +
                                ", worst block z = " + formatNumber(c.worstBlockZ) +
                                ", mean z² = " + formatNumber(c.meanZ2);
    c.summary = figures;
    for (const ImageCheck& k : c.checks)
        if (!k.pass) {
            c.summary = k.text + " (" + figures + ")";
            break;
        }
    return c;
}

} // namespace mc::grade
