#include "estimator_checks.h"

#include "mc/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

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

namespace {

bool within(double value, double want, double relTolerance) {
    return std::fabs(value - want) <= relTolerance * std::fabs(want);
}

} // namespace

bool checkRecomputed(TestResult& r, const std::vector<double>& handed,
                     const std::function<Recomputed(std::size_t r)>& recompute, double relTolerance,
                     const std::string& function, const std::string& formula, std::size_t picks) {
    if (r.status != Status::Passed) return true;
    const std::vector<std::size_t> chosen = replayPicks(handed.size(), picks);
    for (std::size_t k : chosen) {
        const Recomputed want = recompute(k);
        bool match = false;
        for (double w : want.conforming)
            match = match || within(handed[k], w, relTolerance);
        if (match) continue;
        std::string wanted;
        for (std::size_t i = 0; i < want.conforming.size(); ++i)
            if (std::find(want.conforming.begin(), want.conforming.begin() + long(i),
                          want.conforming[i]) == want.conforming.begin() + long(i))
                wanted += (wanted.empty() ? "" : " or ") + exactText(want.conforming[i]);
        r.status = Status::Failed;
        r.summary = "the values handed over are not what " + function +
                    " computes from the generator it was given: replicate " + std::to_string(k) +
                    " gave " + exactText(handed[k]) + ", but " + formula +
                    " from that replicate's generator is " + wanted;
        r.details.push_back("FAIL  replay: the grader recomputed " + std::to_string(chosen.size()) +
                            " of " + std::to_string(handed.size()) +
                            " replicates (chosen after the answers came in) to a relative " +
                            num(relTolerance) + "; replicate " + std::to_string(k) +
                            " does not match");
        r.diagnosis.clear();
        for (const auto& [description, value] : want.mistakes)
            if (within(handed[k], value, relTolerance)) {
                r.diagnosis = description;
                break;
            }
        if (r.diagnosis.empty())
            r.diagnosis = function + " does not return " + formula +
                          ": it uses a random source other than the rng argument, draws its "
                          "numbers in another order or another number of them, or computes "
                          "something else from them";
        return false;
    }
    r.details.push_back(
        "ok    replay: " + std::to_string(chosen.size()) + " of " + std::to_string(handed.size()) +
        " replicates recomputed from their generators match to a relative " + num(relTolerance));
    return true;
}

std::vector<std::string> probeArgs(const std::string& command, int n, int reps,
                                   std::uint64_t seed) {
    return {command, "n=" + std::to_string(n), "reps=" + std::to_string(reps),
            "seed=" + std::to_string(seed)};
}

namespace {

// The catalogued mistake whose predicted means fit every observed mean. An entry whose
// estimates were NaN or Inf (finite[k] false) fits a mistake that predicts a non-finite mean
// there, such as n/(n - 1) at n = 1. A zero spread (a deterministic estimate) is compared to
// 1e-9 (relative, or absolute below 1), which allows for a different summation order.
std::string diagnoseMeans(const std::vector<int>& ns, const std::vector<Summary>& observed,
                          const std::vector<bool>& finite,
                          const std::vector<MeanMistake>& mistakes) {
    for (const MeanMistake& m : mistakes) {
        bool fits = true, anyFinite = false;
        for (std::size_t k = 0; k < ns.size() && fits; ++k) {
            double predicted = m.mean(ns[k]);
            if (!finite[k]) {
                fits = !std::isfinite(predicted);
                continue;
            }
            anyFinite = true;
            double se =
                std::max(observed[k].standardError, 1e-9 * std::max(std::fabs(predicted), 1.0));
            fits = std::isfinite(predicted) && std::fabs(observed[k].mean - predicted) < 6.0 * se;
        }
        if (fits && anyFinite) return m.description;
    }
    bool allConstant = true;
    for (std::size_t k = 0; k < ns.size(); ++k)
        allConstant = allConstant && finite[k] && observed[k].variance == 0.0;
    if (allConstant) {
        // Described, not named: which deterministic rule it is, the means do not say.
        bool same = true;
        for (std::size_t k = 1; k < ns.size(); ++k)
            same = same && observed[k].mean == observed[0].mean;
        return "every run gives the same estimate" +
               (same ? std::string(", ") + exactText(observed[0].mean) + ", at every n" : "") +
               ": the random numbers are not used";
    }
    return "";
}

} // namespace

void checkUnbiased(TestContext& ctx, TestResult& r, const UnbiasedCheck& check) {
    const std::vector<int> ns = ctx.spec().params.at("n").get<std::vector<int>>();
    const std::vector<int> reps = ctx.spec().params.at("reps").get<std::vector<int>>();
    if (reps.size() != ns.size())
        throw std::runtime_error("test '" + ctx.spec().id +
                                 "': params.n and params.reps must have the same length");
    Verdicts v;
    std::vector<Summary> observed;
    std::vector<bool> finite;
    std::string firstNonFinite;
    std::vector<std::vector<double>> runs;
    for (std::size_t k = 0; k < ns.size(); ++k) {
        ctx.run(probeArgs(check.command, ns[k], reps[k], ctx.seed() + k));
        const std::vector<double>& e = ctx.values("estimates", std::size_t(reps[k]));
        if (check.replay) runs.push_back(e);
        Summary s = summarize(e);
        observed.push_back(s);
        // NaN or Inf fails this entry without a t-test (one comparison fewer than declared:
        // only ever for wrong code), and the others still run, for the diagnosis.
        const std::string bad =
            describeNonFinite(e, check.function + "(" + std::to_string(ns[k]) + ") estimates");
        finite.push_back(bad.empty());
        if (!bad.empty()) {
            v.check(false, "n = " + std::to_string(ns[k]) + ": " + bad, r.details);
            if (firstNonFinite.empty()) firstNonFinite = bad;
            continue;
        }
        const double floor = check.varianceFloor ? check.varianceFloor(ns[k]) : 0.0;
        Verdict t = judge(tTest(s, check.exact, Tail::TwoSided, floor), ctx.alpha());
        v.check(t.pass,
                "n = " + std::to_string(ns[k]) + ", " + std::to_string(reps[k]) +
                    " runs: " + describeMean(s, check.exact) + ", " + t.text,
                r.details);
    }
    r.status = v.passed ? Status::Passed : Status::Failed;
    r.summary = v.passed ? check.passed : firstNonFinite.empty() ? check.failed : firstNonFinite;
    if (!v.passed) r.diagnosis = diagnoseMeans(ns, observed, finite, check.mistakes);
    for (std::size_t k = 0; k < runs.size() && r.status == Status::Passed; ++k)
        check.replay(r, runs[k], ns[k], ctx.seed() + k);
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
    // The mean and the expected value to a tenth of the standard error: a mean a t-test rejects
    // never prints as the expected value. Without spread, as many digits as tell them apart.
    const auto [mean, want] =
        s.standardError > 0.0 && std::isfinite(s.standardError)
            ? std::pair{numTo(s.mean, s.standardError), numTo(expected, s.standardError)}
            : numPair(s.mean, expected);
    return "mean " + mean + " ± " + num(s.standardError, 2) + " vs " + want;
}

} // namespace mc::grade
