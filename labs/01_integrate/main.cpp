// Lab 1 driver (given): prints the lecture's "Monte Carlo Integration" table and writes a
// convergence plot of your estimator.
//
//   lab01_integrate [--out DIR] [--seed S] [--quick]

#include "../common/driver.h"
#include "integrate.h"
#include "mc/math.h"
#include "mc/plot.h"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace {

// The lecture's single drand48 runs, for comparison: N = 1 … 100000.
const double kLectureTable[] = {2.75039, 1.9893, 1.79139, 1.75146, 1.77313, 1.77862};

// The lecture's own runs on the convergence plot: the error of each single run (one run
// scatters about the RMSE line).
mc::PlotSeries lectureErrors(double nMax) {
    mc::PlotSeries s{"the lecture's single runs, |error|", {}, {}, "#9467bd"};
    double n = 1;
    for (double value : kLectureTable) {
        if (n <= nMax) {
            s.x.push_back(n);
            s.y.push_back(std::fabs(value - mc::kLectureIntegral));
        }
        n *= 10;
    }
    return s;
}

std::string lectureTable(std::uint64_t seed) {
    std::string text;
    char line[160];
    std::snprintf(line, sizeof line, "%8s  %12s  %12s  %12s  %10s\n", "N", "estimate", "|error|",
                  "std. error", "lecture");
    text += line;
    int n = 1;
    for (int row = 0; row <= 6; ++row, n *= 10) {
        mc::Rng rng(seed, std::uint64_t(row));
        double value;
        std::string se = "-";
        if (n == 1) {
            value = lab1::integrate(n, rng);
        } else {
            lab1::Estimate e = lab1::integrateWithError(n, rng);
            value = e.value;
            char buf[32];
            std::snprintf(buf, sizeof buf, "%.6f", e.standardError);
            se = buf;
        }
        std::string lecture = row < 6 ? std::to_string(kLectureTable[row]).substr(0, 7) : "-";
        std::snprintf(line, sizeof line, "%8d  %12.6f  %12.6f  %12s  %10s\n", n, value,
                      std::fabs(value - mc::kLectureIntegral), se.c_str(), lecture.c_str());
        text += line;
    }
    return text;
}

void run(const lab::DriverOptions& options) {
    const std::string table = lectureTable(options.seed);
    std::printf("Monte Carlo integration of exp(sin(3x^2)) over [0,1]; exact value %.16f\n\n%s\n",
                mc::kLectureIntegral, table.c_str());
    lab::writeOutputFile(options.outDir, "table.txt", table);

    const int runs = options.quick ? 40 : 400;
    mc::PlotSeries measured{"plain Monte Carlo, integrate(N): RMSE over " + std::to_string(runs) +
                                " seeds",
                            {},
                            {},
                            "#1f77b4"};
    std::printf("\n%8s  %12s  %14s\n", "N", "RMSE", "sigma/sqrt(N)");
    for (int n : {1, 3, 10, 30, 100, 300, 1000, 3000, 10000, 30000, 100000}) {
        if (options.quick && n > 10000) break;
        double e = lab::rmseOverRuns(lab1::integrate, n, runs, options.seed);
        measured.x.push_back(n);
        measured.y.push_back(e);
        std::printf("%8d  %12.3e  %14.3e\n", n, e, std::sqrt(mc::kLectureVariance / n));
    }
    const double nMax = measured.x.back();
    mc::LogLogPlot plot{
        "Lab 1: plain Monte Carlo converges as N^-1/2",
        "samples N",
        "RMSE",
        {measured,
         mc::guideLine("sigma N^-1/2 (theory)", std::sqrt(mc::kLectureVariance), -0.5, 1, nMax),
         lectureErrors(nMax)}};
    lab::writeOutputFile(options.outDir, "convergence.svg", mc::toSvg(plot));

    lab::writeSection(
        options.outDir,
        {"Lab 1: Monte Carlo integration",
         "The estimate (1/N) sum f(X_i) of the integral of exp(sin(3x^2)) over [0,1], X_i "
         "uniform: one run per N, as in the lecture's table, and the root-mean-square error "
         "over many runs, which falls as sigma / sqrt(N) with sigma = 0.6002.",
         {{"Monte Carlo integration (single runs)", table}},
         {{"convergence.svg", "Convergence",
           "RMSE against N on log-log axes: a line of slope -1/2."}}});
}

// A function not written yet stops the program (runDriver names it and the file); the demo page
// still lists the lab, saying which function it stopped at.
void runListed(const lab::DriverOptions& options) {
    try {
        run(options);
    } catch (const mc::NotImplemented& e) {
        const std::string name = e.function().substr(e.function().rfind(':') + 1);
        lab::writeSection(options.outDir,
                          {"Lab 1: " + name + " not written yet",
                           std::string(e.what()) +
                               ": write it in labs/01_integrate/integrate.cpp, then run "
                               "./mclab demo again to see its table and convergence plot here.",
                           {},
                           {}});
        throw;
    }
}

} // namespace

int main(int argc, char** argv) {
    lab::DriverOptions options =
        lab::parseDriverOptions(argc, argv, "lab01_integrate", "out/01_integrate");
    return lab::runDriver(options, "labs/01_integrate/integrate.cpp", runListed);
}
