#include "stats.h"

#include <algorithm>
#include <boost/math/distributions/binomial.hpp>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace mc::grade {

namespace {

namespace bm = boost::math;

constexpr double kMaxDouble = std::numeric_limits<double>::max();

HypothesisTest invalid(std::string test, std::string reason) {
    HypothesisTest r;
    r.test = std::move(test);
    r.label = "no statistic";
    r.reason = std::move(reason);
    return r;
}

/// A statistic that overflowed is replaced by ±DBL_MAX: its p-value is then the correct limit.
double finiteStatistic(double value) {
    if (std::isinf(value)) return value > 0 ? kMaxDouble : -kMaxDouble;
    return value;
}

std::string dofText(double dof) {
    if (dof == std::floor(dof) && dof < 1e15) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.0f", dof);
        return buf;
    }
    return formatNumber(dof);
}

/// p-value of a statistic under a distribution symmetric about 0 (normal, Student's t).
template <class Distribution>
double symmetricP(const Distribution& dist, double stat, Tail tail) {
    switch (tail) {
    case Tail::Greater:
        return bm::cdf(bm::complement(dist, stat));
    case Tail::Less:
        return bm::cdf(dist, stat);
    case Tail::TwoSided:
    default:
        return std::min(1.0, 2.0 * bm::cdf(bm::complement(dist, std::fabs(stat))));
    }
}

/// p-value of a statistic under a distribution on [0, ∞) (χ², F): the two-sided p is twice the
/// smaller tail.
template <class Distribution>
double asymmetricP(const Distribution& dist, double stat, Tail tail) {
    double lower = bm::cdf(dist, stat);
    double upper = bm::cdf(bm::complement(dist, stat));
    switch (tail) {
    case Tail::Greater:
        return upper;
    case Tail::Less:
        return lower;
    case Tail::TwoSided:
    default:
        return std::min(1.0, 2.0 * std::min(lower, upper));
    }
}

/// Fills in r.p from computeP, turning any Boost.Math error or non-finite p into an invalid
/// result rather than letting it escape or become NaN.
template <class ComputeP>
HypothesisTest finish(HypothesisTest r, ComputeP computeP) {
    try {
        double p = computeP();
        if (!std::isfinite(p))
            return invalid(r.test, "the p-value came out non-finite for statistic " +
                                       formatNumber(r.statistic) + " (mcgrade_stats bug)");
        r.p = std::clamp(p, 0.0, 1.0);
        r.valid = true;
        return r;
    } catch (const std::exception& e) {
        return invalid(r.test, std::string("Boost.Math failed: ") + e.what());
    }
}

/// Empty if the sample can be tested, else why not.
std::string sampleProblem(const Summary& s, std::size_t minN, const std::string& what) {
    if (s.nonFinite > 0)
        return what + " has " + std::to_string(s.nonFinite) + " NaN or Inf value(s) (of " +
               std::to_string(s.n + s.nonFinite) +
               "): the code under test produced a non-finite estimate";
    if (s.n < minN)
        return what + " has " + std::to_string(s.n) + " value(s); this test needs at least " +
               std::to_string(minN);
    return {};
}

std::string tailText(Tail tail) {
    switch (tail) {
    case Tail::Greater:
        return " (one-sided, greater)";
    case Tail::Less:
        return " (one-sided, less)";
    case Tail::TwoSided:
    default:
        return "";
    }
}

bool allFinite(const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

} // namespace

// ---------------------------------------------------------------------------------------------

std::string formatNumber(double value, int significantDigits) {
    if (std::isnan(value)) return "NaN";
    if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
    if (value == 0) return "0";
    int digits = std::clamp(significantDigits, 1, 17);
    char buf[64];
    double magnitude = std::fabs(value);
    if (magnitude >= 1e-3 && magnitude < 1e6) {
        std::snprintf(buf, sizeof buf, "%.*g", digits, value);
    } else {
        std::snprintf(buf, sizeof buf, "%.*e", digits - 1, value);
    }
    // Shorten the exponent: "1.2e-07" → "1.2e-7", "3.4e+08" → "3.4e8".
    std::string text = buf;
    std::size_t e = text.find('e');
    if (e == std::string::npos) return text;
    std::string mantissa = text.substr(0, e);
    std::string exponent = text.substr(e + 1);
    bool negative = !exponent.empty() && exponent[0] == '-';
    if (!exponent.empty() && (exponent[0] == '-' || exponent[0] == '+')) exponent.erase(0, 1);
    exponent.erase(0, std::min(exponent.find_first_not_of('0'), exponent.size() - 1));
    return mantissa + "e" + (negative ? "-" : "") + exponent;
}

Verdict judge(const HypothesisTest& result, double alpha) {
    if (!(alpha > 0 && alpha < 1))
        throw std::invalid_argument("mc::grade::judge: alpha must be in (0, 1), got " +
                                    formatNumber(alpha));
    Verdict v;
    if (!result.valid) {
        v.pass = false;
        v.text = "invalid: " + result.reason;
        return v;
    }
    v.pass = result.p >= alpha;
    v.text = result.label + " (p = " + formatNumber(result.p, 2) + (v.pass ? " ≥" : " <") +
             " α = " + formatNumber(alpha, 2) + ")";
    return v;
}

// ---------------------------------------------------------------------------------------------

double sidakPerTestAlpha(double alphaFamily, std::size_t k) {
    if (!(alphaFamily > 0 && alphaFamily < 1) || k == 0)
        throw std::invalid_argument("mc::grade::sidakPerTestAlpha: need alphaFamily in (0, 1) "
                                    "and k >= 1, got alphaFamily = " +
                                    formatNumber(alphaFamily) + ", k = " + std::to_string(k));
    return -std::expm1(std::log1p(-alphaFamily) / static_cast<double>(k));
}

double sidakFamilyAlpha(double alphaPerTest, std::size_t k) {
    if (!(alphaPerTest > 0 && alphaPerTest < 1) || k == 0)
        throw std::invalid_argument("mc::grade::sidakFamilyAlpha: need alphaPerTest in (0, 1) "
                                    "and k >= 1, got alphaPerTest = " +
                                    formatNumber(alphaPerTest) + ", k = " + std::to_string(k));
    return -std::expm1(std::log1p(-alphaPerTest) * static_cast<double>(k));
}

// ---------------------------------------------------------------------------------------------

void RunningSummary::add(double value) {
    if (!std::isfinite(value)) {
        ++nonFinite_;
        return;
    }
    // Values are taken relative to the first one, so a large common offset (1e9 + noise) costs
    // no precision in the running mean. Pébay (2008), single-value update; the order M4, M3, M2
    // uses the old lower sums.
    if (n_ == 0) shift_ = value;
    value -= shift_;
    double n1 = static_cast<double>(n_);
    ++n_;
    double n = static_cast<double>(n_);
    double delta = value - mean_;
    double deltaN = delta / n;
    double deltaN2 = deltaN * deltaN;
    double term1 = delta * deltaN * n1;
    mean_ += deltaN;
    m4_ += term1 * deltaN2 * (n * n - 3 * n + 3) + 6 * deltaN2 * m2_ - 4 * deltaN * m3_;
    m3_ += term1 * deltaN * (n - 2) - 3 * deltaN * m2_;
    m2_ += term1;
}

void RunningSummary::merge(const RunningSummary& other) {
    nonFinite_ += other.nonFinite_;
    if (other.n_ == 0) return;
    if (n_ == 0) {
        std::size_t keep = nonFinite_;
        *this = other;
        nonFinite_ = keep;
        return;
    }
    // Chan, Golub & LeVeque / Pébay: combine the central sums of two disjoint parts.
    double na = static_cast<double>(n_), nb = static_cast<double>(other.n_);
    double n = na + nb;
    double delta = (other.shift_ - shift_) + (other.mean_ - mean_);
    double delta2 = delta * delta;
    double m4 = m4_ + other.m4_ +
                delta2 * delta2 * na * nb * (na * na - na * nb + nb * nb) / (n * n * n) +
                6 * delta2 * (na * na * other.m2_ + nb * nb * m2_) / (n * n) +
                4 * delta * (na * other.m3_ - nb * m3_) / n;
    double m3 = m3_ + other.m3_ + delta * delta2 * na * nb * (na - nb) / (n * n) +
                3 * delta * (na * other.m2_ - nb * m2_) / n;
    double m2 = m2_ + other.m2_ + delta2 * na * nb / n;
    mean_ += delta * nb / n;
    m2_ = m2;
    m3_ = m3;
    m4_ = m4;
    n_ += other.n_;
}

Summary RunningSummary::summary() const {
    Summary s;
    s.n = n_;
    s.nonFinite = nonFinite_;
    s.mean = shift_ + mean_;
    if (n_ >= 2) {
        s.variance = std::max(0.0, m2_) / static_cast<double>(n_ - 1);
        s.standardError = std::sqrt(s.variance / static_cast<double>(n_));
    }
    if (n_ > 0) s.fourthMoment = std::max(0.0, m4_) / static_cast<double>(n_);
    return s;
}

Summary summarize(const std::vector<double>& values) {
    RunningSummary acc;
    for (double v : values)
        acc.add(v);
    return acc.summary();
}

// ---------------------------------------------------------------------------------------------

HypothesisTest zTest(double mean, double expected, double standardError, Tail tail) {
    const std::string name = "z-test" + tailText(tail);
    if (!std::isfinite(mean) || !std::isfinite(expected) || !std::isfinite(standardError))
        return invalid(name, "non-finite input: mean = " + formatNumber(mean) +
                                 ", expected = " + formatNumber(expected) +
                                 ", standard error = " + formatNumber(standardError));
    if (!(standardError > 0))
        return invalid(name, "standard error is " + formatNumber(standardError) +
                                 "; a z-test needs a positive one");
    HypothesisTest r;
    r.test = name;
    r.statistic = finiteStatistic((mean - expected) / standardError);
    r.label = "z = " + formatNumber(r.statistic);
    return finish(r, [&] { return symmetricP(bm::normal(), r.statistic, tail); });
}

HypothesisTest tTest(const Summary& sample, double reference, Tail tail, double varianceFloor) {
    const std::string name = "one-sample t-test" + tailText(tail);
    if (std::string why = sampleProblem(sample, 2, "the sample"); !why.empty())
        return invalid(name, why);
    if (!std::isfinite(reference) || !std::isfinite(varianceFloor) || varianceFloor < 0)
        return invalid(name, "reference " + formatNumber(reference) + " or variance floor " +
                                 formatNumber(varianceFloor) + " is not a finite value ≥ 0");
    double variance = std::max(sample.variance, varianceFloor);
    if (!(variance > 0))
        return invalid(name, "all " + std::to_string(sample.n) +
                                 " values are equal (zero variance); a t-test cannot judge a "
                                 "constant, pass a varianceFloor if that is intended");
    HypothesisTest r;
    r.test = name;
    r.dof = static_cast<double>(sample.n - 1);
    r.statistic = finiteStatistic((sample.mean - reference) /
                                  std::sqrt(variance / static_cast<double>(sample.n)));
    r.label = "t(" + dofText(r.dof) + ") = " + formatNumber(r.statistic);
    return finish(r, [&] { return symmetricP(bm::students_t(r.dof), r.statistic, tail); });
}

HypothesisTest tTestWithin(const Summary& sample, double reference, double allowance) {
    if (!std::isfinite(allowance) || allowance < 0)
        return invalid("one-sample t-test against an interval",
                       "the allowance " + formatNumber(allowance) + " is not a finite value ≥ 0");
    if (!std::isfinite(reference) || !std::isfinite(sample.mean))
        return tTest(sample, reference); // invalid, with tTest's reason
    const double nearest = std::clamp(sample.mean, reference - allowance, reference + allowance);
    HypothesisTest r = tTest(sample, nearest);
    r.test = "one-sample t-test against an interval";
    if (r.valid) r.label += " beyond " + formatNumber(reference) + " ± " + formatNumber(allowance);
    return r;
}

HypothesisTest empiricalBernsteinTest(const Summary& sample, double expected, double range,
                                      double observedMin, double observedMax, Tail tail) {
    const std::string name = "empirical Bernstein bound" + tailText(tail);
    if (std::string why = sampleProblem(sample, 2, "the sample"); !why.empty())
        return invalid(name, why);
    if (!(range > 0) || !std::isfinite(range) || !std::isfinite(expected))
        return invalid(name, "the range " + formatNumber(range) + " or the expected value " +
                                 formatNumber(expected) + " is not finite (range > 0)");
    if (!(observedMin >= 0) || !(observedMax <= range))
        return invalid(name, "a value lies outside [0, " + formatNumber(range) +
                                 "] (seen: " + formatNumber(observedMin) + " to " +
                                 formatNumber(observedMax) + "), where the bound holds");
    const double n = static_cast<double>(sample.n);
    const double deviation = sample.mean - expected;
    HypothesisTest r;
    r.test = name;
    r.statistic = finiteStatistic(deviation / range);
    r.label = "mean " + formatNumber(sample.mean) + " vs " + formatNumber(expected) + " over " +
              formatNumber(n) + " values in [0, " + formatNumber(range) + "]";
    r.valid = true;
    const double t = tail == Tail::Greater ? deviation
                     : tail == Tail::Less  ? -deviation
                                           : std::fabs(deviation);
    if (!(t > 0)) {
        r.p = 1.0;
        return r;
    }
    // t = b·s + a·s² with s = √L: the bound's deviation at δ = 2·e^(−L), solved for L.
    const double a = 7.0 * range / (3.0 * (n - 1.0)), b = std::sqrt(2.0 * sample.variance / n);
    const double s = 2.0 * t / (b + std::sqrt(b * b + 4.0 * a * t));
    const double sides = tail == Tail::TwoSided ? 2.0 : 1.0;
    r.p = std::min(1.0, sides * 2.0 * std::exp(-s * s));
    return r;
}

HypothesisTest welchTTest(const Summary& a, const Summary& b, Tail tail) {
    const std::string name = "Welch two-sample t-test" + tailText(tail);
    if (std::string why = sampleProblem(a, 2, "sample a"); !why.empty()) return invalid(name, why);
    if (std::string why = sampleProblem(b, 2, "sample b"); !why.empty()) return invalid(name, why);
    double va = a.variance / static_cast<double>(a.n);
    double vb = b.variance / static_cast<double>(b.n);
    double total = va + vb;
    if (!(total > 0) || !std::isfinite(total))
        return invalid(name, "both samples have zero (or overflowing) variance; a t-test cannot "
                             "judge constants");
    // Welch–Satterthwaite, written with the variance shares so tiny variances cannot underflow.
    double ra = va / total, rb = vb / total;
    HypothesisTest r;
    r.test = name;
    r.dof = 1.0 / (ra * ra / static_cast<double>(a.n - 1) + rb * rb / static_cast<double>(b.n - 1));
    r.statistic = finiteStatistic((a.mean - b.mean) / std::sqrt(total));
    r.label = "t(" + dofText(r.dof) + ") = " + formatNumber(r.statistic);
    return finish(r, [&] { return symmetricP(bm::students_t(r.dof), r.statistic, tail); });
}

// ---------------------------------------------------------------------------------------------

namespace {

std::string varianceProblem(const Summary& s, std::size_t minN, double sigma2) {
    if (std::string why = sampleProblem(s, minN, "the sample"); !why.empty()) return why;
    if (!std::isfinite(sigma2) || !(sigma2 > 0))
        return "the expected variance is " + formatNumber(sigma2) + "; it must be finite and > 0";
    if (!(s.variance > 0))
        return "all " + std::to_string(s.n) + " values are equal (zero sample variance)";
    return {};
}

} // namespace

HypothesisTest varianceChiSquareTest(const Summary& sample, double sigma2, Tail tail) {
    const std::string name = "chi-square variance test" + tailText(tail);
    if (std::string why = varianceProblem(sample, 2, sigma2); !why.empty())
        return invalid(name, why);
    HypothesisTest r;
    r.test = name;
    r.dof = static_cast<double>(sample.n - 1);
    r.statistic = finiteStatistic(r.dof * (sample.variance / sigma2));
    r.label = "χ²(" + dofText(r.dof) + ") = " + formatNumber(r.statistic) +
              " (s² / σ² = " + formatNumber(sample.variance / sigma2) + ")";
    return finish(r, [&] { return asymmetricP(bm::chi_squared(r.dof), r.statistic, tail); });
}

HypothesisTest varianceLargeSampleTest(const Summary& sample, double sigma2, Tail tail) {
    const std::string name = "large-sample variance test" + tailText(tail);
    if (std::string why = varianceProblem(sample, 4, sigma2); !why.empty())
        return invalid(name, why);
    double n = static_cast<double>(sample.n);
    double s2 = sample.variance;
    // Sample kurtosis m₄/m₂² (≥ 1 for any sample) carries the shape; the null variance carries the
    // scale, so a low s² does not also shrink its own standard error.
    double m2 = s2 * (n - 1) / n;
    double kurtosis = sample.fourthMoment / (m2 * m2);
    double varS2 = sigma2 * sigma2 * (kurtosis - (n - 3) / (n - 1)) / n;
    if (!(varS2 > 0) || !std::isfinite(varS2))
        return invalid(name, "the estimated variance of s² is " + formatNumber(varS2) +
                                 " (values too large or too small to raise to the 4th power)");
    HypothesisTest r;
    r.test = name;
    r.statistic = finiteStatistic((s2 - sigma2) / std::sqrt(varS2));
    r.label = "z = " + formatNumber(r.statistic) + " (s² / σ² = " + formatNumber(s2 / sigma2) + ")";
    return finish(r, [&] { return symmetricP(bm::normal(), r.statistic, tail); });
}

HypothesisTest varianceRatioTest(const Summary& a, const Summary& b, Tail tail) {
    const std::string name = "F variance-ratio test" + tailText(tail);
    if (std::string why = sampleProblem(a, 2, "sample a"); !why.empty()) return invalid(name, why);
    if (std::string why = sampleProblem(b, 2, "sample b"); !why.empty()) return invalid(name, why);
    if (!(a.variance > 0) || !(b.variance > 0))
        return invalid(name, std::string(a.variance > 0 ? "sample b" : "sample a") +
                                 " has zero variance (all values equal)");
    HypothesisTest r;
    r.test = name;
    r.dof = static_cast<double>(a.n - 1);
    r.dof2 = static_cast<double>(b.n - 1);
    r.statistic = finiteStatistic(a.variance / b.variance);
    r.label = "F(" + dofText(r.dof) + ", " + dofText(r.dof2) + ") = " + formatNumber(r.statistic);
    return finish(r, [&] { return asymmetricP(bm::fisher_f(r.dof, r.dof2), r.statistic, tail); });
}

// ---------------------------------------------------------------------------------------------

ChiSquareResult chiSquareGoodnessOfFit(const std::vector<double>& observed,
                                       const std::vector<double>& expected,
                                       const ChiSquareOptions& options) {
    const std::string name = "chi-square goodness of fit";
    ChiSquareResult result;
    auto fail = [&](std::string reason) {
        static_cast<HypothesisTest&>(result) = invalid(name, std::move(reason));
        return result;
    };
    result.cells = observed.size();
    if (observed.size() != expected.size())
        return fail("observed has " + std::to_string(observed.size()) + " cells but expected has " +
                    std::to_string(expected.size()));
    if (observed.empty()) return fail("no cells");
    for (std::size_t i = 0; i < observed.size(); ++i) {
        if (!std::isfinite(observed[i]) || observed[i] < 0 || !std::isfinite(expected[i]) ||
            expected[i] < 0)
            return fail("cell " + std::to_string(i) + " has observed " + formatNumber(observed[i]) +
                        ", expected " + formatNumber(expected[i]) +
                        "; counts must be finite and ≥ 0");
    }
    if (!(options.minExpected > 0) || !(options.emptyExpected >= 0) ||
        !(options.impossibleFraction >= 0))
        return fail("ChiSquareOptions need minExpected > 0, emptyExpected ≥ 0 and "
                    "impossibleFraction ≥ 0");

    result.observedTotal = std::accumulate(observed.begin(), observed.end(), 0.0);
    result.expectedTotal = std::accumulate(expected.begin(), expected.end(), 0.0);
    if (!(result.observedTotal > 0)) return fail("no samples were observed");

    std::vector<std::size_t> order(observed.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return expected[a] < expected[b]; });

    struct Term {
        double o = 0, e = 0;
        std::vector<std::size_t> members;
    };
    std::vector<Term> terms;
    Term pool;
    double impossibleLimit = options.impossibleFraction * result.observedTotal;
    bool impossible = false;
    std::size_t impossibleCell = 0;
    for (std::size_t i : order) {
        if (expected[i] <= options.emptyExpected) {
            ++result.emptyCells;
            if (observed[i] > impossibleLimit &&
                (!impossible || observed[i] > observed[impossibleCell])) {
                impossible = true;
                impossibleCell = i;
            }
            continue;
        }
        pool.o += observed[i];
        pool.e += expected[i];
        pool.members.push_back(i);
        if (pool.e >= options.minExpected) {
            terms.push_back(std::move(pool));
            pool = Term{};
        }
    }
    result.test = name;
    if (impossible) {
        result.valid = true;
        result.p = 0;
        result.worstCell = impossibleCell;
        result.worstCellMembers = 1;
        result.worstObserved = observed[impossibleCell];
        result.worstExpected = expected[impossibleCell];
        result.worstResidual = kMaxDouble;
        result.label = "cell " + std::to_string(impossibleCell) + " holds " +
                       formatNumber(observed[impossibleCell]) + " of " +
                       formatNumber(result.observedTotal) + " samples but expects " +
                       formatNumber(expected[impossibleCell]) + " (samples where the pdf is zero)";
        return result;
    }
    if (!pool.members.empty()) {
        // A last pool short of minExpected joins the largest-expected term before it.
        if (terms.empty()) {
            terms.push_back(std::move(pool));
        } else {
            Term& last = terms.back();
            last.o += pool.o;
            last.e += pool.e;
            last.members.insert(last.members.end(), pool.members.begin(), pool.members.end());
        }
    }
    result.cellsAfterPooling = terms.size();
    if (terms.size() < 2)
        return fail(std::to_string(terms.size()) +
                    " cell(s) left after pooling to an expected count of " +
                    formatNumber(options.minExpected) + "; use more samples or more cells");

    double chi2 = 0;
    double worstAbs = -1;
    for (const Term& t : terms) {
        double diff = t.o - t.e;
        chi2 += diff * diff / t.e;
        if (t.members.size() > 1) result.pooledCells += t.members.size();
        double residual = diff / std::sqrt(t.e);
        if (std::fabs(residual) > worstAbs) {
            worstAbs = std::fabs(residual);
            result.worstResidual = residual;
            result.worstObserved = t.o;
            result.worstExpected = t.e;
            result.worstCellMembers = t.members.size();
            result.worstCell = *std::max_element(t.members.begin(), t.members.end(),
                                                 [&](std::size_t a, std::size_t b) {
                                                     return std::fabs(observed[a] - expected[a]) <
                                                            std::fabs(observed[b] - expected[b]);
                                                 });
        }
    }
    result.dof = static_cast<double>(terms.size() - 1);
    result.statistic = finiteStatistic(chi2);
    result.label =
        "χ²(" + dofText(result.dof) + ") = " + formatNumber(result.statistic) + ", worst cell " +
        std::to_string(result.worstCell) +
        (result.worstCellMembers > 1 ? " (pool of " + std::to_string(result.worstCellMembers) + ")"
                                     : std::string()) +
        ": observed " + formatNumber(result.worstObserved) + ", expected " +
        formatNumber(result.worstExpected);
    HypothesisTest base = finish(static_cast<const HypothesisTest&>(result), [&] {
        return bm::cdf(bm::complement(bm::chi_squared(result.dof), result.statistic));
    });
    static_cast<HypothesisTest&>(result) = base;
    return result;
}

// ---------------------------------------------------------------------------------------------

namespace {

LineFit invalidFit(std::string reason) {
    LineFit f;
    f.reason = std::move(reason);
    return f;
}

/// Fit with weights w (all 1 for ordinary least squares), shared by both fitLine overloads.
LineFit weightedFit(const std::vector<double>& x, const std::vector<double>& y,
                    const std::vector<double>& w) {
    std::size_t n = x.size();
    double sw = 0, swx = 0, swy = 0;
    for (std::size_t i = 0; i < n; ++i) {
        sw += w[i];
        swx += w[i] * x[i];
        swy += w[i] * y[i];
    }
    double xm = swx / sw, ym = swy / sw;
    double sxx = 0, sxy = 0;
    for (std::size_t i = 0; i < n; ++i) {
        double dx = x[i] - xm;
        sxx += w[i] * dx * dx;
        sxy += w[i] * dx * (y[i] - ym);
    }
    if (!(sxx > 0) || !std::isfinite(sxx) || !std::isfinite(sxy) || !std::isfinite(sw))
        return invalidFit(sxx == 0 ? "all x are equal: the slope is undetermined"
                                   : "the sums of the fit overflowed; rescale x, y or sd");
    LineFit f;
    f.n = n;
    f.slope = sxy / sxx;
    f.intercept = ym - f.slope * xm;
    f.dof = static_cast<double>(n) - 2;
    for (std::size_t i = 0; i < n; ++i) {
        double r = (y[i] - ym) - f.slope * (x[i] - xm);
        f.residualChiSquare += w[i] * r * r;
    }
    f.slopeSE = 1 / std::sqrt(sxx);
    f.interceptSE = std::sqrt(1 / sw + xm * xm / sxx);
    f.valid = std::isfinite(f.slope) && std::isfinite(f.intercept);
    if (!f.valid) return invalidFit("the fitted line is not finite; rescale x or y");
    return f;
}

std::string lineInputProblem(const std::vector<double>& x, const std::vector<double>& y,
                             std::size_t minN) {
    if (x.size() != y.size())
        return "x has " + std::to_string(x.size()) + " values but y has " +
               std::to_string(y.size());
    if (x.size() < minN)
        return std::to_string(x.size()) + " point(s); this fit needs at least " +
               std::to_string(minN);
    if (!allFinite(x) || !allFinite(y)) return "x or y holds a NaN or Inf";
    return {};
}

} // namespace

LineFit fitLine(const std::vector<double>& x, const std::vector<double>& y) {
    if (std::string why = lineInputProblem(x, y, 3); !why.empty()) return invalidFit(why);
    LineFit f = weightedFit(x, y, std::vector<double>(x.size(), 1.0));
    if (!f.valid) return f;
    // The unit-weight errors scale with the noise sd, estimated from the residuals.
    double s2 = f.residualChiSquare / f.dof;
    double scale = std::sqrt(s2);
    f.slopeSE *= scale;
    f.interceptSE *= scale;
    f.noiseKnown = false;
    return f;
}

LineFit fitLine(const std::vector<double>& x, const std::vector<double>& y,
                const std::vector<double>& sd) {
    if (std::string why = lineInputProblem(x, y, 2); !why.empty()) return invalidFit(why);
    if (sd.size() != x.size())
        return invalidFit("sd has " + std::to_string(sd.size()) + " values but x has " +
                          std::to_string(x.size()));
    std::vector<double> w(sd.size());
    for (std::size_t i = 0; i < sd.size(); ++i) {
        if (!std::isfinite(sd[i]) || !(sd[i] > 0))
            return invalidFit("sd[" + std::to_string(i) + "] = " + formatNumber(sd[i]) +
                              "; every sd must be finite and > 0");
        w[i] = 1 / (sd[i] * sd[i]);
        if (!std::isfinite(w[i]))
            return invalidFit("sd[" + std::to_string(i) + "] = " + formatNumber(sd[i]) +
                              " is too small to weight; rescale y and sd");
    }
    LineFit f = weightedFit(x, y, w);
    f.noiseKnown = f.valid;
    return f;
}

HypothesisTest slopeTest(const LineFit& fit, double expectedSlope, Tail tail) {
    const std::string name = "line-fit slope test" + tailText(tail);
    if (!fit.valid) return invalid(name, "the line fit failed: " + fit.reason);
    if (!std::isfinite(expectedSlope))
        return invalid(name, "the expected slope is " + formatNumber(expectedSlope));
    if (!(fit.slopeSE > 0) || !std::isfinite(fit.slopeSE))
        return invalid(name, "the slope's standard error is " + formatNumber(fit.slopeSE) +
                                 " (points exactly on a line have no noise to test against)");
    if (!fit.noiseKnown && !(fit.dof >= 1))
        return invalid(name, "no degrees of freedom left to estimate the noise");
    HypothesisTest r;
    r.test = name;
    r.statistic = finiteStatistic((fit.slope - expectedSlope) / fit.slopeSE);
    std::string head = "slope " + formatNumber(fit.slope) + " ± " + formatNumber(fit.slopeSE, 2) +
                       " vs " + formatNumber(expectedSlope) + ": ";
    if (fit.noiseKnown) {
        r.label = head + "z = " + formatNumber(r.statistic);
        return finish(r, [&] { return symmetricP(bm::normal(), r.statistic, tail); });
    }
    r.dof = fit.dof;
    r.label = head + "t(" + dofText(r.dof) + ") = " + formatNumber(r.statistic);
    return finish(r, [&] { return symmetricP(bm::students_t(r.dof), r.statistic, tail); });
}

// ---------------------------------------------------------------------------------------------

HypothesisTest binomialTest(std::uint64_t successes, std::uint64_t trials, double rate0,
                            Tail tail) {
    const std::string name = "exact binomial test" + tailText(tail);
    if (trials == 0) return invalid(name, "no trials");
    if (successes > trials)
        return invalid(name, std::to_string(successes) + " successes in only " +
                                 std::to_string(trials) + " trials");
    if (!std::isfinite(rate0) || rate0 < 0 || rate0 > 1)
        return invalid(name,
                       "the expected rate is " + formatNumber(rate0) + "; it must be in [0, 1]");
    HypothesisTest r;
    r.test = name;
    r.statistic = static_cast<double>(successes);
    double n = static_cast<double>(trials);
    double k = r.statistic;
    r.label = "k = " + std::to_string(successes) + " of " + std::to_string(trials) + " (rate " +
              formatNumber(k / n) + ", expected " + formatNumber(rate0) + ")";
    // Rates 0 and 1 make every other outcome impossible; Boost handles them, but plainly is
    // clearer.
    if (rate0 == 0 || rate0 == 1) {
        double certain = rate0 * n; // the only possible outcome
        return finish(r, [&] {
            switch (tail) {
            case Tail::Greater:
                return k <= certain ? 1.0 : 0.0;
            case Tail::Less:
                return k >= certain ? 1.0 : 0.0;
            case Tail::TwoSided:
            default:
                return k == certain ? 1.0 : 0.0;
            }
        });
    }
    return finish(r, [&]() -> double {
        bm::binomial dist(n, rate0);
        double lower = bm::cdf(dist, k);
        double upper = k == 0 ? 1.0 : bm::cdf(bm::complement(dist, k - 1));
        if (tail == Tail::Less) return lower;
        if (tail == Tail::Greater) return upper;
        // Two-sided: add the other side's outcomes that are no more likely than k. The pmf falls
        // monotonically away from the mode on either side, so the boundary is a binary search.
        double m = n * rate0;
        double d = bm::pdf(dist, k) * (1 + 1e-7);
        if (k == m) return 1.0;
        if (k < m) {
            // First j in [ceil(m), n] with pmf(j) ≤ d; n + 1 if none.
            double lo = std::ceil(m), hi = n + 1;
            while (lo < hi) {
                double mid = std::floor((lo + hi) / 2);
                if (bm::pdf(dist, mid) <= d)
                    hi = mid;
                else
                    lo = mid + 1;
            }
            double other = lo <= n ? bm::cdf(bm::complement(dist, lo - 1)) : 0.0;
            return std::min(1.0, lower + other);
        }
        // Last j in [0, floor(m)] with pmf(j) ≤ d; −1 if none.
        double lo = -1, hi = std::floor(m);
        while (lo < hi) {
            double mid = std::ceil((lo + hi) / 2);
            if (bm::pdf(dist, mid) <= d)
                lo = mid;
            else
                hi = mid - 1;
        }
        double other = lo >= 0 ? bm::cdf(dist, lo) : 0.0;
        return std::min(1.0, upper + other);
    });
}

} // namespace mc::grade
