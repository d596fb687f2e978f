// The numbers of a check line explain its verdict: a value outside its tolerance never prints as
// the target, a NaN or Inf never sits on an `ok` line, a rejected test (p < α) never passes, and a
// mean prints with the digits its standard error resolves.
#include "core/estimator_checks.h"
#include "core/lab_test.h"
#include "mclab_catch.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

using namespace mc::grade;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

// The number a report printed, read back.
double readBack(const std::string& text) {
    return std::stod(text);
}

// The value part of withinText/atMostText: everything before " (".
std::string head(const std::string& text) {
    return text.substr(0, text.find(" ("));
}

} // namespace

TEST_CASE("num prints NaN and infinities in one spelling, never -nan") {
    CHECK(num(kNaN) == "NaN");
    CHECK(num(-kNaN) == "NaN");
    CHECK(num(std::copysign(kNaN, -1.0)) == "NaN");
    CHECK(num(kInf) == "inf");
    CHECK(num(-kInf) == "-inf");
    CHECK(num(kNaN, 10) == "NaN");
    // Finite values as before: 4 significant digits, scientific far from 1.
    CHECK(num(1.7761) == "1.776");
    CHECK(num(2.0e7) == "2.000e+07");
    CHECK(num(0.0) == "0");
    CHECK(num(1.0005, 6) == "1.0005");
}

TEST_CASE("numTo prints a value outside its tolerance as different from the target") {
    for (double target : {1.0, 2.0e7, 3.5e-4, -0.25})
        for (double tolerance : {1e-3, 1e-6, 1e-9, 1e-12})
            for (double times : {1.4, 3.0, 50.0}) {
                const double resolution = tolerance * std::fabs(target);
                const double value = target + times * resolution;
                const std::string text = numTo(value, resolution);
                INFO("target " << target << ", tolerance " << tolerance << ", value " << value
                               << " printed " << text);
                CHECK(text != numTo(target, resolution));
                // Read back, it is outside the tolerance too: the distance shows in the digits.
                CHECK(std::fabs(readBack(text) - target) > resolution);
            }
    CHECK(numTo(kNaN, 1e-9) == "NaN");
    CHECK(readBack(numTo(1.0 / 3.0, 0.0)) == 1.0 / 3.0); // no resolution: every digit
}

TEST_CASE("withinText: the student's pdf check shows why it failed") {
    // trianglePointPdf = 2.001e+07 against 1/area = 2.000e+07: the ratio 1.0005 read "1".
    const double ratio = 2.001e7 / 2.0e7;
    const std::string text = withinText(ratio, 1.0, 1e-9);
    INFO(text);
    CHECK(head(text) != "1");
    CHECK(std::fabs(readBack(head(text)) - 1.0) > 1e-9);
    CHECK_THAT(text, Catch::Contains("off by 5.000e-04;"));
    // Just outside by a hundredth of the tolerance, at every scale: read back, still outside.
    for (double target : {1.0, 2.0e7, 3.5e-4, -0.25})
        for (double tolerance : {1e-3, 1e-6, 1e-9})
            for (double times : {1.01, -1.01, 0.99, -0.99}) {
                const double resolution = tolerance * std::fabs(target);
                const double value = target + times * resolution;
                const std::string shown = head(withinText(value, target, resolution));
                INFO("target " << target << ", value " << value << " printed " << shown);
                CHECK((std::fabs(readBack(shown) - target) > resolution) ==
                      (std::fabs(value - target) > resolution));
            }
    CHECK_THAT(text, Catch::Contains("needs 1 within 1.000e-09"));
    // Just outside the tolerance, and just inside it.
    CHECK(head(withinText(1.0 + 1.2e-9, 1.0, 1e-9)) == "1.0000000012");
    CHECK(readBack(head(withinText(1.0 + 0.5e-9, 1.0, 1e-9))) ==
          Approx(1.0 + 0.5e-9).epsilon(1e-12));
    CHECK_THAT(withinText(kNaN, 1.0, 1e-9), Catch::StartsWith("NaN (off by NaN"));
}

TEST_CASE("numPair, atMostText, atLeastText: a value and its bound print apart when they differ") {
    {
        const auto [a, b] = numPair(2.001e7, 2.0e7);
        CHECK(a == "2.001e+07");
        CHECK(b == "2.000e+07");
    }
    {
        const auto [a, b] = numPair(20000000.02, 2.0e7);
        CHECK(a != b);
        CHECK(readBack(a) > readBack(b));
    }
    {
        const double one = 1.0, next = std::nextafter(1.0, 2.0);
        const auto [a, b] = numPair(next, one);
        CHECK(a != b);
    }
    {
        const auto [a, b] = numPair(0.125, 0.125);
        CHECK(a == b);
        CHECK(a == "0.125");
    }
    const std::string above = atMostText(1.00004e-9, 1e-9);
    INFO(above);
    CHECK(head(above) != "1.000e-09");
    CHECK_THAT(above, Catch::Contains("(needs <= 1.00000e-09)"));
    CHECK(readBack(head(above)) > 1e-9);
    const std::string below = atLeastText(0.99999, 1.0);
    CHECK(readBack(head(below)) < 1.0);
    CHECK(atMostText(0.0, 0.0) == "0 (needs <= 0)");
}

TEST_CASE("a passing check whose line shows a NaN or Inf is a failure that says so") {
    std::vector<std::string> details;
    Verdicts v;
    CHECK_FALSE(v.check(true, "largest error -nan (needs <= 1e-9)", details));
    CHECK_FALSE(v.passed);
    REQUIRE(details.size() == 1);
    CHECK_THAT(details[0], Catch::StartsWith("FAIL  largest error -nan"));
    CHECK_THAT(details[0], Catch::Contains("NaN or Inf"));

    for (const std::string line : {"mean NaN ± 0.1 vs 1", "ratio inf", "ratio -inf, needs 1",
                                   "value nan", "RMSE Infinity", "(NaN)"}) {
        Verdicts w;
        std::vector<std::string> d;
        INFO(line);
        CHECK_FALSE(w.check(true, line, d));
        CHECK_THAT(d.at(0), Catch::StartsWith("FAIL  "));
    }
    // Values handed in directly: one not finite fails the check, whatever its text.
    Verdicts w;
    std::vector<std::string> d;
    CHECK_FALSE(w.check(true, "pdf = 2", d, {2.0, kNaN}));
    CHECK_FALSE(w.check(true, "pdf = 2", d, {kInf}));
    CHECK_THAT(d.at(1), Catch::Contains("NaN or Inf"));

    // Words that only contain the letters do not trip it.
    Verdicts ok;
    std::vector<std::string> fine;
    for (const std::string line :
         {"every pixel is finite", "points inside the disc", "info", "infinite cone", "nano",
          "ratio 1.0000000012 (off by 1.2e-09; needs 1 within 1e-09)"})
        CHECK(ok.check(true, line, fine, {1.0, 0.0}));
    CHECK(ok.passed);
    for (const std::string& line : fine)
        CHECK_THAT(line, Catch::StartsWith("ok    "));
}

TEST_CASE("a passing check never reports p < α") {
    // The student's line: a t-test that rejects, on an ok line.
    std::vector<std::string> details;
    Verdicts v;
    CHECK_FALSE(v.check(true, "R mean 1.5 ± 1e-4 vs 1.4, t(9999) = 11.3 (p = 3.2e-29 < α = 3.3e-6)",
                        details));
    CHECK_FALSE(v.passed);
    CHECK_THAT(details.at(0), Catch::StartsWith("FAIL  "));
    CHECK_THAT(details.at(0), Catch::Contains("p < α"));
    // A test that does not reject passes.
    Verdicts w;
    CHECK(w.check(true, "t(9999) = 0.41 (p = 0.68 ≥ α = 3.3e-6)", details));
    CHECK(w.passed);
    // A failing check stays failing, with its line as it was.
    Verdicts x;
    CHECK_FALSE(x.check(false, "t(9999) = 11.3 (p = 3.2e-29 < α = 3.3e-6)", details));
    CHECK(details.back() == "FAIL  t(9999) = 11.3 (p = 3.2e-29 < α = 3.3e-6)");
}

TEST_CASE("judge's text matches its verdict for every p") {
    for (double p : {0.0, 1e-300, 1e-29, 3.2e-6, 3.3e-6, 3.4e-6, 0.01, 0.5, 1.0}) {
        HypothesisTest h;
        h.valid = true;
        h.p = p;
        h.label = "t(9999) = 1";
        const Verdict t = judge(h, 3.3e-6);
        INFO("p = " << p << ": " << t.text);
        CHECK(t.pass == (p >= 3.3e-6));
        CHECK(reportsRejection(t.text) == !t.pass);
        std::vector<std::string> details;
        Verdicts v;
        CHECK(v.check(t.pass, t.text, details) == t.pass);
    }
}

TEST_CASE("describeMean prints the digits the standard error resolves") {
    Summary s;
    s.n = 10000;
    s.mean = 1.77620;
    s.standardError = 1e-5; // a t-test of this mean against 1.77610 rejects (t = 10)
    const std::string text = describeMean(s, 1.77610);
    INFO(text);
    CHECK(text == "mean 1.7762 ± 1.0e-05 vs 1.7761");
    // No spread: as many digits as tell the mean from the expected value.
    Summary constant;
    constant.n = 100;
    constant.mean = 1.7761000001;
    CHECK(describeMean(constant, 1.7761) == "mean 1.7761000001 ± 0 vs 1.7761");
}
