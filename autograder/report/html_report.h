// The HTML report: one self-contained page with the results, the explanations and the figures.
#pragma once

#include "core/result.h"

#include <string>

namespace mc::grade {

/// The report as one HTML5 page (UTF-8) that needs nothing beyond itself and the attachments:
/// inline CSS, no script, no external resource, and a Content-Security-Policy forbidding scripts,
/// so it opens from file:// or any artifact server. It holds a header (submission, total score,
/// seed with "--seed N", family-wise false-failure probability and per-check α, run time, counts
/// by status), then per lab its subtotal, its build log when it did not build, and a table of its
/// tests (number, status colour, points, name, summary; hidden tests marked), then below the
/// table a details block for each failed test and each test with more to say than its row
/// (open unless it passed): details, "Looks like" diagnosis, relied-on, attachments as <img> with
/// their titles (paths relative to the page, percent-encoded so a path cannot become a URL scheme),
/// and the student's output (cut at 64 KB) in <pre>. Every string is escaped after invalid UTF-8
/// becomes U+FFFD and control characters are dropped, so text such as "</pre><script>" shows as
/// text. Hidden tests are included: filter the report before writing a page for students.
std::string htmlReport(const GradeReport& report);

/// htmlReport(report) written atomically to `path`; attachments' paths are relative to its
/// folder. Returns false and sets `error`.
bool writeHtmlReport(const std::string& path, const GradeReport& report, std::string* error);

} // namespace mc::grade
