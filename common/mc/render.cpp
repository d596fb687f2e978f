#include "mc/render.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <mutex>
#include <thread>
#include <unistd.h>
#include <vector>

namespace mc {

RenderOptions RenderOptions::from(const RenderSettings& settings) {
    RenderOptions o;
    o.samplesPerPixel = settings.samplesPerPixel;
    o.seed = settings.seed;
    o.threads = settings.threads;
    return o;
}

namespace {

struct Tile {
    int x0, y0, x1, y1;
};

std::vector<Tile> makeTiles(int width, int height, int size) {
    std::vector<Tile> tiles;
    for (int y = 0; y < height; y += size)
        for (int x = 0; x < width; x += size)
            tiles.push_back({x, y, std::min(x + size, width), std::min(y + size, height)});
    return tiles;
}

void drawProgress(std::size_t done, std::size_t total, double elapsed) {
    const int barWidth = 40;
    double fraction = total ? double(done) / double(total) : 1.0;
    int filled = int(fraction * barWidth);
    double eta = done ? elapsed * double(total - done) / double(done) : 0.0;
    std::fprintf(stderr, "\r[%.*s%*s] %3d%%  %.1f s elapsed, ETA %.1f s ", filled,
                 "########################################", barWidth - filled, "",
                 int(fraction * 100.0), elapsed, eta);
    std::fflush(stderr);
}

// Per-pixel accumulation of one pixel's samples (Welford: stable for millions of samples).
struct PixelMoments {
    Vec3 mean{0.0};
    Vec3 m2{0.0};
    void add(const Vec3& x, int count) {
        Vec3 delta = x - mean;
        mean += delta / double(count);
        m2 += delta * (x - mean);
    }
};

} // namespace

RenderResult render(const Scene& scene, const Integrator& integrator,
                    const RenderOptions& options) {
    const Camera& camera = scene.camera;
    const int width = camera.width(), height = camera.height();
    const int spp = std::max(1, options.samplesPerPixel);
    int threads = options.threads > 0 ? options.threads : int(std::thread::hardware_concurrency());
    threads = std::max(1, threads);

    RenderResult result;
    result.mean = Image(width, height);
    result.variance = Image(width, height);
    result.samplesPerPixel = spp;

    const std::vector<Tile> tiles = makeTiles(width, height, std::max(1, options.tileSize));
    std::atomic<std::size_t> nextTile{0}, tilesDone{0};
    auto threadRays = std::vector<RayStats>(std::size_t(threads));
    std::vector<std::uint64_t> threadNonFinite(std::size_t(threads), 0u);
    std::mutex firstNonFiniteMutex;
    std::uint64_t firstNonFiniteIndex = ~std::uint64_t(0);

    // An exception in a worker (a lab's "not implemented", a bad_alloc) stops every worker and
    // is rethrown on the calling thread, where the caller can catch it.
    std::exception_ptr failure;
    std::mutex failureMutex;
    std::atomic<bool> failed{false};

    auto work = [&](int threadIndex) {
        Tracer tracer(scene);
        std::uint64_t nonFinite = 0;
        while (!failed.load()) {
            std::size_t t = nextTile.fetch_add(1);
            if (t >= tiles.size()) break;
            const Tile& tile = tiles[t];
            for (int y = tile.y0; y < tile.y1; ++y) {
                for (int x = tile.x0; x < tile.x1; ++x) {
                    const std::uint64_t pixel =
                        std::uint64_t(y) * std::uint64_t(width) + std::uint64_t(x);
                    PixelMoments moments;
                    bool pixelHadNonFinite = false;
                    for (int s = 0; s < spp; ++s) {
                        Rng rng = Rng::forPixelSample(options.seed, pixel, std::uint64_t(s));
                        double jx = rng.uniform(), jy = rng.uniform();
                        Ray ray = camera.generateRay(x + jx, y + jy);
                        Vec3 L = integrator(ray, tracer, rng);
                        if (!isFinite(L)) {
                            ++nonFinite;
                            pixelHadNonFinite = true;
                            L = Vec3(0.0);
                        }
                        moments.add(L, s + 1);
                    }
                    result.mean.set(x, y, moments.mean);
                    result.variance.set(x, y, spp > 1 ? moments.m2 / double(spp - 1) : Vec3(0.0));
                    if (pixelHadNonFinite) {
                        std::lock_guard<std::mutex> lock(firstNonFiniteMutex);
                        firstNonFiniteIndex = std::min(firstNonFiniteIndex, pixel);
                    }
                }
            }
            tilesDone.fetch_add(1);
        }
        threadRays[std::size_t(threadIndex)] = tracer.stats();
        threadNonFinite[std::size_t(threadIndex)] = nonFinite;
    };
    auto worker = [&](int threadIndex) {
        try {
            work(threadIndex);
        } catch (...) {
            std::lock_guard<std::mutex> lock(failureMutex);
            if (!failure) failure = std::current_exception();
            failed.store(true);
        }
    };

    const bool showProgress =
        options.progress == RenderOptions::Progress::Always ||
        (options.progress == RenderOptions::Progress::Auto && isatty(STDERR_FILENO));
    const auto start = std::chrono::steady_clock::now();
    auto elapsed = [&] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };

    // Every thread renders; the calling thread only waits, drawing the bar if asked to.
    std::vector<std::thread> pool;
    for (int i = 0; i < threads; ++i)
        pool.emplace_back(worker, i);
    if (showProgress) {
        while (tilesDone.load() < tiles.size() && !failed.load()) {
            drawProgress(tilesDone.load(), tiles.size(), elapsed());
            std::this_thread::sleep_for(std::chrono::milliseconds(200));
        }
        drawProgress(tiles.size(), tiles.size(), elapsed());
        std::fputc('\n', stderr);
    }
    for (std::thread& th : pool)
        th.join();
    if (failure) std::rethrow_exception(failure);

    result.stats.seconds = elapsed();
    result.stats.threads = threads;
    for (int i = 0; i < threads; ++i) {
        result.stats.rays += threadRays[std::size_t(i)];
        result.nonFiniteSamples += threadNonFinite[std::size_t(i)];
    }
    if (result.nonFiniteSamples > 0)
        result.firstNonFinite = {int(firstNonFiniteIndex % std::uint64_t(width)),
                                 int(firstNonFiniteIndex / std::uint64_t(width))};
    return result;
}

} // namespace mc
