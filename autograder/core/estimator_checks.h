// Checks shared by the labs whose students write an estimator of a known integral: finiteness,
// unbiasedness, and the convergence rate of the RMSE.
#pragma once

#include "lab_test.h"
#include "stats/stats.h"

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

/// The measured RMSE against n beside the expected c·n^exponent, as an SVG for the HTML report.
std::string rmsePlotSvg(const std::vector<int>& ns, const RmseSlope& measured, double c,
                        double exponent, const std::string& title);

/// "mean 1.9734 ± 0.0012 vs 1.7761" for a report line.
std::string describeMean(const Summary& s, double expected);

} // namespace mc::grade
