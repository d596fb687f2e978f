// The autograder's statistics: every statistical check of a lab goes through this module.
//
// A grading run judges a student's Monte Carlo code with many hypothesis tests. Each test has a
// stated false-failure probability α (the chance of failing correct code); the run keeps its
// family-wise false-failure probability at or below a target (1e-4) by a Šidák correction over
// all its k tests: α_test = 1 − (1 − α_family)^(1/k).
//
// Conventions shared by every test below:
// - A test returns a HypothesisTest whose p-value is the probability, under the null hypothesis,
//   of a statistic at least as extreme as the one observed. The grader fails the check when
//   p < α (see judge()).
// - Every p-value comes from a Boost.Math distribution; upper tails use complement(), so a p-value
//   of 1e-300 is 1e-300 and not 1 − 1 = 0. A p-value may underflow to exactly 0 only when the
//   true value is below ~1e-308, which fails every α anyway.
// - Invalid or degenerate input (too few values, a NaN or Inf, zero variance, a non-positive
//   standard error, mismatched sizes ...) never gives NaN: the result has valid = false, p = 0
//   (a failing p-value) and a `reason` naming the problem and the fix.
// - A misconfigured grader (α outside (0, 1), k = 0) throws std::invalid_argument: those are
//   bugs in the grader, not in the student's code.
// - Statistics are finite: a statistic that would overflow is clamped to ±DBL_MAX, whose p-value
//   is the correct limit (0 or 1).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace mc::grade {

// ---------------------------------------------------------------------------------------------
// Results and verdicts

/// Which deviations from the null hypothesis a test rejects.
enum class Tail {
    TwoSided, ///< Either direction: the statistic too high or too low.
    Greater,  ///< Only "too high": the true mean / variance / rate exceeds the null value.
    Less,     ///< Only "too low".
};

/// The outcome of one hypothesis test.
struct HypothesisTest {
    std::string test;     ///< What was tested, e.g. "one-sample t-test".
    std::string label;    ///< The statistic for a report, e.g. "t(99) = 5.3".
    double statistic = 0; ///< z, t, χ², F or a count; finite; 0 when !valid.
    double dof = 0;       ///< Degrees of freedom (numerator dof for F); 0 when not applicable.
    double dof2 = 0;      ///< Denominator dof of an F test; 0 otherwise.
    double p = 0;         ///< p-value in [0, 1]; exactly 0 when !valid.
    bool valid = false;   ///< False for degenerate or non-finite input; then `reason` says why.
    std::string reason;   ///< Why the input cannot be tested, and what to fix; empty when valid.
};

/// Pass/fail of one test at a per-test false-failure probability α, with a one-line explanation.
struct Verdict {
    bool pass = false;
    /// E.g. "z = 5.3 (p = 1.2e-7 < α = 5.0e-6)", "t(99) = 0.41 (p = 0.68 ≥ α = 5.0e-6)" or
    /// "invalid: 3 of 100 values are NaN or Inf ...".
    std::string text;
};

/// Pass iff the result is valid and p ≥ α. α in (0, 1), else throws std::invalid_argument.
Verdict judge(const HypothesisTest& result, double alpha);

/// A number for a report: 3 significant digits, scientific below 1e-3 with a short exponent
/// ("1.2e-7"), never "nan".
std::string formatNumber(double value, int significantDigits = 3);

// ---------------------------------------------------------------------------------------------
// Šidák correction

/// Per-test α that keeps the probability of at least one false failure among k independent
/// tests at alphaFamily: 1 − (1 − alphaFamily)^(1/k), computed without cancellation
/// (−expm1(log1p(−α)/k)). Exact for independent tests; also valid for dependent two-sided tests
/// of jointly normal statistics (Šidák's inequality). For arbitrary dependence only Bonferroni's
/// α/k is guaranteed; it is smaller by a relative ~α/2. alphaFamily in (0, 1), k ≥ 1, else throws.
double sidakPerTestAlpha(double alphaFamily, std::size_t k);

/// The inverse: family-wise false-failure probability of k independent tests each at
/// alphaPerTest, 1 − (1 − alphaPerTest)^k. alphaPerTest in (0, 1), k ≥ 1, else throws.
double sidakFamilyAlpha(double alphaPerTest, std::size_t k);

// ---------------------------------------------------------------------------------------------
// Summary statistics

/// Moments of a sample. Non-finite values are counted, not folded into the moments, and every
/// test given a Summary with nonFinite > 0 fails with a reason.
struct Summary {
    std::size_t n = 0;         ///< Number of finite values.
    std::size_t nonFinite = 0; ///< Number of NaN or ±Inf values seen (and skipped).
    double mean = 0;           ///< 0 when n = 0.
    double variance = 0; ///< Unbiased sample variance s² = Σ(x − x̄)²/(n − 1); 0 when n < 2.
    double standardError = 0; ///< √(s²/n), the standard error of the mean; 0 when n < 2.
    double fourthMoment = 0; ///< Sample fourth central moment m₄ = Σ(x − x̄)⁴/n; 0 when n = 0.
};

/// Streaming accumulation of a Summary: Welford's update for the mean and Σ(x − x̄)², Pébay's for
/// the third and fourth central sums, on values shifted by the first one; numerically stable for
/// data with a large offset (1e9 + small noise). Two accumulators of disjoint parts of a sample
/// merge into the one of the whole (Chan et al.), so threads can each keep their own.
class RunningSummary {
public:
    void add(double value);
    void merge(const RunningSummary& other);
    Summary summary() const;

private:
    std::size_t n_ = 0;
    std::size_t nonFinite_ = 0;
    double shift_ = 0; // the first finite value: all sums are of x − shift_
    double mean_ = 0;  // mean of x − shift_
    double m2_ = 0;    // Σ(x − x̄)²
    double m3_ = 0;    // Σ(x − x̄)³
    double m4_ = 0;    // Σ(x − x̄)⁴
};

Summary summarize(const std::vector<double>& values);

// ---------------------------------------------------------------------------------------------
// Tests of a mean

/// z-test of H0: the true mean is `expected`, given an estimate `mean` whose standard error is
/// known (not estimated from the same few values). z = (mean − expected)/standardError, p from the
/// standard normal. Assumes the estimate is normal (a mean of many i.i.d. values, by the central
/// limit theorem). Invalid: non-finite input, standardError ≤ 0.
HypothesisTest zTest(double mean, double expected, double standardError,
                     Tail tail = Tail::TwoSided);

/// One-sample t-test of H0: the true mean is `reference` (Nori's ttest):
/// t = (mean − reference)·√(n / s²) with n − 1 dof; two-sided by default. Assumes normal values, or
/// n large enough for the mean to be normal (n ≥ ~30 for moderately skewed values).
/// varianceFloor: s² is replaced by max(s², varianceFloor) — Nori uses 1e-5 so that a constant
/// estimator equal to the reference passes; the default 0 treats zero variance as invalid.
/// Invalid: n < 2, non-finite values or reference, s² = 0 (after the floor).
HypothesisTest tTest(const Summary& sample, double reference, Tail tail = Tail::TwoSided,
                     double varianceFloor = 0);

/// One-sample t-test of H0: the true mean lies in [reference − allowance, reference + allowance]
/// (an exact value known only to within `allowance`, e.g. the precision its inputs allow): tTest
/// against the nearest end of the interval, so t = 0 and p = 1 for a mean inside it. Two-sided;
/// for any true mean in the interval the false-failure probability is at most α. The label says
/// the interval: "t(99) = 2.1 beyond 1.5 ± 1e-6". Invalid: as tTest, or allowance not finite ≥ 0.
HypothesisTest tTestWithin(const Summary& sample, double reference, double allowance);

/// The empirical Bernstein bound (Maurer and Pontil 2009, theorem 4) as a test of H0: the true
/// mean is `expected`, for i.i.d. values known to lie in [0, range]. Valid for EVERY law on that
/// range (no normal approximation: rare large values, Bernoulli-like hits and skewed laws keep
/// the stated false-failure probability), and sharper than Hoeffding's bound when the variance is
/// small: with L = ln(2/δ), P(mean − μ ≥ √(2·s²·L/n) + 7·range·L/(3(n − 1))) ≤ δ, and the same
/// below. p is the smallest δ (doubled for two sides) at which the observed deviation is out of
/// bounds, capped at 1. Conservative: under H0 the real rate is below α. Invalid: n < 2, a value
/// outside [0, range], non-finite input, range ≤ 0.
HypothesisTest empiricalBernsteinTest(const Summary& sample, double expected, double range,
                                      double observedMin, double observedMax,
                                      Tail tail = Tail::TwoSided);

/// Welch's two-sample t-test of H0: both samples have the same true mean (variances may differ):
/// t = (x̄_a − x̄_b)/√(s_a²/n_a + s_b²/n_b), Welch–Satterthwaite dof. Greater: a's mean is higher.
/// Same assumptions as tTest. Invalid: either n < 2, non-finite values, both variances 0.
HypothesisTest welchTTest(const Summary& a, const Summary& b, Tail tail = Tail::TwoSided);

// ---------------------------------------------------------------------------------------------
// Tests of a variance

/// χ² test of H0: the true variance is sigma2: X = (n − 1)s²/σ² ~ χ²(n − 1).
/// Greater: variance too high (p = Q(X)); Less: too low (p = P(X)); TwoSided: 2·min(P, Q).
/// ASSUMES NORMAL VALUES, and is not robust to that: for values with excess kurtosis (most Monte
/// Carlo estimates) it rejects far more often than α. Use varianceLargeSampleTest for those.
/// Invalid: n < 2, non-finite input, sigma2 ≤ 0, s² = 0.
HypothesisTest varianceChiSquareTest(const Summary& sample, double sigma2,
                                     Tail tail = Tail::TwoSided);

/// Asymptotic test of H0: the true variance is sigma2, valid for any distribution with a finite
/// fourth moment: z = (s² − σ²)/√V, normal for large n, with V = (μ₄ − σ⁴(n − 3)/(n − 1))/n the
/// large-sample variance of s². μ₄ is estimated as κ·σ⁴ with the sample kurtosis κ = m₄/m₂² and
/// the null σ² (so V > 0 always): using the sample's own s⁴ instead would let a low s² shrink its
/// own error bar, and the test reject "too low" too often for skewed values.
/// Needs n large, the more so the more skewed the values and the smaller α: measured rejection
/// rates at α = 0.05 are 0.050 for uniform values at n = 200, and 0.066 (n = 500), 0.055
/// (n = 2000) for exponential ones (excess kurtosis 6), where the χ² test gives 0.32. The far
/// tail is optimistic for skewed values: exponential, n = 2000, α = 1e-3 → 1.6e-3 and α = 1e-4 →
/// 2.3e-4 (n = 1e4: 1.3e-3, 1.8e-4), so at α ~ 1e-6 budget a factor of ~10, or use a larger n.
/// Invalid: n < 4, non-finite input, sigma2 ≤ 0, s² = 0.
HypothesisTest varianceLargeSampleTest(const Summary& sample, double sigma2,
                                       Tail tail = Tail::TwoSided);

/// F test of H0: both samples have the same true variance: F = s_a²/s_b² ~ F(n_a − 1, n_b − 1).
/// Greater: a's variance is higher. Assumes normal values in both samples (same caveat as the χ²
/// test). Invalid: either n < 2, non-finite values, either variance 0.
HypothesisTest varianceRatioTest(const Summary& a, const Summary& b, Tail tail = Tail::TwoSided);

// ---------------------------------------------------------------------------------------------
// Chi-square goodness of fit

struct ChiSquareOptions {
    /// Cells with a smaller expected count are pooled until the pool reaches it (Pearson's χ²
    /// needs about 5 per cell to follow the χ² distribution).
    double minExpected = 5;
    /// A cell whose expected count is at most this is "expected empty": it is left out of the
    /// statistic, and fails the test at once if it holds more than impossibleFraction·N samples.
    /// Its false-failure probability is at most its expected count (≤ 1e-9 per such cell).
    double emptyExpected = 1e-9;
    /// Nori's threshold: samples in an expected-empty cell beyond this fraction of N fail at once.
    double impossibleFraction = 1e-5;
};

struct ChiSquareResult : HypothesisTest {
    std::size_t cells = 0;             ///< Cells given.
    std::size_t cellsAfterPooling = 0; ///< Terms of the statistic; dof = cellsAfterPooling − 1.
    std::size_t pooledCells = 0;       ///< Input cells that went into a pool of several.
    std::size_t emptyCells = 0;        ///< Expected-empty cells left out.
    double observedTotal = 0;          ///< N = Σ observed.
    double expectedTotal = 0;          ///< Σ expected (should be ≈ N: the pdf integrates to 1).
    /// Diagnosis: the term with the largest |standardised residual| (O − E)/√E. For a pool, its
    /// member with the largest |O − E|. For an impossible cell, that cell. Empty input: 0.
    std::size_t worstCell = 0;
    std::size_t worstCellMembers = 0; ///< 1 for an unpooled cell, else the size of its pool.
    double worstObserved = 0;
    double worstExpected = 0;
    double worstResidual = 0;
};

/// Pearson's χ² goodness of fit of observed counts to expected counts, cell by cell (same order).
/// Cells are sorted by expected count; expected-empty cells are checked and left out (see
/// ChiSquareOptions); the remaining cells under minExpected are pooled, in ascending order, into
/// pools each reaching minExpected (a last pool that falls short joins the previous term); the
/// statistic Σ(O − E)²/E over the terms has dof = terms − 1; p = Q_χ²(dof) (upper tail only:
/// too good a fit is not a failure). The expected counts must be those of the same total N (a pdf
/// that does not integrate to 1 shows up as a misfit, as it should).
/// Invalid: sizes differ or are 0, negative or non-finite counts, fewer than 2 terms after pooling.
/// An impossible cell gives valid = true, p = 0, the cell named in `label` and in worstCell.
ChiSquareResult chiSquareGoodnessOfFit(const std::vector<double>& observed,
                                       const std::vector<double>& expected,
                                       const ChiSquareOptions& options = {});

// ---------------------------------------------------------------------------------------------
// Straight-line fit (e.g. log error against log N: the slope is the convergence rate)

struct LineFit {
    bool valid = false;
    std::string reason; ///< Why the fit failed; empty when valid.
    std::size_t n = 0;
    double intercept = 0; ///< a in y = a + b·x.
    double slope = 0;     ///< b.
    double interceptSE = 0;
    double slopeSE = 0;
    double dof = 0;          ///< n − 2.
    bool noiseKnown = false; ///< True for the weighted fit with given sd: slope tests use z.
    /// Σ r² (unweighted) or Σ (r/σ)² (weighted) of the residuals r = y − a − b·x; with known sd it
    /// follows χ²(n − 2) if the line model and the sd are right.
    double residualChiSquare = 0;
};

/// Ordinary least squares; the noise sd is estimated from the residuals, s² = Σr²/(n − 2), so
/// slopeSE = √(s²/Σ(x − x̄)²). Assumes independent noise of equal sd (normal for exact t tests).
/// Invalid: sizes differ, n < 3, non-finite values, all x equal. Exact data gives slopeSE = 0 (the
/// fit is valid, but slopeTest is not).
LineFit fitLine(const std::vector<double>& x, const std::vector<double>& y);

/// Weighted least squares with known per-point sd (weights 1/sd²): slopeSE = 1/√Σw(x − x̄_w)²,
/// which does not depend on the residuals. Invalid: sizes differ, n < 2, non-finite values,
/// sd ≤ 0, all x equal.
LineFit fitLine(const std::vector<double>& x, const std::vector<double>& y,
                const std::vector<double>& sd);

/// Test of H0: the true slope is expectedSlope: (b − b₀)/slopeSE, a t with n − 2 dof when the
/// noise was estimated, a z when the sd were known. Invalid: fit invalid, slopeSE = 0, non-finite
/// expectedSlope.
HypothesisTest slopeTest(const LineFit& fit, double expectedSlope, Tail tail = Tail::TwoSided);

// ---------------------------------------------------------------------------------------------
// Counts

/// Exact binomial test of H0: each of `trials` independent trials succeeds with probability
/// rate0 (e.g. an acceptance rate). Greater: p = P(X ≥ k); Less: p = P(X ≤ k); TwoSided: the
/// probability of all outcomes no more likely than k (R's binom.test, relative tolerance 1e-7).
/// Discrete, so P(p < α) ≤ α, with equality only at some α. Invalid: trials = 0,
/// successes > trials, rate0 outside [0, 1] or non-finite.
HypothesisTest binomialTest(std::uint64_t successes, std::uint64_t trials, double rate0,
                            Tail tail = Tail::TwoSided);

} // namespace mc::grade
