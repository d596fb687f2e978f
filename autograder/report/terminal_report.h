// The report on the grader's terminal: one line a test, the failures explained beneath them.
#pragma once

#include "core/result.h"

#include <string>

namespace mc::grade {

/// The whole report as text, newline-terminated lines:
///   a header naming the submission; per lab a line with its title and subtotal (and, when it did
///   not build, the first 20 lines of its build log); per test a line
///     "[ 2.0/2.0] PASS  01_integrate/integrate_unbiased  integrate() is unbiased — <summary>"
///   with, below tests that did not pass only, their details, "looks like: <diagnosis>", what they
///   relied on and the first lines of the student's output; finally the total, the seed
///   ("reproduce with --seed N"), the family-wise false-failure probability with the per-check α,
///   and the run time. Hidden tests are listed, marked "(hidden)": this report is the instructor's.
/// `color` adds ANSI colours (pass it isatty(stdout)). Whatever the report's strings hold, the
/// text is valid UTF-8 and carries no control character but newline and tab beyond the colours,
/// so student output cannot send escape sequences to the terminal.
std::string terminalReport(const GradeReport& report, bool color);

} // namespace mc::grade
