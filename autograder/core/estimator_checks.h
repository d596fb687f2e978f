// Checks shared by the labs whose students write an estimator of a known integral: finiteness,
// unbiasedness, and the convergence rate of the RMSE.
#pragma once

#include "lab_test.h"
#include "stats/stats.h"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace mc::grade {

/// Fails the test (ProbeFailure, "garbage") when any value is NaN or ±Inf, saying how many and
/// where the first is. `what` names the values in the message, e.g. "integrate(1) estimates".
void requireFinite(const std::vector<double>& values, const std::string& what,
                   const std::string& hint = "");

/// requireFinite's message ("3 of 100 <what> are NaN or Inf (the first is number 7)"), or ""
/// when every value is finite: for a test that records the failure and goes on to diagnose it.
std::string describeNonFinite(const std::vector<double>& values, const std::string& what);

/// The RMSE against `exact` of each set of replicate estimates, and a weighted fit of
/// log10 RMSE against log10 n. The weights come from each point's own standard error (delta
/// method on the mean of squared errors, with the sample's fourth moment), floored at 0.1% so a
/// deterministic estimator gets a finite, tiny error bar instead of none.
struct RmseSlope {
    std::vector<double> n, rmse, logSd;
    LineFit fit;
};
RmseSlope fitRmseSlope(const std::vector<int>& ns,
                       const std::vector<std::vector<double>>& estimates, double exact);

/// A catalogued mistake that shows in the mean: its description, and the mean it gives at n.
struct MeanMistake {
    const char* description;
    std::function<double(int n)> mean;
};

/// What checkUnbiased needs to know about one lab's estimator.
struct UnbiasedCheck {
    std::string command;  ///< the probe command that hands over "estimates", e.g. "integrate"
    std::string function; ///< how reports name it, e.g. "integrate"
    double exact;         ///< the integral it estimates
    /// The variance the t-test assumes at least (so that a deterministic rule, with zero spread,
    /// is judged against a realistic error); 0 for none.
    std::function<double(int n)> varianceFloor;
    std::vector<MeanMistake> mistakes;
    std::string passed, failed; ///< the summary line either way
    /// The replay check of each run's estimates (n and seed of the run), e.g. checkRecomputed,
    /// made when the statistics passed; empty for none.
    std::function<bool(TestResult& r, const std::vector<double>& estimates, int n,
                       std::uint64_t seed)>
        replay;
};

/// The unbiasedness test of an estimator lab: for each entry of params "n" (with "reps"), many
/// independent estimates, a t-test of their mean against the exact value at ctx.alpha() (one
/// check per entry; an entry with NaN or Inf estimates fails without one). On failure, names
/// the first catalogued mistake whose predicted means fit every entry (|error| < 6 standard
/// errors), or a deterministic estimator when every run gave the same value.
void checkUnbiased(TestContext& ctx, TestResult& r, const UnbiasedCheck& check);

/// What a conforming solution returns for one replicate (one value, or a few where the contract
/// allows a few ways), and what known mistakes return from the same generator (to name one when
/// the values match none of the conforming ones).
struct Recomputed {
    std::vector<double> conforming;
    std::vector<std::pair<std::string, double>> mistakes;
};

/// The replay check of an estimator whose contract fixes how it uses its generator (labs 1 and
/// 2), for a test whose other checks passed (r.status Passed; otherwise it does nothing): for
/// replayPicks(handed.size(), picks) replicates r, `recompute(r)` recomputes from replicate r's
/// generator, and handed[r] must be within `relTolerance` (relative) of a conforming value. On a
/// mismatch the test fails: summary "the values handed over are not what <function> computes
/// from the generator it was given: ...", and the diagnosis names a mistake whose value matched.
/// Returns whether every replayed replicate matched.
bool checkRecomputed(TestResult& r, const std::vector<double>& handed,
                     const std::function<Recomputed(std::size_t r)>& recompute, double relTolerance,
                     const std::string& function, const std::string& formula,
                     std::size_t picks = 32);

/// The probe arguments {command, "n=N", "reps=R", "seed=S"}.
std::vector<std::string> probeArgs(const std::string& command, int n, int reps, std::uint64_t seed);

/// The measured RMSE against n beside the expected c·n^exponent, as an SVG for the HTML report.
std::string rmsePlotSvg(const std::vector<int>& ns, const RmseSlope& measured, double c,
                        double exponent, const std::string& title);

/// "mean 1.9734 ± 0.0012 vs 1.7761" for a report line: the mean and the expected value with the
/// digits that resolve a tenth of the standard error (or, with none, that tell them apart).
std::string describeMean(const Summary& s, double expected);

} // namespace mc::grade
