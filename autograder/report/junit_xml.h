// JUnit XML, the format CI servers (GitLab, Jenkins, GitHub test reporters) read.
#pragma once

#include "core/result.h"

#include <string>

namespace mc::grade {

/// The report as JUnit XML (UTF-8, XML 1.0): a <testsuites> root with tests/failures/errors
/// totals and the run's time; one <testsuite name="lab"> per lab with its own counts and
/// properties (seed, family_alpha, per_check_alpha, statistical_checks, title, score); per test a
///   <testcase classname="lab" name="id" time="seconds">
/// holding <failure message="summary" type="failed"> (status Failed) or <error message="summary"
/// type="error|not implemented"> (Error, NotImplemented) whose text is the points, summary,
/// details, diagnosis and relied-on lines, and <system-out> with the student's output (cut at
/// 64 KB). A lab that did not build gets one more testcase, name="build", with an <error> holding
/// its build log; the counts include it. Text is escaped, invalid UTF-8 becomes U+FFFD and
/// characters XML 1.0 forbids (control characters) are dropped, so the file is well-formed
/// whatever the strings hold. Hidden tests are included: this file is for instructors.
std::string junitXml(const GradeReport& report);

/// junitXml(report) written atomically to `path`. Returns false and sets `error`.
bool writeJunitXml(const std::string& path, const GradeReport& report, std::string* error);

} // namespace mc::grade
