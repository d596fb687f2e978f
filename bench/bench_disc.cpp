// mclab-bench-disc: error against samples and against time for lab 3's disc samplers, each fed
// independent and stratified uniforms, estimating an integral over the unit disc known in
// closed form. Built on the reference solution; prints figures and asserts nothing. See
// docs/disc-benchmark.md.
//
//   mclab-bench-disc [--quick] [--out DIR]
//     --quick    N up to about 10^4, 20 seeds, short timing (a smoke run, about a second)
//     --out DIR  where table.txt, rmse_vs_n.svg, rmse_vs_time.svg and section.json go
//                (default out/03_time_against_error)
#include "bench_cli.h"
#include "mc/cpu_time.h"
#include "mc/demo_section.h"
#include "mc/math.h"
#include "mc/plot.h"
#include "mc/render_cache.h"
#include "mc/rng.h"
#include "mc/text_file.h"
#include "sampling.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace {

const mc::bench::BenchProgram kProgram{"mclab-bench-disc", "[--quick] [--out DIR]"};

// ---------------------------------------------------------------------------------------------
// The integrand: f(x, y) = exp(a·p) with a = (1, 1/2), tilted off the axes so that neither
// map's seams line up with its gradient. Over the unit disc, ∫ exp(a·p) dA = 2π I₁(|a|)/|a|
// (the disc is rotation invariant, so only |a| matters; ∫₋₁¹ e^{kx} 2√(1−x²) dx = 2π I₁(k)/k).

const mc::Vec2 kA(1.0, 0.5);

double f(mc::Vec2 p) {
    return std::exp(kA.x * p.x + kA.y * p.y);
}

/// The modified Bessel function I₁(x) = Σ (x/2)^(2k+1) / (k! (k+1)!), summed to convergence
/// (all terms positive: no cancellation).
double besselI1(double x) {
    double term = 0.5 * x, sum = term;
    for (int k = 1; k < 200 && term > 1e-18 * sum; ++k) {
        term *= 0.25 * x * x / (double(k) * double(k + 1));
        sum += term;
    }
    return sum;
}

/// ∫ over the unit disc of exp(b·p) for |b| = k.
double expIntegral(double k) {
    return k > 0.0 ? mc::kTwoPi * besselI1(k) / k : mc::kPi;
}

const double kExact = expIntegral(glm::length(kA));
/// Var(π f(X)) for X uniform on the disc: π² (E f² − (E f)²), E f² = ∫ exp(2a·p) dA / π.
const double kVariance = mc::kPi * expIntegral(2.0 * glm::length(kA)) - kExact * kExact;

// Results land here so that the compiler cannot drop a timed estimate as unused.
volatile double gSink = 0.0;

// ---------------------------------------------------------------------------------------------
// The estimators: n points on the disc, estimate π · mean f. "Stratified" feeds the warp the
// jittered k × k grid of lab 2 (n = k², one uniform point in each cell of [0, 1)²).

int sideOf(int n) {
    return int(std::lround(std::sqrt(double(n))));
}

double rejectionIndependent(int n, mc::Rng& rng) {
    double sum = 0.0;
    for (int i = 0; i < n; ++i)
        sum += f(lab3::sampleDiscRejection(rng));
    return mc::kPi * sum / n;
}

template <class Warp>
double warpIndependent(int n, mc::Rng& rng, Warp warp) {
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
        double u1 = rng.uniform(), u2 = rng.uniform();
        sum += f(warp(mc::Vec2(u1, u2)));
    }
    return mc::kPi * sum / n;
}

template <class Warp>
double warpStratified(int n, mc::Rng& rng, Warp warp) {
    const int k = sideOf(n);
    double sum = 0.0;
    for (int j = 0; j < k; ++j)
        for (int i = 0; i < k; ++i) {
            double u1 = (i + rng.uniform()) / k, u2 = (j + rng.uniform()) / k;
            sum += f(warp(mc::Vec2(u1, u2)));
        }
    return mc::kPi * sum / (double(k) * k);
}

/// Rejection cannot take stratified u's: lab3::sampleDiscRejection draws its own uniforms from
/// the generator, and how many it needs is random, so the i-th point cannot be assigned a
/// cell. What stratifying it can mean is to stratify the square it rejects from: one jittered
/// point in each of m = k² cells of [-1, 1]², keep those inside the disc, and average f over
/// them (π · mean). k is chosen so that about n points are kept (m ≈ 4n/π). The number kept is
/// random, and the ratio makes the estimate slightly biased (O(1/n), far below its error); the
/// cells the circle cuts keep their error at N^-3/4, not the N^-1 of a warp.
double rejectionStratified(int n, mc::Rng& rng) {
    const int k = std::max(1, int(std::lround(std::sqrt(4.0 * n / mc::kPi))));
    double sum = 0.0;
    long kept = 0;
    for (int j = 0; j < k; ++j)
        for (int i = 0; i < k; ++i) {
            double x = 2.0 * (i + rng.uniform()) / k - 1.0, y = 2.0 * (j + rng.uniform()) / k - 1.0;
            if (x * x + y * y <= 1.0) {
                sum += f({x, y});
                ++kept;
            }
        }
    return kept > 0 ? mc::kPi * sum / double(kept) : 0.0;
}

// ---------------------------------------------------------------------------------------------
// Measurement.

struct Method {
    std::string name;
    std::string color;
    bool stratified;
    std::function<double(int, mc::Rng&)> run;
};

struct Cell {
    int n = 0;           ///< points asked for
    double points = 0.0; ///< points on the disc per estimate (stratified rejection: mean)
    int seeds = 0;
    double rmse = 0.0;        ///< over seeds, against the exact integral
    double cpuSeconds = 0.0;  ///< per estimate, this thread's CPU time, best batch
    double wallSeconds = 0.0; ///< per estimate, steady_clock, best batch (for the load mark)
};

struct Settings {
    bool quick = false;
    std::string outDir = "out/03_time_against_error";
    std::vector<int> sampleCounts;
    int repetitions = 5;           ///< timed batches per cell, at least
    double minBatchSeconds = 2e-3; ///< a timed batch runs at least this long
    double minCellSeconds = 0.1;   ///< more batches until the cell's timing took this long
    int seedsFor(int n) const {
        if (quick) return 20;
        return n >= 1000000 ? 64 : 200;
    }
};

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

/// Time per call of `batch(count)` / count: the best of at least `repetitions` batches (more
/// while the cell has been timed for less than minCellSeconds), each long enough for the
/// clock's grain.
void timeCell(const std::function<double(int)>& batch, const Settings& settings, Cell& cell) {
    double start = mc::threadCpuSeconds();
    gSink = gSink + batch(1); // also warms caches and the branch predictor
    double once = std::max(mc::threadCpuSeconds() - start, 1e-9);
    int count = int(std::clamp(settings.minBatchSeconds / once, 1.0, 1e7));
    cell.cpuSeconds = cell.wallSeconds = 1e300;
    auto cellStart = Clock::now();
    for (int r = 0; r < 100; ++r) {
        if (r >= settings.repetitions && secondsSince(cellStart) >= settings.minCellSeconds) break;
        double cpuStart = mc::threadCpuSeconds();
        auto wallStart = Clock::now();
        gSink = gSink + batch(count);
        cell.wallSeconds = std::min(cell.wallSeconds, secondsSince(wallStart) / count);
        cell.cpuSeconds = std::min(cell.cpuSeconds, (mc::threadCpuSeconds() - cpuStart) / count);
    }
}

double pointsOnDisc(const Method& m, int n) {
    if (m.name.rfind("rejection", 0) == 0 && m.stratified) {
        const int k = std::max(1, int(std::lround(std::sqrt(4.0 * n / mc::kPi))));
        return mc::kPi / 4.0 * k * k; // the expected number kept
    }
    if (m.stratified) return double(sideOf(n)) * sideOf(n);
    return n;
}

Cell measure(const Method& method, int n, const Settings& settings) {
    Cell cell;
    cell.n = n;
    cell.points = pointsOnDisc(method, n);
    cell.seeds = settings.seedsFor(n);
    double sumSquaredError = 0.0;
    for (int s = 0; s < cell.seeds; ++s) {
        mc::Rng rng(mc::mixBits(std::uint64_t(s) + 1), mc::mixBits(std::uint64_t(n)));
        sumSquaredError += mc::sqr(method.run(n, rng) - kExact);
    }
    cell.rmse = std::sqrt(sumSquaredError / cell.seeds);
    mc::Rng timingRng(12345, 678);
    timeCell(
        [&](int count) {
            double acc = 0.0;
            for (int i = 0; i < count; ++i)
                acc += method.run(n, timingRng);
            return acc;
        },
        settings, cell);
    return cell;
}

// ---------------------------------------------------------------------------------------------
// Output.

std::string formatSeconds(double s) {
    char text[32];
    if (s < 1e-6)
        std::snprintf(text, sizeof text, "%6.1f ns", s * 1e9);
    else if (s < 1e-3)
        std::snprintf(text, sizeof text, "%6.2f us", s * 1e6);
    else
        std::snprintf(text, sizeof text, "%6.2f ms", s * 1e3);
    return text;
}

std::string tableText(const std::vector<Method>& methods,
                      const std::vector<std::vector<Cell>>& cells) {
    std::string text;
    char line[256];
    std::snprintf(line, sizeof line, "%-24s %8s %10s %5s %10s %10s %11s %8s %10s %8s\n", "method",
                  "N", "on disc", "seeds", "RMSE", "predicted", "cpu/est", "ns/pt", "1/(MSE t)",
                  "vs indep");
    text += line;
    for (std::size_t m = 0; m < methods.size(); ++m) {
        for (std::size_t i = 0; i < cells[m].size(); ++i) {
            const Cell& c = cells[m][i];
            // The same sampler with independent u's: the row above for stratified methods.
            const Cell& independent = methods[m].stratified ? cells[m - 1][i] : c;
            auto efficiency = [](const Cell& x) { return 1.0 / (x.rmse * x.rmse * x.cpuSeconds); };
            char predicted[32] = "-";
            if (!methods[m].stratified)
                std::snprintf(predicted, sizeof predicted, "%.3e", std::sqrt(kVariance / c.n));
            std::snprintf(
                line, sizeof line, "%-24s %8d %10.0f %5d %10.3e %10s %10s%s %8.1f %10.3e %8.2f\n",
                methods[m].name.c_str(), c.n, c.points, c.seeds, c.rmse, predicted,
                formatSeconds(c.cpuSeconds).c_str(), c.wallSeconds > 1.1 * c.cpuSeconds ? "*" : " ",
                c.cpuSeconds / c.points * 1e9, efficiency(c),
                efficiency(c) / efficiency(independent));
            text += line;
        }
        text += "\n";
    }
    text += "on disc: points where f is evaluated (stratified rejection: the expected number "
            "kept). cpu/est: thread CPU time per estimate, best batch; * where steady_clock was "
            "more than 10% above it (another process had the core). vs indep: efficiency "
            "1/(MSE t) over the same sampler's with independent u's at the same N.\n";
    return text;
}

constexpr int kPlotWidth = 760, kPlotHeight = 500;

// measure() through the render cache (mc/render_cache.h), one entry per method and N: read back,
// timed by an earlier run (*reused set), when this program and the run's settings are that run's.
Cell cachedMeasure(mc::RenderCache& cache, std::size_t m, const Method& method, int n,
                   const Settings& settings, bool* reused) {
    const std::string name = "bench_disc_m" + std::to_string(m) + "_n" + std::to_string(n);
    const std::string key =
        cache.key({method.name, std::to_string(n), settings.quick ? "quick" : "full"});
    auto parse = [](const std::string& text, Cell& c) {
        std::istringstream in(text);
        in >> c.n >> c.points >> c.seeds >> c.rmse >> c.cpuSeconds >> c.wallSeconds;
        return !in.fail();
    };
    auto format = [](const Cell& c) {
        char value[200];
        std::snprintf(value, sizeof value, "%d %.17g %d %.17g %.17g %.17g", c.n, c.points, c.seeds,
                      c.rmse, c.cpuSeconds, c.wallSeconds);
        return std::string(value);
    };
    return mc::cachedCell<Cell>(
        cache, name, key, parse, format, [&] { return measure(method, n, settings); }, reused);
}

void writeOutputs(const std::vector<Method>& methods, const std::vector<std::vector<Cell>>& cells,
                  const std::string& table, const Settings& settings, bool reused) {
    mc::LogLogPlot byN{"RMSE against points, integral of exp(x + y/2) over the unit disc",
                       "N (points on the disc)",
                       "RMSE",
                       {}};
    mc::LogLogPlot byTime{
        "RMSE against CPU time per estimate", "thread CPU seconds per estimate", "RMSE", {}};
    for (std::size_t m = 0; m < methods.size(); ++m) {
        mc::PlotSeries a, b;
        a.label = b.label = methods[m].name;
        a.color = b.color = methods[m].color;
        for (const Cell& c : cells[m]) {
            a.x.push_back(c.points), a.y.push_back(c.rmse);
            b.x.push_back(c.cpuSeconds), b.y.push_back(c.rmse);
        }
        byN.series.push_back(a);
        byTime.series.push_back(b);
    }
    const double nMax = settings.sampleCounts.back(), sigma = std::sqrt(kVariance);
    byN.series.push_back(mc::guideLine("pi sigma/sqrt(N)", sigma, -0.5, 1, nMax));
    // Slope guides through the last point of the stratified concentric and rejection rows.
    // Each in a light shade of its row's colour.
    auto through = [&](std::size_t m, double exponent, const std::string& label,
                       const std::string& color) {
        const Cell& last = cells[m].back();
        return mc::guideLine(label, last.rmse / std::pow(last.points, exponent), exponent, 10, nMax,
                             color);
    };
    byN.series.push_back(through(5, -1.0, "N^-1", "#c5b0d5"));
    byN.series.push_back(through(1, -0.75, "N^-3/4", "#9edae5"));

    const std::pair<std::string, std::string> files[] = {
        {"rmse_vs_n.svg", mc::toSvg(byN, kPlotWidth, kPlotHeight)},
        {"rmse_vs_time.svg", mc::toSvg(byTime, kPlotWidth, kPlotHeight)},
        {"table.txt", table}};
    for (const auto& [name, contents] : files) {
        kProgram.write(settings.outDir, name, contents);
    }
    // A measurement: say when its times are an earlier run's.
    const std::string earlier = reused ? " (timed by an earlier run, reused)" : "";
    char intro[800];
    std::snprintf(
        intro, sizeof intro,
        "Lab 3's three disc samplers estimate the integral of exp(x + y/2) over the unit disc "
        "(exactly 2 pi I1(sqrt(5)/2)/(sqrt(5)/2) = %.10f), each from independent uniforms and "
        "from a jittered sqrt(N) x sqrt(N) grid. Independent: the same error for all three "
        "(their points have the same distribution); rejection is the cheapest per point here, "
        "with no sine or cosine to compute. Stratified: the concentric map's compact cells "
        "beat the polar map's wedges; rejection, stratified on the square it rejects from, "
        "falls as N^-3/4 only. docs/disc-benchmark.md discusses them.",
        kExact);
    kProgram.writeSection(
        settings.outDir,
        {"Lab 3: time against error",
         intro,
         {{"RMSE over seeds" + earlier, table}},
         {{"rmse_vs_n.svg", "Error against points", "RMSE over many seeds against N."},
          {"rmse_vs_time.svg", "Error against time" + earlier,
           "The same, against the thread's CPU time per estimate."}}});
}

} // namespace

int main(int argc, char** argv) {
    Settings settings;
    kProgram.parse(argc, argv, settings.quick, settings.outDir);
    // Squares, so that the stratified grids have exactly N cells.
    settings.sampleCounts = {16, 100, 1024, 10000};
    if (settings.quick) {
        settings.repetitions = 2;
        settings.minBatchSeconds = 2e-4, settings.minCellSeconds = 0.0;
    } else
        settings.sampleCounts.insert(settings.sampleCounts.end(), {99856, 1000000});

    const std::vector<Method> methods = {
        {"rejection, independent", "#1f77b4", false, rejectionIndependent},
        {"rejection, stratified", "#17becf", true, rejectionStratified},
        {"polar, independent", "#ff7f0e", false,
         [](int n, mc::Rng& rng) { return warpIndependent(n, rng, lab3::squareToDiscPolar); }},
        {"polar, stratified", "#d62728", true,
         [](int n, mc::Rng& rng) { return warpStratified(n, rng, lab3::squareToDiscPolar); }},
        {"concentric, independent", "#2ca02c", false,
         [](int n, mc::Rng& rng) { return warpIndependent(n, rng, lab3::squareToDiscConcentric); }},
        {"concentric, stratified", "#9467bd", true,
         [](int n, mc::Rng& rng) { return warpStratified(n, rng, lab3::squareToDiscConcentric); }},
    };

    std::printf("mclab-bench-disc: I = integral of exp(x + y/2) over the unit disc = "
                "2 pi I1(|a|)/|a|, |a| = sqrt(5)/2: %.16f%s\n",
                kExact, settings.quick ? " (quick run)" : "");
    std::printf("Var(pi f(X)), X uniform on the disc: %.6f; independent points give RMSE "
                "pi sigma/sqrt(N) = %.4f/sqrt(N)\n",
                kVariance, std::sqrt(kVariance));
    std::printf("RMSE over seeds has a relative standard error of about 1/sqrt(2 seeds) (5%% at "
                "200).\n");

    auto start = Clock::now();
    double cpuStart = mc::threadCpuSeconds();
    std::vector<std::vector<Cell>> cells(methods.size());
    mc::RenderCache cache(mc::renderCacheBeside(settings.outDir));
    bool reused = false;
    for (std::size_t m = 0; m < methods.size(); ++m)
        for (int n : settings.sampleCounts)
            cells[m].push_back(cachedMeasure(cache, m, methods[m], n, settings, &reused));

    const std::string table = tableText(methods, cells);
    std::printf("\n%s\n%s\n", table.c_str(), cache.summary().c_str());
    writeOutputs(methods, cells, table, settings, reused);
    double wall = secondsSince(start), cpu = mc::threadCpuSeconds() - cpuStart;
    // Single-threaded: CPU time below wall time is time other processes had the core.
    std::printf("total %.1f s; CPU time / wall time %.2f%s\n", wall, cpu / wall,
                cpu / wall < 0.9 ? " (the machine was busy)" : "");
    return 0;
}
