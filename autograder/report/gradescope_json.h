// Gradescope's results.json, written from a GradeReport.
#pragma once

#include "core/result.h"

#include <string>

namespace mc::grade {

/// Per-test `output` beyond this many bytes is cut (the student's output goes last, so it is what
/// gets cut), keeping the page Gradescope shows readable.
constexpr std::size_t kGradescopeTestOutputBytes = 8192;

/// results.json as text (UTF-8, 2-space indented), with Gradescope's fields:
///   score (sum of the tests' scores), execution_time (whole seconds, rounded up), output (seed,
///   α, and the build log of each lab that did not build), output_format "text", visibility
///   "visible", stdout_visibility "hidden" (the grader's stdout is the instructor's terminal
///   report, hidden tests included), and tests[], each with score, max_score, status ("passed" for
///   passed tests, "failed" for every other status), name, number ("lab.test", e.g. "1.3", from the
///   lab's leading digits), output (summary, details, diagnosis, relied-on, student output),
///   output_format "text", tags [lab] and visibility.
/// Valid JSON whatever bytes the report's strings hold: invalid UTF-8 becomes U+FFFD, control
/// characters other than newline and tab are dropped, NaN and infinite numbers become 0.
std::string gradescopeJson(const GradeReport& report);

/// gradescopeJson(report) written atomically to `path` (normally
/// /autograder/results/results.json). Returns false and sets `error` (path and reason).
bool writeGradescopeJson(const std::string& path, const GradeReport& report, std::string* error);

} // namespace mc::grade
