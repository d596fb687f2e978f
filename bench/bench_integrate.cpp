// mclab-bench-integrate: error against samples and against time for estimators of the lecture's
// ∫₀¹ exp(sin(3x²)) dx (labs 1 and 2), built on the reference solutions. Prints figures and
// writes two log-log SVG plots; asserts nothing. See docs/integration-benchmark.md.
//
//   mclab-bench-integrate [--quick] [--out DIR]
//     --quick    N up to 10^4, 20 seeds, fewer timing repetitions (a smoke run, well under a
//     second)
//     --out DIR  where rmse_vs_n.svg and rmse_vs_time.svg go (default out/bench_integrate)
#include "bench_cli.h"
#include "integrate.h"
#include "mc/cpu_time.h"
#include "mc/demo_section.h"
#include "mc/integrand.h"
#include "mc/math.h"
#include "mc/plot.h"
#include "mc/render_cache.h"
#include "mc/rng.h"
#include "mc/text_file.h"
#include "stratify.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <functional>
#include <math.h> // the lecture's loop calls the global exp and sin
#include <sstream>
#include <stdlib.h> // drand48, as the lecture's slide has it
#include <string>
#include <time.h> // clock_gettime (POSIX)
#include <vector>

namespace {

const mc::bench::BenchProgram kProgram{"mclab-bench-integrate", "[--quick] [--out DIR]"};

// The lecture's slide, verbatim: the baseline for samples per second.
// clang-format off
double integrate(int N){ double x, sum=0.0; for(int i=0;i<N;i++){ x=drand48(); sum+=exp(sin(3*x*x)); } return sum/double(N); }
// clang-format on

// Results land here so that the compiler cannot drop a timed estimate as unused.
volatile double gSink = 0.0;

double f(double x) {
    return mc::lectureIntegrand(x);
}

// ---------------------------------------------------------------------------------------------
// Gauss–Legendre rules, also the fine quadrature for the predicted variances below.

struct QuadratureRule {
    std::vector<double> nodes, weights; ///< on [-1, 1]
};

/// The p-node Gauss–Legendre rule, by Newton's method on the Legendre polynomial P_p.
QuadratureRule gaussLegendre(int p) {
    QuadratureRule rule;
    for (int i = 0; i < p; ++i) {
        double x = std::cos(mc::kPi * (i + 0.75) / (p + 0.5)), dp = 1.0;
        for (int iteration = 0; iteration < 100; ++iteration) {
            double p0 = 1.0, p1 = x; // P_0, P_1, then P_{k-1}, P_k by Bonnet's recurrence
            for (int k = 2; k <= p; ++k) {
                double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
                p0 = p1, p1 = p2;
            }
            dp = p * (x * p1 - p0) / (x * x - 1.0);
            double step = p1 / dp;
            x -= step;
            if (std::abs(step) < 1e-17) break;
        }
        rule.nodes.push_back(x);
        rule.weights.push_back(2.0 / ((1.0 - x * x) * dp * dp));
    }
    return rule;
}

/// ∫ₐᵇ g with `panels` equal panels, `rule` on each.
template <class G>
double composite(const G& g, double a, double b, int panels, const QuadratureRule& rule) {
    double h = (b - a) / panels, sum = 0.0;
    for (int k = 0; k < panels; ++k) {
        double centre = a + (k + 0.5) * h;
        for (std::size_t j = 0; j < rule.nodes.size(); ++j)
            sum += rule.weights[j] * g(centre + 0.5 * h * rule.nodes[j]);
    }
    return 0.5 * h * sum;
}

// ---------------------------------------------------------------------------------------------
// The estimators beyond the two solutions. Each takes n evaluations of f.

/// Antithetic variates: n/2 pairs f(U), f(1 − U) (and one plain sample when n is odd).
double integrateAntithetic(int n, mc::Rng& rng) {
    double sum = 0.0;
    for (int i = 0; i + 1 < n; i += 2) {
        double u = rng.uniform();
        sum += f(u) + f(1.0 - u);
    }
    if (n % 2 == 1) sum += f(rng.uniform());
    return sum / n;
}

/// The pdf of importance sampling: proportional to the piecewise-linear interpolant of f at the
/// knots k/4, k = 0..4 (five evaluations of f, made once). Sampled by inverting its CDF.
class PiecewiseLinearPdf {
public:
    static constexpr int kSegments = 4;

    PiecewiseLinearPdf() {
        for (int k = 0; k <= kSegments; ++k)
            knotValue_[k] = f(double(k) / kSegments);
        double area = 0.0;
        cdf_[0] = 0.0;
        for (int k = 0; k < kSegments; ++k) {
            area += 0.5 * (knotValue_[k] + knotValue_[k + 1]) / kSegments;
            cdf_[k + 1] = area;
        }
        normalisation_ = area;
        for (double& c : cdf_)
            c /= area;
    }

    /// x in [0, 1] with density pdf(x), from u uniform on [0, 1).
    double sample(double u, double* pdfOut) const {
        int k = 0;
        while (k + 1 < kSegments && u >= cdf_[k + 1])
            ++k;
        double v = std::clamp((u - cdf_[k]) / (cdf_[k + 1] - cdf_[k]), 0.0, 1.0);
        double g0 = knotValue_[k], g1 = knotValue_[k + 1];
        // Root of the quadratic CDF within the segment, in the form that does not cancel when
        // g1 ≈ g0: t = v(g0 + g1) / (g0 + √((1−v)g0² + v g1²)).
        double t = v * (g0 + g1) / (g0 + std::sqrt((1.0 - v) * g0 * g0 + v * g1 * g1));
        *pdfOut = (g0 + (g1 - g0) * t) / normalisation_;
        return (k + t) / kSegments;
    }

    /// The density at x in [0, 1] (with respect to dx).
    double pdf(double x) const {
        int k = std::min(int(x * kSegments), kSegments - 1);
        double t = x * kSegments - k;
        return (knotValue_[k] + (knotValue_[k + 1] - knotValue_[k]) * t) / normalisation_;
    }

private:
    double knotValue_[kSegments + 1];
    double cdf_[kSegments + 1];
    double normalisation_ = 1.0; ///< ∫₀¹ of the interpolant
};

const PiecewiseLinearPdf& importancePdf() {
    static const PiecewiseLinearPdf pdf;
    return pdf;
}

/// Importance sampling: the mean of f(X)/p(X), X drawn from importancePdf().
double integrateImportance(int n, mc::Rng& rng) {
    const PiecewiseLinearPdf& pdf = importancePdf();
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
        double p;
        double x = pdf.sample(rng.uniform(), &p);
        sum += f(x) / p;
    }
    return sum / n;
}

/// The golden-ratio (Kronecker) sequence xᵢ = frac(s + i·α), α = (√5 − 1)/2, with one uniform
/// random shift s per estimate: every xᵢ is uniform, so the estimate is unbiased.
double integrateKronecker(int n, mc::Rng& rng) {
    const double alpha = 0.6180339887498948482;
    double x = rng.uniform(), sum = 0.0;
    for (int i = 0; i < n; ++i) {
        sum += f(x);
        x += alpha;
        if (x >= 1.0) x -= 1.0;
    }
    return sum / n;
}

std::uint32_t reverseBits(std::uint32_t v) {
    v = ((v >> 1) & 0x55555555u) | ((v & 0x55555555u) << 1);
    v = ((v >> 2) & 0x33333333u) | ((v & 0x33333333u) << 2);
    v = ((v >> 4) & 0x0F0F0F0Fu) | ((v & 0x0F0F0F0Fu) << 4);
    v = ((v >> 8) & 0x00FF00FFu) | ((v & 0x00FF00FFu) << 8);
    return (v >> 16) | (v << 16);
}

/// The base-2 van der Corput sequence (1D Sobol) with a random digital shift: the 32 digits of
/// the radical inverse of i XOR one random 32-bit word per estimate. Each point is uniform.
double integrateVanDerCorput(int n, mc::Rng& rng) {
    std::uint32_t shift = rng.nextUInt32();
    double sum = 0.0;
    for (int i = 0; i < n; ++i)
        sum += f((reverseBits(std::uint32_t(i)) ^ shift) * 0x1p-32);
    return sum / n;
}

/// Composite Gauss–Legendre with n nodes in all: n/p panels of the p-node rule.
double integrateGauss(int n, const QuadratureRule& rule) {
    int p = int(rule.nodes.size());
    return composite(f, 0.0, 1.0, std::max(1, n / p), rule);
}

// ---------------------------------------------------------------------------------------------
// Predicted RMSE from variances computed by fine quadrature.

const QuadratureRule& fineRule() {
    static const QuadratureRule rule = gaussLegendre(20);
    return rule;
}

/// Var of (f(U) + f(1 − U))/2: one antithetic pair.
double antitheticPairVariance() {
    auto pairMeanSquared = [](double x) { return mc::sqr(0.5 * (f(x) + f(1.0 - x))); };
    return composite(pairMeanSquared, 0.0, 1.0, 400, fineRule()) - mc::sqr(mc::kLectureIntegral);
}

/// Var of f(X)/p(X) for X ~ p: ∫ f²/p − I², integrated segment by segment (p has kinks).
double importanceVariance() {
    const PiecewiseLinearPdf& pdf = importancePdf();
    auto integrand = [&](double x) { return f(x) * f(x) / pdf.pdf(x); };
    double sum = 0.0;
    const int s = PiecewiseLinearPdf::kSegments;
    for (int k = 0; k < s; ++k)
        sum += composite(integrand, double(k) / s, double(k + 1) / s, 100, fineRule());
    return sum - mc::sqr(mc::kLectureIntegral);
}

// ---------------------------------------------------------------------------------------------
// Measurement.

struct Method {
    std::string name;
    std::string color;
    bool randomised;                          ///< false: deterministic, its error is |Q − I|
    std::function<double(int, mc::Rng&)> run; ///< one estimate from n evaluations of f
    std::function<double(int)> predictedRmse; ///< empty where no closed form is used
};

struct Cell {
    int n = 0;
    int seeds = 0;
    double rmse = 0.0;       ///< over seeds, against the exact integral; |error| if deterministic
    double seconds = 0.0;    ///< per estimate, steady_clock, best of the repetitions
    double cpuSeconds = 0.0; ///< per estimate, this thread's CPU time, best of the same batches
};

struct Settings {
    bool quick = false;
    std::string outDir = "out/bench_integrate";
    std::vector<int> sampleCounts;
    int repetitions = 5;           ///< timed batches per cell, at least
    double minBatchSeconds = 2e-3; ///< a timed batch runs at least this long
    double minCellSeconds = 0.1;   ///< more batches until a cell's timing took this long
    int lectureRepetitions = 31;   ///< alternating pairs for the drand48 comparison
    int seedsFor(int n) const {
        if (quick) return 20;
        return n >= 1000000 ? 64 : 200;
    }
};

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

struct Timing {
    double seconds = 1e300, cpuSeconds = 1e300; ///< per call, best batch of each clock
};

/// Seconds per call of `batch(count)` / count: the best batch of at least `repetitions`, more
/// while the cell has taken less than minCellSeconds (on a loaded machine the best of many
/// batches is the one least disturbed). count is chosen so that a batch lasts about
/// minBatchSeconds: a single 10-sample estimate is below the clock's grain.
Timing bestTimePerCall(const std::function<double(int)>& batch, const Settings& settings) {
    auto start = Clock::now();
    gSink = gSink + batch(1); // also warms caches and the branch predictor
    double once = std::max(secondsSince(start), 1e-9);
    int count = int(std::clamp(settings.minBatchSeconds / once, 1.0, 1e7));
    Timing best;
    auto cellStart = Clock::now();
    for (int r = 0; r < 100; ++r) {
        if (r >= settings.repetitions && secondsSince(cellStart) >= settings.minCellSeconds) break;
        double cpuStart = mc::threadCpuSeconds();
        start = Clock::now();
        gSink = gSink + batch(count);
        best.seconds = std::min(best.seconds, secondsSince(start) / count);
        best.cpuSeconds = std::min(best.cpuSeconds, (mc::threadCpuSeconds() - cpuStart) / count);
    }
    return best;
}

Cell measure(const Method& method, int n, const Settings& settings) {
    Cell cell;
    cell.n = n;
    cell.seeds = method.randomised ? settings.seedsFor(n) : 1;
    double sumSquaredError = 0.0;
    for (int s = 0; s < cell.seeds; ++s) {
        mc::Rng rng(mc::mixBits(std::uint64_t(s) + 1), mc::mixBits(std::uint64_t(n)));
        sumSquaredError += mc::sqr(method.run(n, rng) - mc::kLectureIntegral);
    }
    cell.rmse = std::sqrt(sumSquaredError / cell.seeds);

    mc::Rng timingRng(12345, 678);
    Timing timing = bestTimePerCall(
        [&](int count) {
            double acc = 0.0;
            for (int i = 0; i < count; ++i)
                acc += method.run(n, timingRng);
            return acc;
        },
        settings);
    cell.seconds = timing.seconds;
    cell.cpuSeconds = timing.cpuSeconds;
    return cell;
}

// measure() through the render cache (mc/render_cache.h), one entry per method and N: read back,
// timed by an earlier run (*reused set), when this program and the run's settings are that run's.
Cell cachedMeasure(mc::RenderCache& cache, std::size_t m, const Method& method, int n,
                   const Settings& settings, bool* reused) {
    const std::string name = "bench_integrate_m" + std::to_string(m) + "_n" + std::to_string(n);
    const std::string key =
        cache.key({method.name, std::to_string(n), settings.quick ? "quick" : "full"});
    auto parse = [](const std::string& text, Cell& c) {
        std::istringstream in(text);
        in >> c.n >> c.seeds >> c.rmse >> c.seconds >> c.cpuSeconds;
        return !in.fail();
    };
    auto format = [](const Cell& c) {
        char value[200];
        std::snprintf(value, sizeof value, "%d %d %.17g %.17g %.17g", c.n, c.seeds, c.rmse,
                      c.seconds, c.cpuSeconds);
        return std::string(value);
    };
    return mc::cachedCell<Cell>(
        cache, name, key, parse, format, [&] { return measure(method, n, settings); }, reused);
}

/// Samples per second of lab1::integrate (mc::Rng) and of the lecture's drand48 loop, measured
/// alternately so that a change of machine load hits both.
void compareWithLectureLoop(const Settings& settings) {
    const int n = 100000; // 2-3 ms a call: short enough to fit between other processes' turns
    srand48(2024);
    mc::Rng rng(2024, 1);
    double bestSolution = 1e300, bestLecture = 1e300;
    for (int r = 0; r < settings.lectureRepetitions; ++r) {
        auto start = Clock::now();
        gSink = gSink + lab1::integrate(n, rng);
        bestSolution = std::min(bestSolution, secondsSince(start));
        start = Clock::now();
        gSink = gSink + integrate(n);
        bestLecture = std::min(bestLecture, secondsSince(start));
    }
    std::printf("\nSamples per second at N = %d (best of %d, alternating):\n", n,
                settings.lectureRepetitions);
    std::printf("  lab1::integrate (mc::Rng, PCG32)     %8.2f M samples/s\n",
                n / bestSolution * 1e-6);
    std::printf("  lecture's loop (drand48)             %8.2f M samples/s\n",
                n / bestLecture * 1e-6);
    std::printf("  ratio solution / lecture             %8.2f\n", bestLecture / bestSolution);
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

std::string formatScientific(double v) {
    if (!std::isfinite(v)) return "inf";
    char text[32];
    std::snprintf(text, sizeof text, "%.3e", v);
    return text;
}

double efficiency(const Cell& c) {
    double mse = c.rmse * c.rmse;
    return mse > 0.0 ? 1.0 / (mse * c.seconds) : INFINITY;
}

/// "*" where steady_clock exceeds the thread's CPU time by 10%: the thread waited for a core.
std::string waitMark(const Cell& c) {
    return c.seconds > 1.1 * c.cpuSeconds ? "*" : " ";
}

void printTable(const std::vector<Method>& methods, const std::vector<std::vector<Cell>>& cells) {
    std::printf("\n%-18s %8s %5s %10s %10s %10s %8s %10s %10s %9s\n", "estimator", "N", "seeds",
                "RMSE", "predicted", "time/est", "ns/eval", "cpu/est", "1/(MSE t)", "vs plain");
    for (std::size_t m = 0; m < methods.size(); ++m) {
        for (std::size_t i = 0; i < cells[m].size(); ++i) {
            const Cell& c = cells[m][i];
            const Cell& plain = cells[0][i];
            std::string predicted =
                methods[m].predictedRmse ? formatScientific(methods[m].predictedRmse(c.n)) : "-";
            double ratio = efficiency(c) / efficiency(plain);
            std::printf("%-18s %8d %5d %10s %10s %10s %8.2f %10s %10s %9s\n",
                        methods[m].name.c_str(), c.n, c.seeds, formatScientific(c.rmse).c_str(),
                        predicted.c_str(), (formatSeconds(c.seconds) + waitMark(c)).c_str(),
                        c.seconds / c.n * 1e9, formatSeconds(c.cpuSeconds).c_str(),
                        formatScientific(efficiency(c)).c_str(), formatScientific(ratio).c_str());
        }
        std::printf("\n");
    }
    std::printf(
        "* steady_clock time more than 10%% above the thread's CPU time: another process had "
        "the core during every timed batch, so time/est is inflated.\n\n");
}

/// RMSE at an equal time budget: log-log interpolation between a method's measured points.
void printEqualTime(const std::vector<Method>& methods,
                    const std::vector<std::vector<Cell>>& cells) {
    const double budgets[] = {1e-6, 1e-5, 1e-4, 1e-3};
    std::printf("RMSE at equal time per estimate (interpolated in log-log; - outside the measured "
                "range):\n%-18s",
                "estimator");
    for (double b : budgets)
        std::printf(" %10s", formatSeconds(b).c_str());
    std::printf("\n");
    for (std::size_t m = 0; m < methods.size(); ++m) {
        std::printf("%-18s", methods[m].name.c_str());
        for (double b : budgets) {
            std::string text = "-";
            for (std::size_t i = 0; i + 1 < cells[m].size(); ++i) {
                const Cell &a = cells[m][i], &c = cells[m][i + 1];
                if (b < a.seconds || b > c.seconds || a.rmse <= 0.0 || c.rmse <= 0.0) continue;
                double t = std::log(b / a.seconds) / std::log(c.seconds / a.seconds);
                text = formatScientific(a.rmse * std::pow(c.rmse / a.rmse, t));
                break;
            }
            std::printf(" %10s", text.c_str());
        }
        std::printf("\n");
    }
}

// Wider and taller than toSvg's default: 17 decades of error and ten legend rows.
constexpr int kPlotWidth = 860, kPlotHeight = 560;

void writePlots(const std::vector<Method>& methods, const std::vector<std::vector<Cell>>& cells,
                const Settings& settings, bool reused) {
    mc::LogLogPlot byN{"RMSE against samples, ∫₀¹ exp(sin 3x²) dx",
                       "N (evaluations of f)",
                       "RMSE (|error| for Gauss–Legendre)",
                       {}};
    mc::LogLogPlot byTime{"RMSE against time per estimate",
                          "seconds per estimate",
                          "RMSE (|error| for Gauss–Legendre)",
                          {}};
    for (std::size_t m = 0; m < methods.size(); ++m) {
        mc::PlotSeries a, b;
        a.label = b.label = methods[m].name;
        a.color = b.color = methods[m].color;
        for (const Cell& c : cells[m]) {
            a.x.push_back(c.n), a.y.push_back(c.rmse);
            b.x.push_back(c.seconds), b.y.push_back(c.rmse);
        }
        byN.series.push_back(a);
        byTime.series.push_back(b);
    }
    // The plain-MC guide starts at N = 1 (RMSE σ): it widens the x axis by a decade on the left,
    // which keeps mc::toSvg's lower-left legend clear of the data.
    const double nMax = settings.sampleCounts.back(), sigma = std::sqrt(mc::kLectureVariance);
    const double jitterConstant = std::sqrt(mc::kLectureDerivativeEnergy / 12.0);
    byN.series.push_back(mc::guideLine("σ/√N", sigma, -0.5, 1, nMax));
    byN.series.push_back(mc::guideLine("1.16 N^-1.5", jitterConstant, -1.5, 10, nMax, "#bbbbbb"));
    // The same predictions against time, at each estimator's measured cost per evaluation c
    // (its cheapest cell, the one least disturbed by other processes): RMSE = σ √(c/t) and
    // 1.16 (t/c)^-1.5.
    auto costPerEvaluation = [](const std::vector<Cell>& row) {
        double c = 1e300;
        for (const Cell& cell : row)
            c = std::min(c, cell.seconds / cell.n);
        return c;
    };
    const Cell &plain = cells[0].back(), &jittered = cells[1].back();
    double cPlain = costPerEvaluation(cells[0]), cJittered = costPerEvaluation(cells[1]);
    byTime.series.push_back(
        mc::guideLine("σ/√N", sigma * std::sqrt(cPlain), -0.5, cPlain, plain.seconds));
    byTime.series.push_back(mc::guideLine("1.16 N^-1.5", jitterConstant * std::pow(cJittered, 1.5),
                                          -1.5, 10 * cJittered, jittered.seconds, "#bbbbbb"));

    for (auto [plot, name] : {std::pair{&byN, "rmse_vs_n.svg"}, {&byTime, "rmse_vs_time.svg"}}) {
        kProgram.write(settings.outDir, name, mc::toSvg(*plot, kPlotWidth, kPlotHeight));
    }
    // The lecture demo page shows these plots too (mclab-demo gathers section.json files). A
    // measurement: say when its times are an earlier run's.
    const std::string earlier = reused ? " (timed by an earlier run, reused)" : "";
    kProgram.writeSection(
        settings.outDir,
        {"Labs 1-2: time against error",
         "Eight estimators of the same integral: plain Monte Carlo (lab 1), jittered (lab 2), "
         "antithetic pairs, importance sampling, two randomised quasi-random sequences, and "
         "Gauss-Legendre quadrature as the deterministic anchor. Error against samples, and "
         "against seconds on this machine. docs/integration-benchmark.md discusses them.",
         {},
         {{"rmse_vs_n.svg", "Error against samples",
           "RMSE over many seeds (|error| for Gauss-Legendre)."},
          {"rmse_vs_time.svg", "Error against time" + earlier,
           "The same, against the time per estimate."}}});
}

} // namespace

int main(int argc, char** argv) {
    Settings settings;
    kProgram.parse(argc, argv, settings.quick, settings.outDir);
    settings.sampleCounts = {10, 100, 1000, 10000};
    if (settings.quick) {
        settings.repetitions = 2;
        settings.lectureRepetitions = 5;
        settings.minBatchSeconds = 2e-4, settings.minCellSeconds = 0.0;
    } else
        settings.sampleCounts.insert(settings.sampleCounts.end(), {100000, 1000000});

    const QuadratureRule gauss10 = gaussLegendre(10), gauss2 = gaussLegendre(2);
    const double pairVariance = antitheticPairVariance(), isVariance = importanceVariance();
    const double sigma2 = mc::kLectureVariance;

    std::vector<Method> methods = {
        {"plain (lab 1)", "#1f77b4", true, lab1::integrate,
         [=](int n) { return std::sqrt(sigma2 / n); }},
        {"jittered (lab 2)", "#ff7f0e", true, lab2::integrateStratified,
         [](int n) { return std::sqrt(mc::kLectureDerivativeEnergy / 12.0) * std::pow(n, -1.5); }},
        {"antithetic u, 1-u", "#2ca02c", true, integrateAntithetic,
         [=](int n) { return std::sqrt(pairVariance / (n / 2)); }},
        {"importance", "#d62728", true, integrateImportance,
         [=](int n) { return std::sqrt(isVariance / n); }},
        {"golden ratio QMC", "#9467bd", true, integrateKronecker, nullptr},
        {"van der Corput", "#8c564b", true, integrateVanDerCorput, nullptr},
        {"Gauss 10-node", "#e377c2", false,
         [&](int n, mc::Rng&) { return integrateGauss(n, gauss10); }, nullptr},
        {"Gauss 2-node", "#17becf", false,
         [&](int n, mc::Rng&) { return integrateGauss(n, gauss2); }, nullptr},
    };

    std::printf("mclab-bench-integrate: estimators of I = ∫₀¹ exp(sin(3x²)) dx = %.16f%s\n",
                mc::kLectureIntegral, settings.quick ? " (quick run)" : "");
    std::printf("Variances per evaluation of f: plain σ² = %.6f; antithetic 2·Var(pair) = %.6f "
                "(×%.2f less); importance Var(f/p) = %.6f (×%.1f less)\n",
                sigma2, 2.0 * pairVariance, sigma2 / (2.0 * pairVariance), isVariance,
                sigma2 / isVariance);
    std::printf("Importance pdf: ∝ the linear interpolant of f at x = 0, 1/4, 1/2, 3/4, 1, by "
                "inversion. Gauss-Legendre: N/10 panels of 10 nodes, N/2 panels of 2 nodes.\n");
    std::printf(
        "RMSE over seeds has a relative standard error of about 1/√(2·seeds) (5%% at 200).\n");

    auto start = Clock::now();
    std::clock_t cpuStart = std::clock();
    std::vector<std::vector<Cell>> cells(methods.size());
    mc::RenderCache cache(mc::renderCacheBeside(settings.outDir));
    bool reused = false;
    for (std::size_t m = 0; m < methods.size(); ++m)
        for (int n : settings.sampleCounts)
            cells[m].push_back(cachedMeasure(cache, m, methods[m], n, settings, &reused));

    printTable(methods, cells);
    printEqualTime(methods, cells);
    compareWithLectureLoop(settings);
    std::printf("\n");
    std::printf("%s\n", cache.summary().c_str());
    writePlots(methods, cells, settings, reused);
    double wall = secondsSince(start);
    double cpu = double(std::clock() - cpuStart) / CLOCKS_PER_SEC;
    // The benchmark is single-threaded: CPU time below wall time is time other processes had.
    std::printf("total %.1f s; CPU time / wall time %.2f%s\n", wall, cpu / wall,
                cpu / wall < 0.9 ? " (the machine was busy: the times above are inflated)" : "");
    return 0;
}
