// The renderer: pixel samples over tiles on all cores, with the per-pixel mean and variance.
//
// The result is bit-identical for any thread count: sample s of pixel (x, y) always draws from
// Rng::forPixelSample(seed, y·width + x, s), and each pixel's samples are summed in order.
#pragma once

#include "mc/image.h"
#include "mc/rng.h"
#include "mc/scene.h"
#include "mc/stats.h"
#include "mc/tracer.h"

#include <functional>

namespace mc {

/// The radiance estimate of one pixel sample along `cameraRay` (unit direction, from the camera).
/// It traces the camera ray itself through tracer.traceCamera(), so the count is right, and draws
/// all its random numbers from `rng`.
using Integrator = std::function<Vec3(const Ray& cameraRay, Tracer& tracer, Rng& rng)>;

struct RenderOptions {
    int samplesPerPixel = 16; ///< ≥ 1
    std::uint64_t seed = 1;
    int threads = 0;   ///< 0: one per hardware thread
    int tileSize = 16; ///< pixels per tile side
    /// Progress bar with ETA on stderr. Auto: only when stderr is a terminal.
    enum class Progress { Auto, Never, Always } progress = Progress::Auto;

    /// The options a scene file asks for.
    static RenderOptions from(const RenderSettings& settings);
};

struct RenderResult {
    Image mean; ///< per pixel, the mean of its samples: the rendered image
    /// Per pixel, the unbiased sample variance s² of the per-sample estimates (0 when spp = 1);
    /// the variance of the mean is s² / samplesPerPixel.
    Image variance;
    int samplesPerPixel = 0;
    RenderStats stats;
    /// Samples whose estimate was NaN or ±Inf. They are counted as black so that no NaN reaches
    /// an image; a correct integrator has none, so drivers report any.
    std::uint64_t nonFiniteSamples = 0;
    PixelCoord firstNonFinite{-1, -1}; ///< the first such pixel in row order, if any
};

/// Render `scene` through its camera: each pixel sample jitters its position uniformly in the
/// pixel and calls `integrator`. An exception thrown by the integrator on any thread stops the
/// render and is rethrown here (the first one, if several threads throw).
RenderResult render(const Scene& scene, const Integrator& integrator, const RenderOptions& options);

} // namespace mc
