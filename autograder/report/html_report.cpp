#include "html_report.h"

#include "mc/markup.h"
#include "mc/text_file.h"
#include "report_text.h"

namespace mc::grade {

namespace {

constexpr std::size_t kLineBytes = 4000;
constexpr std::size_t kStudentOutputBytes = 64 * 1024;
constexpr std::size_t kBuildLogBytes = 64 * 1024;

// Sober, print-friendly; status colours follow the common green / red / amber / purple.
const char kStyle[] = R"css(
:root { --fg: #1f2328; --muted: #59636e; --line: #d1d9e0; --bg-soft: #f6f8fa;
  --pass: #1a7f37; --pass-bg: #dafbe1; --fail: #cf222e; --fail-bg: #ffebe9;
  --todo: #9a6700; --todo-bg: #fff8c5; --err: #8250df; --err-bg: #fbefff; }
* { box-sizing: border-box; }
body { margin: 0; color: var(--fg); background: #fff;
  font: 15px/1.5 system-ui, -apple-system, "Segoe UI", Roboto, "Helvetica Neue", Arial, sans-serif; }
main { max-width: 1100px; margin: 0 auto; padding: 28px 28px 48px; }
header.top { display: flex; justify-content: space-between; align-items: flex-end; gap: 24px;
  border-bottom: 2px solid var(--fg); padding-bottom: 14px; }
h1 { font-size: 26px; margin: 0; font-weight: 650; }
.submission { margin: 4px 0 0; color: var(--muted); font-family: ui-monospace, "SFMono-Regular",
  Menlo, Consolas, monospace; font-size: 13.5px; word-break: break-all; }
.total { text-align: right; white-space: nowrap; }
.total .points { font-size: 34px; font-weight: 700; }
.total .of { font-size: 20px; color: var(--muted); }
.total .pct { display: block; color: var(--muted); font-size: 14px; }
dl.facts { display: grid; grid-template-columns: max-content 1fr; gap: 2px 18px; margin: 16px 0;
  font-size: 14px; }
dl.facts dt { color: var(--muted); }
dl.facts dd { margin: 0; }
code, pre, .mono { font-family: ui-monospace, "SFMono-Regular", Menlo, Consolas, monospace; }
code { font-size: 13px; background: var(--bg-soft); padding: 1px 5px; border-radius: 4px; }
.counts { display: flex; gap: 8px; flex-wrap: wrap; margin: 10px 0 8px; }
section.lab { margin-top: 34px; }
h2 { font-size: 19px; margin: 0 0 10px; padding-bottom: 6px; border-bottom: 1px solid var(--line);
  display: flex; gap: 10px; align-items: baseline; }
h2 .lab-id { font-family: ui-monospace, Menlo, Consolas, monospace; font-size: 15px;
  color: var(--muted); font-weight: 500; }
h2 .sub { margin-left: auto; font-size: 15px; font-weight: 600; white-space: nowrap; }
table { width: 100%; border-collapse: collapse; font-size: 14px; }
th { text-align: left; font-weight: 600; color: var(--muted); border-bottom: 1px solid var(--line);
  padding: 6px 8px; font-size: 12.5px; text-transform: uppercase; letter-spacing: .03em; }
td { padding: 7px 8px; border-bottom: 1px solid var(--line); vertical-align: top; }
tr.row-failed td:first-child, tr.row-error td:first-child, tr.row-todo td:first-child {
  box-shadow: inset 3px 0 0 var(--fail); }
tr.row-todo td:first-child { box-shadow: inset 3px 0 0 var(--todo); }
tr.row-error td:first-child { box-shadow: inset 3px 0 0 var(--err); }
td.num { white-space: nowrap; text-align: right; font-variant-numeric: tabular-nums; }
td.no { color: var(--muted); white-space: nowrap; font-variant-numeric: tabular-nums; }
td .id { color: var(--muted); font-size: 12.5px; font-family: ui-monospace, Menlo, Consolas, monospace; }
td.summary { color: #31363b; word-break: break-word; }
a { color: #0969da; text-decoration: none; }
a:hover { text-decoration: underline; }
.pill { display: inline-block; padding: 1px 9px; border-radius: 999px; font-size: 12.5px;
  font-weight: 600; white-space: nowrap; border: 1px solid transparent; }
.pill.passed { color: var(--pass); background: var(--pass-bg); border-color: #aceebb; }
.pill.failed { color: var(--fail); background: var(--fail-bg); border-color: #ffcecb; }
.pill.todo { color: var(--todo); background: var(--todo-bg); border-color: #f5e0a0; }
.pill.error { color: var(--err); background: var(--err-bg); border-color: #e6d3fa; }
.badge { display: inline-block; margin-left: 6px; padding: 0 6px; border-radius: 4px;
  font-size: 11.5px; color: var(--muted); border: 1px solid var(--line); vertical-align: 1px; }
.build-failed { border: 1px solid #ffcecb; background: var(--fail-bg); border-radius: 6px;
  padding: 10px 14px; margin: 8px 0 14px; }
.build-failed pre { background: #fff; }
.note { color: #57606a; font-style: italic; margin: 0.3em 0; }
details.test { border: 1px solid var(--line); border-radius: 6px; margin: 12px 0; background: #fff; }
details.test > summary { cursor: pointer; padding: 9px 14px; background: var(--bg-soft);
  border-radius: 6px; font-weight: 600; }
details.test[open] > summary { border-bottom: 1px solid var(--line); border-radius: 6px 6px 0 0; }
details.test > summary .pts { float: right; font-weight: 500; color: var(--muted); }
.body { padding: 4px 16px 12px; }
.body ul { margin: 6px 0; padding-left: 20px; }
.body li { margin: 2px 0; font-family: ui-monospace, Menlo, Consolas, monospace; font-size: 13px; }
.diagnosis { border-left: 4px solid var(--todo); background: var(--todo-bg); padding: 8px 12px;
  margin: 10px 0; border-radius: 0 4px 4px 0; }
.relied { color: var(--muted); font-size: 13.5px; margin: 6px 0; }
h4 { margin: 14px 0 4px; font-size: 13px; color: var(--muted); text-transform: uppercase;
  letter-spacing: .03em; }
pre { background: var(--bg-soft); border: 1px solid var(--line); border-radius: 6px;
  padding: 10px 12px; font-size: 12.5px; line-height: 1.45; overflow: auto; max-height: 420px;
  white-space: pre-wrap; word-break: break-all; margin: 6px 0; }
.figures { display: flex; flex-wrap: wrap; gap: 14px; margin: 8px 0; }
figure { margin: 0; width: 232px; }
figure:has(img[src$=".svg"]) { width: 520px; max-width: 100%; }
figure img { width: 100%; height: auto; border: 1px solid var(--line); border-radius: 4px;
  image-rendering: pixelated; background: #fff; }
figure img[src$=".svg"] { image-rendering: auto; }
figcaption { font-size: 12.5px; color: var(--muted); margin-top: 3px; }
.panels { display: grid; grid-template-columns: repeat(3, minmax(0, 1fr)); gap: 12px; margin: 10px 0; }
.panels figure { width: auto; }
.panels img { min-width: 100%; }
.zoom { display: none; }
.zoom:target { display: flex; position: fixed; inset: 0; z-index: 10; gap: 12px; padding: 24px;
  background: rgba(20, 22, 26, .92); align-items: center; justify-content: center; }
.zoom figure { width: auto; flex: 1 1 0; max-width: 32vw; }
.zoom img { width: 100%; image-rendering: pixelated; border-color: #444; }
.zoom figcaption { color: #eee; font-size: 14px; }
p.empty { color: var(--muted); font-style: italic; }
footer { margin-top: 40px; color: var(--muted); font-size: 12.5px; border-top: 1px solid var(--line);
  padding-top: 10px; }
@media print { details.test { break-inside: avoid; } pre { max-height: none; } }
)css";

// Escapes already-clean text for element content and double-quoted attributes alike.
std::string escape(const std::string& clean) {
    return mc::escapeMarkup(clean);
}

std::string h(const std::string& s) {
    return escape(oneLine(s, kLineBytes));
}

// A relative URL for an attachment path: bytes outside the unreserved set and '/' are
// percent-encoded, so "a b.png" works and "javascript:x" stays a harmless relative path.
std::string relativeUrl(const std::string& path) {
    static const char kHex[] = "0123456789ABCDEF";
    std::string out;
    for (char ch : path) {
        const auto c = static_cast<unsigned char>(ch);
        const bool keep = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') ||
                          (c >= '0' && c <= '9') || c == '-' || c == '.' || c == '_' || c == '~' ||
                          c == '/';
        if (keep)
            out += static_cast<char>(c);
        else
            out += std::string("%") + kHex[c >> 4] + kHex[c & 15];
    }
    // A leading "//" would be read as a host name.
    if (out.rfind("//", 0) == 0) out.insert(0, ".");
    return out;
}

const char* statusClass(Status s) {
    switch (s) {
    case Status::Passed:
        return "passed";
    case Status::Failed:
        return "failed";
    case Status::NotImplemented:
        return "todo";
    case Status::Error:
        return "error";
    }
    return "error";
}

std::string pill(Status s) {
    return std::string("<span class=\"pill ") + statusClass(s) + "\">" + statusName(s) + "</span>";
}

std::string points(double score, double max) {
    return formatPoints(score) + "&thinsp;/&thinsp;" + formatPoints(max);
}

std::string badge(const TestResult& t) {
    const std::string note = visibilityNote(t.visibility);
    return note.empty() ? "" : "<span class=\"badge\">" + note + "</span>";
}

bool endsWith(const std::string& s, const std::string& tail) {
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// An image test's three pictures of one image (image/image_test.cpp attaches them in this
// order): NAME_student.png, NAME_reference.png, NAME_z.png.
bool isImageTestTriple(const std::vector<Attachment>& a, std::size_t i) {
    if (i + 2 >= a.size() || !endsWith(a[i].file, "_student.png")) return false;
    const std::string stem = a[i].file.substr(0, a[i].file.size() - 12);
    return a[i + 1].file == stem + "_reference.png" && a[i + 2].file == stem + "_z.png";
}

// The three side by side, a third of the page's width each (never below the picture's own size,
// pixels kept sharp); a click shows them over the whole window (CSS :target, no script, as the
// page's Content-Security-Policy wants), and a click there goes back to the test.
std::string imagePanels(const std::vector<Attachment>& a, std::size_t i, const std::string& zoomId,
                        const std::string& backAnchor) {
    std::string row, zoom;
    for (std::size_t k = i; k < i + 3; ++k) {
        const std::string url = escape(relativeUrl(a[k].file));
        row += "<figure><a href=\"#" + zoomId + "\" title=\"click to enlarge\"><img src=\"" + url +
               "\" alt=\"" + h(a[k].title) + "\" loading=\"lazy\"></a><figcaption>" +
               h(a[k].title) + "</figcaption></figure>\n";
        zoom += "<figure><img src=\"" + url + "\" alt=\"" + h(a[k].title) + "\"><figcaption>" +
                h(a[k].title) + "</figcaption></figure>\n";
    }
    return "<div class=\"panels\">\n" + row + "</div>\n<a class=\"zoom\" id=\"" + zoomId +
           "\" href=\"#" + backAnchor + "\" title=\"click to go back\">\n" + zoom + "</a>\n";
}

// Failed tests always get one; others when it would say more than their table row.
bool hasDetailsBlock(const TestResult& t) {
    return t.status == Status::Failed || !t.attachments.empty() || !t.studentOutput.empty() ||
           !t.details.empty() || !t.diagnosis.empty() || !t.reliedOn.empty();
}

std::string detailsBlock(const TestResult& t, const std::string& anchor, const std::string& no) {
    std::string out = "<details class=\"test\" id=\"" + anchor + "\"" +
                      (t.status == Status::Passed ? "" : " open") + "><summary>" + pill(t.status) +
                      " " + no + " " + h(t.name.empty() ? t.id : t.name) + badge(t) +
                      "<span class=\"pts\">" + points(t.score, t.maxScore) +
                      "</span></summary>\n<div class=\"body\">\n";
    out += "<p><span class=\"id\"><code>" + h(t.lab) + "/" + h(t.id) + "</code></span> " +
           h(t.summary) + "</p>\n";
    if (!t.diagnosis.empty())
        out += "<p class=\"diagnosis\"><strong>Looks like:</strong> " + h(t.diagnosis) + "</p>\n";
    if (!t.details.empty()) {
        out += "<ul>\n";
        for (const std::string& d : t.details)
            out += "<li>" + h(d) + "</li>\n";
        out += "</ul>\n";
    }
    for (const std::string& r : t.reliedOn)
        out += "<p class=\"relied\">Relied on: " + h(r) + "</p>\n";
    if (!t.attachments.empty()) {
        std::string figures;
        for (std::size_t i = 0; i < t.attachments.size(); ++i) {
            if (isImageTestTriple(t.attachments, i)) {
                out += imagePanels(t.attachments, i, anchor + "-z" + std::to_string(i), anchor);
                i += 2;
                continue;
            }
            const Attachment& a = t.attachments[i];
            const std::string url = escape(relativeUrl(a.file));
            figures += "<figure><a href=\"" + url + "\"><img src=\"" + url + "\" alt=\"" +
                       h(a.title) + "\" loading=\"lazy\"></a><figcaption>" + h(a.title) +
                       "</figcaption></figure>\n";
        }
        if (!figures.empty()) out += "<div class=\"figures\">\n" + figures + "</div>\n";
    }
    const std::string output = cleanText(t.studentOutput);
    if (!output.empty())
        out += "<h4>Student output</h4>\n<pre>" +
               escape(truncateText(output, kStudentOutputBytes)) + "</pre>\n";
    return out + "</div>\n</details>\n";
}

std::string labSection(const LabGroup& g, std::size_t* anchorCounter) {
    std::string out = "<section class=\"lab\">\n<h2><span class=\"lab-id\">" + h(g.lab) +
                      "</span>" + (g.summary ? h(g.summary->title) : "") + "<span class=\"sub\">" +
                      points(g.score, g.maxScore) + "</span></h2>\n";
    if (g.buildFailed()) {
        const std::string log = cleanText(g.summary->buildLog);
        out += "<div class=\"build-failed\"><strong>This lab did not build.</strong> Its tests "
               "could not run.\n<pre>" +
               (log.empty() ? std::string("(the build wrote no log)")
                            : escape(truncateText(log, kBuildLogBytes))) +
               "</pre></div>\n";
    }
    if (g.summary)
        for (const std::string& note : g.summary->notes)
            out += "<p class=\"note\">" + h(note) + "</p>\n";
    if (g.tests.empty())
        return out + "<p class=\"empty\">No tests ran for this lab.</p>\n</section>\n";

    std::string table = "<table>\n<thead><tr><th>#</th><th>Status</th><th>Test</th><th>Result</th>"
                        "<th style=\"text-align:right\">Points</th></tr></thead>\n<tbody>\n";
    std::string blocks;
    for (std::size_t k = 0; k < g.tests.size(); ++k) {
        const TestResult& t = *g.tests[k];
        const std::string no = testNumber(g, k);
        const std::string anchor = "t" + std::to_string((*anchorCounter)++);
        std::string name = h(t.name.empty() ? t.id : t.name);
        if (hasDetailsBlock(t)) name = "<a href=\"#" + anchor + "\">" + name + "</a>";
        table += std::string("<tr class=\"row-") + statusClass(t.status) + "\"><td class=\"no\">" +
                 no + "</td><td>" + pill(t.status) + "</td><td>" + name + badge(t) +
                 "<div class=\"id\">" + h(t.id) + "</div></td><td class=\"summary\">" +
                 h(t.summary) + "</td><td class=\"num\">" + points(t.score, t.maxScore) +
                 "</td></tr>\n";
        if (hasDetailsBlock(t)) blocks += detailsBlock(t, anchor, no);
    }
    return out + table + "</tbody>\n</table>\n" + blocks + "</section>\n";
}

} // namespace

std::string htmlReport(const GradeReport& report) {
    const double total = totalScore(report), max = totalMaxScore(report);
    const std::string seed = std::to_string(report.seed);
    const std::string submission =
        report.submission.empty() ? std::string("(no submission named)") : h(report.submission);
    int counts[4] = {0, 0, 0, 0};
    for (const TestResult& t : report.tests) {
        const int s = static_cast<int>(t.status);
        if (s >= 0 && s < 4) ++counts[s];
    }

    std::string out = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
                      "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; "
                      "style-src 'unsafe-inline'; img-src 'self' file: data:\">\n"
                      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
                      "<title>Grade report \xE2\x80\x94 " +
                      submission + "</title>\n<style>" + kStyle +
                      "</style>\n</head>\n<body>\n<main>\n";
    out += "<header class=\"top\"><div><h1>mclab grade report</h1><p class=\"submission\">" +
           submission + "</p></div>\n<div class=\"total\"><span class=\"points\">" +
           formatPoints(total) + "</span> <span class=\"of\">/ " + formatPoints(max) + "</span>";
    if (max > 0.0)
        out += "<span class=\"pct\">" + formatFixed(100.0 * total / max, 1) + " %</span>";
    out += "</div></header>\n";

    out += "<dl class=\"facts\">\n<dt>Seed</dt><dd><code>" + seed +
           "</code> \xE2\x80\x94 reproduce with <code>--seed " + seed + "</code></dd>\n";
    out += "<dt>False failures</dt><dd>a correct solution fails by chance with probability at "
           "most " +
           formatProbability(report.familyAlpha) +
           " over the whole run (\xCE\xB1 = " + formatProbability(report.perCheckAlpha) +
           " for each of " + std::to_string(report.totalChecks) +
           " statistical checks, \xC5\xA0id\xC3\xA1k)</dd>\n";
    if (!report.startedAt.empty()) out += "<dt>Started</dt><dd>" + h(report.startedAt) + "</dd>\n";
    out += "<dt>Run time</dt><dd>" + formatSeconds(report.seconds) + "</dd>\n</dl>\n";

    out += "<div class=\"counts\">";
    const Status order[4] = {Status::Passed, Status::Failed, Status::NotImplemented, Status::Error};
    for (Status s : order)
        out += std::string("<span class=\"pill ") + statusClass(s) + "\">" +
               std::to_string(counts[static_cast<int>(s)]) + " " + statusName(s) +
               (s == Status::Error && counts[static_cast<int>(s)] != 1 ? "s" : "") + "</span>";
    out += "</div>\n";

    const std::vector<LabGroup> groups = groupByLab(report);
    if (groups.empty()) out += "<p class=\"empty\">No labs were graded.</p>\n";
    std::size_t anchorCounter = 1;
    for (const LabGroup& g : groups)
        out += labSection(g, &anchorCounter);

    out += "<footer>mclab autograder \xC2\xB7 seed " + seed +
           " \xC2\xB7 figures are files beside this page</footer>\n</main>\n</body>\n</html>\n";
    return out;
}

bool writeHtmlReport(const std::string& path, const GradeReport& report, std::string* error) {
    return mc::writeTextFileAtomically(path, htmlReport(report), error);
}

} // namespace mc::grade
