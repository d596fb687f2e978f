// Text helpers shared by the report writers: making arbitrary bytes safe to print, number
// formats, and the lab grouping every format presents the same way.
#pragma once

#include "core/result.h"

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace mc::grade {

/// `s` as valid UTF-8 holding only characters every format can carry: each invalid sequence
/// (stray continuation byte, overlong form, surrogate, code point above U+10FFFF, truncated
/// sequence) becomes U+FFFD; control characters other than tab and newline (C0, DEL, C1) and the
/// non-characters U+FFFE and U+FFFF are dropped, because XML 1.0 forbids most of them and on a
/// terminal they are escape sequences the student controls. "\r\n" becomes "\n".
std::string cleanText(std::string_view s);

/// `s` cut to at most `maxBytes` bytes on a UTF-8 character boundary, with a note saying how many
/// bytes were left off; unchanged when it fits. The note counts toward `maxBytes` when it fits.
std::string truncateText(const std::string& s, std::size_t maxBytes);

/// cleanText(s) on one line: newlines and tabs become spaces, and it is cut to `maxBytes` bytes
/// on a character boundary, ending in "…" when cut. For fields meant as one line (names, ids,
/// summaries) that a test might still fill with anything.
std::string oneLine(std::string_view s, std::size_t maxBytes);

/// The first `maxLines` lines of `s`, each cut to `maxColumns` bytes, plus "… (N more lines)".
std::string firstLines(const std::string& s, std::size_t maxLines, std::size_t maxColumns);

/// `v`, or 0 when it is NaN or infinite: a report always states finite numbers.
double finiteOr0(double v);

/// Points with one decimal ("2.0", "0.5"); more decimals only when one would misstate them.
std::string formatPoints(double points);

/// A probability for people: "1e-4", "2.5e-6", "0.05", "0".
std::string formatProbability(double p);

/// Seconds for people: "0.012 s", "3.4 s", "2 min 05 s".
std::string formatSeconds(double seconds);

/// `v` in fixed notation with `decimals` decimals, for machine-read attributes (JUnit's time).
std::string formatFixed(double v, int decimals);

/// "hidden", "after due date", "after published", or "" for visible tests.
std::string visibilityNote(Visibility v);

/// One lab as every report shows it: its summary (when the report has one), its tests in report
/// order, and a number for Gradescope's "lab.test" numbering.
struct LabGroup {
    std::string lab;
    const LabSummary* summary = nullptr; ///< nullptr when report.labs does not name this lab
    std::vector<const TestResult*> tests;
    int number = 0;     ///< the lab name's leading digits ("02_x" -> 2), else its position
    double score = 0.0; ///< sum over `tests`; the summary's figures when it has no tests
    double maxScore = 0.0;
    bool buildFailed() const { return summary && !summary->built; }
};

/// Labs in report.labs order, then labs only the tests name, in order of first appearance.
/// Every test lands in exactly one group.
std::vector<LabGroup> groupByLab(const GradeReport& report);

/// The run's points, NaN or infinite test scores counted as 0 (GradeReport::score() otherwise).
double totalScore(const GradeReport& report);
double totalMaxScore(const GradeReport& report);

/// "2.3": the group's number, then the test's 1-based position within it.
std::string testNumber(const LabGroup& group, std::size_t indexInGroup);

} // namespace mc::grade
