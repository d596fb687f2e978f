#include "estimator_checks.h"

#include "mc/plot.h"

#include <algorithm>
#include <cmath>

namespace mc::grade {

std::string describeNonFinite(const std::vector<double>& values, const std::string& what) {
    std::size_t bad = 0, first = 0;
    for (std::size_t i = 0; i < values.size(); ++i)
        if (!std::isfinite(values[i]) && bad++ == 0) first = i;
    if (!bad) return "";
    return std::to_string(bad) + " of " + std::to_string(values.size()) + " " + what +
           " are NaN or Inf (the first is number " + std::to_string(first) + ")";
}

void requireFinite(const std::vector<double>& values, const std::string& what,
                   const std::string& hint) {
    const std::string bad = describeNonFinite(values, what);
    if (!bad.empty()) throw ProbeFailure(Status::Failed, bad + (hint.empty() ? "" : ": " + hint));
}

RmseSlope fitRmseSlope(const std::vector<int>& ns,
                       const std::vector<std::vector<double>>& estimates, double exact) {
    RmseSlope r;
    for (std::size_t k = 0; k < ns.size(); ++k) {
        std::vector<double> sq;
        sq.reserve(estimates[k].size());
        for (double e : estimates[k])
            sq.push_back((e - exact) * (e - exact));
        Summary s = summarize(sq);
        double mse = s.mean;
        // log10 RMSE = ½ log10 MSE; its sd by the delta method: ½ · se(MSE) / (MSE · ln 10).
        double sd = mse > 0 ? 0.5 * s.standardError / (mse * std::log(10.0)) : 0.0;
        r.n.push_back(std::log10(double(ns[k])));
        r.rmse.push_back(std::sqrt(mse));
        r.logSd.push_back(std::max(sd, 1e-3 / std::log(10.0)));
    }
    std::vector<double> logRmse;
    for (double v : r.rmse)
        logRmse.push_back(v > 0 ? std::log10(v) : -300.0);
    r.fit = fitLine(r.n, logRmse, r.logSd);
    return r;
}

std::string rmsePlotSvg(const std::vector<int>& ns, const RmseSlope& measured, double c,
                        double exponent, const std::string& title) {
    mc::PlotSeries yours{"your code: RMSE over the runs", {}, measured.rmse, "#1f77b4"};
    for (int n : ns)
        yours.x.push_back(n);
    mc::LogLogPlot plot{
        title,
        "samples n",
        "RMSE",
        {yours, mc::guideLine("expected " + num(c) + " n^" + num(exponent), c, exponent,
                              double(ns.front()), double(ns.back()), "#d62728")}};
    return mc::toSvg(plot);
}

std::string describeMean(const Summary& s, double expected) {
    return "mean " + num(s.mean) + " ± " + num(s.standardError) + " vs " + num(expected);
}

} // namespace mc::grade
