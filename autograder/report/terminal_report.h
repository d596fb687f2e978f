// The report on the grader's terminal: one line a test, the failures explained beneath them.
#pragma once

#include "core/result.h"

#include <string>

namespace mc::grade {

struct TerminalOptions {
    bool color = false;        ///< ANSI colours (pass isatty(stdout))
    bool verbose = false;      ///< every check line of a failed test, the passed ones too
    bool failuresOnly = false; ///< list only the tests that did not pass
};

/// The whole report as text, newline-terminated lines, the verdict first:
///   a header naming the submission; per lab a line with its title and subtotal (and, when it did
///   not build, the first 20 lines of its build log), its notes, and once what its tests relied
///   on; per test a line
///     "[ 2.0/2.0] PASS  01_integrate/integrate_unbiased  integrate() is unbiased — <summary>"
///   with, below tests that did not pass only, "looks like: <diagnosis>" first, then the first
///   check that failed with the count of the others (every detail line when verbose; the lines of
///   figures when no check line failed), then the first lines of the student's output; finally
///   the total, the seed ("reproduce with --seed N"), the family-wise false-failure probability
///   with the per-check α, and the run time. Hidden tests are listed, marked "(hidden)": this
///   report is the instructor's. Whatever the report's strings hold, the text is valid UTF-8 and
///   carries no control character but newline and tab beyond the colours, so student output
///   cannot send escape sequences to the terminal.
std::string terminalReport(const GradeReport& report, const TerminalOptions& options);
std::string terminalReport(const GradeReport& report, bool color);

} // namespace mc::grade
