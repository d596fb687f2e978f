// Judging a rendered image against a reference rendering of the same scene.
//
// Both images are Monte Carlo estimates: per pixel and channel the mean of n per-sample
// estimates and their unbiased sample variance s². The null hypothesis is "the student's
// estimator has the reference's expected value in every pixel". The checks:
//
// Exact checks (cannot fail a correct solution, counted as 0 statistical checks):
// - finite: every mean and variance is finite and no variance is negative. Failing names the
//   count and the first few pixels (x, y).
// - zero variance: where both images have s² = 0 in a channel (background, umbra, an emitter in
//   view) the means must agree to a relative 1e-6: the images are float renders, and two correct
//   renders may round a constant differently by a few float ulps (2^-24 ≈ 6e-8 each).
//
// Statistical checks, 3 per image (kImageStatisticalChecks), each at the given α. With
//   d = x − r,  v = max(s²_student, s²_ref),  var(d) = v/n_s + s²_ref/n_r + (1e-6·max|x|,|r|)²,
// per pixel the channel sum D = Σ_c d_c and S = Σ_c sd(d_c) (S ≥ sd(D) whatever the
// correlation between channels, by Cauchy–Schwarz), and the pixel's z = D/S (the heat map).
// Taking the larger of the two s² makes z self-normalising where the student caught a rare
// bright sample (a firefly gives z ≈ 1, not 30), and uses the reference's accurate s² where the
// student's 64 samples missed it; it also gives E[z²] ≤ 1 for every pixel distribution, since
// v ≥ σ² pointwise. No per-pixel deep-tail test is made: at 64 spp a Bernoulli (penumbra) pixel
// has tails 20× heavier than normal at |z| = 3.3.
// 1. bias: Z = Σ(D/W) / √Σ(S/W)² over all pixels, two-sided normal, with the weight W the
//    reference-only sd (Σ_c √(s²_ref,c·(1/n_s + 1/n_r))), or S where that is 0. Fixed by the
//    reference, W keeps every term's mean exactly 0 and stops a few very noisy pixels (a firefly
//    region) from drowning the rest; S ≥ W makes the denominator conservative. Catches a uniform
//    bias (an image scaled by 0.97). Assumes the CLT over the image's pixels × samples.
// 2. blocks: the same Z over each b×b block (b = blockSize, blocks at stride b/2 so a defect of
//    up to b/2+2 pixels lies mostly in one block), p = 1 − (1 − p_min)^B over the B blocks
//    (Šidák; valid for jointly normal two-sided statistics). Catches a localised error (a 6×6
//    region off by 30%). Assumes the CLT within a block (b² pixels × spp samples).
// 3. spread: mean of z² over the pixels against 1, one-sided (too large only), with the sample
//    sd of z² (floored at 0.5): a large-sample z-test. Catches errors that cancel in sums (a
//    shifted or flipped image, scattered wrong pixels, a checkerboard of ±bias).
// Under these assumptions each check falsely fails with probability at most α. Measured
// (tests/test_image_compare.cpp) on synthetic 64×48 images at 64 spp with Bernoulli, firefly and
// smooth pixels, each against a fresh 8192-spp reference, over 2000 pairs: at α = 0.05 the
// checks failed 3.3 % (bias), 2.0 % (blocks), 0 % (spread); at α = 0.01: 0.40 %, 0.35 %, 0;
// at α = 1e-3: 1, 0, 0 pairs; at α = 3.3e-6: none. All are conservative.
// Exactness of the bound needs: the reference's s² accurate (reference spp ≥ 16 × the student's,
// enforced by the lab.json parser), pixels independent (mc::render's per-pixel streams), and the
// student's estimator no noisier than max(its own s², the reference's) suggests.
//
// relMSE (reported, not judged): mean over pixels and channels of (x − r)²/(r² + 0.01), tev's
// convention (pbrt-v4 divides by (r + 0.01)² instead). It has no threshold: at a modest spp it is
// dominated by the noise of the student's image, which a correct solution cannot remove.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace mc::grade {

/// A Monte Carlo image: per pixel and channel (row-major from the top row, RGB interleaved,
/// width·height·3 values each) the mean of `spp` per-sample estimates and their unbiased sample
/// variance s² (0 when spp = 1). The variance of the mean is s²/spp.
struct ImageEstimate {
    int width = 0, height = 0;
    int spp = 0;
    std::vector<double> mean, variance;
    std::size_t pixels() const { return std::size_t(width) * std::size_t(height); }
};

/// Largest width or height an image test accepts (as PFM files do).
inline constexpr int kMaxImageDimension = 1 << 16;

/// Statistical checks compareImages makes per image, each at the α it is given.
inline constexpr int kImageStatisticalChecks = 3;

struct ImageCompareOptions {
    int blockSize = 8;                   ///< b of the block check, ≥ 2 (stride b/2)
    double zeroVarianceTolerance = 1e-6; ///< relative, for pixels of zero variance in both
    int namedPixels = 5;                 ///< how many bad pixels a message names
};

struct ImageCheck {
    std::string name; ///< "finite", "zero variance", "bias", "blocks", "spread"
    bool pass = false;
    bool statistical = false;
    double p = 1.0;   ///< the check's p-value (statistical checks), 1 for a passed exact check
    std::string text; ///< one line for the report: the figures and the verdict
};

struct ImageComparison {
    bool passed = false;
    std::string summary;            ///< one line: the first failing check, or the figures
    std::vector<ImageCheck> checks; ///< in the order above
    double relMse = 0.0;            ///< tev's convention, see above; over finite channels
    std::size_t nonFinite = 0;      ///< channels with a NaN/Inf mean or variance, or s² < 0
    std::size_t zeroVarianceMismatches = 0;
    double biasZ = 0.0;                   ///< Z of the whole image
    double worstBlockZ = 0.0;             ///< the block Z largest in magnitude
    int worstBlockX = 0, worstBlockY = 0; ///< its top-left pixel
    int blocks = 0;                       ///< B
    double meanZ2 = 0.0;                  ///< mean z² over the pixels with S > 0
    double spreadT = 0.0;                 ///< (meanZ2 − 1)/its standard error
    /// Per pixel (width·height, row-major) the signed z = D/S; 0 where S = 0, ±1e3 at a
    /// zero-variance mismatch, NaN at a non-finite pixel. For the heat map.
    std::vector<double> zMap;
    int width = 0, height = 0;
};

/// Compare `student` with `reference` at per-check significance α ∈ (0, 1) (std::invalid_argument
/// otherwise). Mismatched sizes, a malformed image (array lengths not width·height·3) or spp < 1
/// give a failed comparison whose summary says so (never a throw, never NaN).
ImageComparison compareImages(const ImageEstimate& student, const ImageEstimate& reference,
                              double alpha, const ImageCompareOptions& options = {});

/// relMSE as above over the channels where both means are finite.
double relativeMse(const std::vector<double>& mean, const std::vector<double>& reference);

} // namespace mc::grade
