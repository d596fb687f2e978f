// Lab 2 driver (given): prints the lecture's "Stratified Sampling" table, writes a convergence
// plot of your jittered estimator, and a picture of your 2D jittered set.
//
//   lab02_stratify [--out DIR] [--seed S] [--quick]

#include "../common/driver.h"
#include "mc/math.h"
#include "mc/plot.h"
#include "stratify.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

namespace {

// The lecture's single drand48 runs: N = 1 … 100000.
const double kLectureTable[] = {2.70457, 1.72858, 1.77925, 1.77606, 1.77610, 1.77610};

// The lecture's own runs on the convergence plot: the error of each single run, where it is
// larger than the 5 decimals the lecture printed can resolve (its 1.77610 at N = 10^4 and 10^5
// is exact to them).
mc::PlotSeries lectureErrors(double nMax) {
    mc::PlotSeries s{"the lecture's single runs, |error|", {}, {}, "#9467bd"};
    double n = 1;
    for (double value : kLectureTable) {
        const double error = std::fabs(value - mc::kLectureIntegral);
        if (n <= nMax && error > 5e-6) {
            s.x.push_back(n);
            s.y.push_back(error);
        }
        n *= 10;
    }
    return s;
}

std::string lectureTable(std::uint64_t seed) {
    std::string text;
    char line[160];
    std::snprintf(line, sizeof line, "%8s  %14s  %12s  %12s  %10s\n", "N", "estimate", "|error|",
                  "RMSE (theory)", "lecture");
    text += line;
    int n = 1;
    for (int row = 0; row <= 6; ++row, n *= 10) {
        mc::Rng rng(seed, std::uint64_t(row));
        double value = lab2::integrateStratified(n, rng);
        // The asymptotic 1.1612 N^-1.5 overstates the error at N = 1, where jittered sampling
        // is plain Monte Carlo: sigma = 0.6002.
        double theory = n == 1 ? std::sqrt(mc::kLectureVariance)
                               : std::sqrt(mc::kLectureDerivativeEnergy / 12.0) * std::pow(n, -1.5);
        std::string lecture = row < 6 ? std::to_string(kLectureTable[row]).substr(0, 7) : "-";
        std::snprintf(line, sizeof line, "%8d  %14.8f  %12.3e  %12.3e  %10s\n", n, value,
                      std::fabs(value - mc::kLectureIntegral), theory, lecture.c_str());
        text += line;
    }
    return text;
}

// The 2D jittered set as an SVG: the cell grid and one dot per point.
std::string jitteredPicture(int nx, int ny, std::uint64_t seed) {
    mc::Rng rng(seed, 77);
    std::vector<mc::Vec2> points = lab2::jittered2D(nx, ny, rng);
    const double size = 360, pad = 10;
    std::ostringstream svg;
    svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << size + 2 * pad << "\" height=\""
        << size + 2 * pad << "\"><rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    for (int i = 0; i <= nx; ++i)
        svg << "<line x1=\"" << pad + size * i / nx << "\" y1=\"" << pad << "\" x2=\""
            << pad + size * i / nx << "\" y2=\"" << pad + size << "\" stroke=\"#ccc\"/>\n";
    for (int j = 0; j <= ny; ++j)
        svg << "<line x1=\"" << pad << "\" y1=\"" << pad + size * j / ny << "\" x2=\"" << pad + size
            << "\" y2=\"" << pad + size * j / ny << "\" stroke=\"#ccc\"/>\n";
    for (const mc::Vec2& p : points)
        svg << "<circle cx=\"" << pad + size * p.x << "\" cy=\"" << pad + size * (1.0 - p.y)
            << "\" r=\"2.5\" fill=\"#1f77b4\"/>\n";
    svg << "</svg>\n";
    return svg.str();
}

void run(const lab::DriverOptions& options) {
    const std::string table = lectureTable(options.seed);
    std::printf("Jittered stratified integration of exp(sin(3x^2)) over [0,1]; exact %.16f\n\n%s\n",
                mc::kLectureIntegral, table.c_str());
    lab::writeOutputFile(options.outDir, "table.txt", table);

    const int runs = options.quick ? 40 : 400;
    mc::PlotSeries measured{"jittered, integrateStratified(N): RMSE over " + std::to_string(runs) +
                                " seeds",
                            {},
                            {},
                            "#2ca02c"};
    for (int n : {1, 3, 10, 30, 100, 300, 1000, 3000, 10000, 30000, 100000}) {
        if (options.quick && n > 10000) break;
        measured.x.push_back(n);
        measured.y.push_back(lab::rmseOverRuns(lab2::integrateStratified, n, runs, options.seed));
    }
    const double nMax = measured.x.back();
    mc::LogLogPlot plot{
        "Lab 2: jittered sampling converges as N^-3/2",
        "samples N",
        "RMSE",
        {measured,
         mc::guideLine("sigma N^-1/2 (plain Monte Carlo)", std::sqrt(mc::kLectureVariance), -0.5, 1,
                       nMax),
         mc::guideLine("1.1612 N^-3/2 (jittered, theory)", 1.1612, -1.5, 1, nMax, "#d62728"),
         lectureErrors(nMax)}};
    lab::writeOutputFile(options.outDir, "convergence.svg", mc::toSvg(plot));
    lab::writeOutputFile(options.outDir, "jittered_8x5.svg", jitteredPicture(8, 5, options.seed));

    lab::writeSection(
        options.outDir,
        {"Lab 2: stratified sampling",
         "One jittered sample in each of N equal strata: the error falls as N^-3/2 for this "
         "smooth integrand, against plain Monte Carlo's N^-1/2.",
         {{"Stratified sampling (single runs)", table}},
         {{"convergence.svg", "Convergence", "RMSE of the jittered estimate against N."},
          {"jittered_8x5.svg", "A 2D jittered set",
           "8 x 5 cells, one point in each: lab 4's light samples."}}});
}

// A function not written yet stops the program (runDriver names it and the file); the demo page
// still lists the lab, saying which function it stopped at.
void runListed(const lab::DriverOptions& options) {
    try {
        run(options);
    } catch (const mc::NotImplemented& e) {
        const std::string name = e.function().substr(e.function().rfind(':') + 1);
        lab::writeSection(
            options.outDir,
            {"Lab 2: " + name + " not written yet",
             std::string(e.what()) +
                 ": write it in labs/02_stratify/stratify.cpp, then run "
                 "./mclab demo again to see its table, convergence plot and jittered set here.",
             {},
             {}});
        throw;
    }
}

} // namespace

int main(int argc, char** argv) {
    lab::DriverOptions options =
        lab::parseDriverOptions(argc, argv, "lab02_stratify", "out/02_stratify");
    return lab::runDriver(options, "labs/02_stratify/stratify.cpp", runListed);
}
