#include "terminal_report.h"

#include "report_text.h"

#include <algorithm>

namespace mc::grade {

namespace {

constexpr std::size_t kLineBytes = 1000; // one-line fields beyond this are cut
constexpr std::size_t kOutputLines = 12; // student output shown under a failed test (verbose)
constexpr std::size_t kOutputLinesBrief = 4;
constexpr std::size_t kBuildLogLines = 20;
constexpr std::size_t kColumns = 200;
const std::string kIndent(11, ' '); // under the status word, past "[ 2.0/2.0] "

struct Palette {
    bool on;
    std::string wrap(const char* code, const std::string& s) const {
        return on ? std::string("\x1b[") + code + "m" + s + "\x1b[0m" : s;
    }
    std::string bold(const std::string& s) const { return wrap("1", s); }
    std::string dim(const std::string& s) const { return wrap("2", s); }
    std::string red(const std::string& s) const { return wrap("31", s); }
    std::string green(const std::string& s) const { return wrap("32", s); }
    std::string yellow(const std::string& s) const { return wrap("33", s); }
    std::string magenta(const std::string& s) const { return wrap("35", s); }
};

std::string statusWord(Status s, const Palette& p) {
    switch (s) {
    case Status::Passed:
        return p.green("PASS ");
    case Status::Failed:
        return p.red("FAIL ");
    case Status::NotImplemented:
        return p.yellow("TODO ");
    case Status::Error:
        return p.magenta("ERROR");
    }
    return p.magenta("ERROR");
}

std::string pad(std::string s, std::size_t width) {
    if (s.size() < width) s.insert(0, width - s.size(), ' ');
    return s;
}

// Each line of `block` indented, with `prefix` before it ("| " marks text the student wrote).
std::string indentLines(const std::string& block, const std::string& prefix) {
    std::string out;
    std::size_t start = 0;
    while (start < block.size()) {
        std::size_t end = block.find('\n', start);
        if (end == std::string::npos) end = block.size();
        out += kIndent + prefix + block.substr(start, end - start) + "\n";
        start = end + 1;
    }
    return out;
}

std::string testLines(const TestResult& t, const Palette& p, bool verbose) {
    std::string line = "[" + pad(formatPoints(t.score), 4) + "/" + formatPoints(t.maxScore) + "] " +
                       statusWord(t.status, p) + " " + oneLine(t.lab, kLineBytes) + "/" +
                       oneLine(t.id, kLineBytes) + "  " + oneLine(t.name, kLineBytes);
    const std::string note = visibilityNote(t.visibility);
    if (!note.empty()) line += " " + p.dim("(" + note + ")");
    if (t.status == Status::NotImplemented) line += " " + p.dim("(not implemented)");
    if (!t.summary.empty()) line += " \xE2\x80\x94 " + oneLine(t.summary, kLineBytes);
    std::string out = line + "\n";
    if (t.status == Status::Passed) return out;

    if (!t.diagnosis.empty())
        out += kIndent + p.yellow("looks like: ") + oneLine(t.diagnosis, kLineBytes) + "\n";
    if (verbose) {
        for (const std::string& d : t.details)
            out += kIndent + oneLine(d, kLineBytes) + "\n";
    } else {
        // The first failing check, and how many more there are; the figure lines alone when no
        // check line failed (they are then what explains the verdict).
        std::vector<const std::string*> failing, figures;
        std::size_t passed = 0;
        for (const std::string& d : t.details) {
            if (d.rfind("FAIL", 0) == 0)
                failing.push_back(&d);
            else if (d.rfind("ok", 0) == 0)
                ++passed;
            else
                figures.push_back(&d);
        }
        const std::size_t more = failing.size() > 1 ? failing.size() - 1 : 0;
        if (!failing.empty()) {
            out += kIndent + oneLine(*failing.front(), kLineBytes);
            if (more + passed > 0)
                out += "  " + p.dim("[" + std::to_string(more) + " more failing, " +
                                    std::to_string(passed) + " passed: --verbose]");
            out += "\n";
        } else {
            for (const std::string* f : figures)
                out += kIndent + oneLine(*f, kLineBytes) + "\n";
        }
    }
    const std::string output = cleanText(t.studentOutput);
    if (!output.empty()) {
        out += kIndent + p.dim("student output:") + "\n";
        out += indentLines(firstLines(output, verbose ? kOutputLines : kOutputLinesBrief, kColumns),
                           "| ");
    }
    return out;
}

} // namespace

std::string terminalReport(const GradeReport& report, bool color) {
    TerminalOptions options;
    options.color = color;
    return terminalReport(report, options);
}

std::string terminalReport(const GradeReport& report, const TerminalOptions& options) {
    const Palette p{options.color};
    std::string out = p.bold("mclab grade report") + ": " +
                      (report.submission.empty() ? std::string("(no submission named)")
                                                 : oneLine(report.submission, kLineBytes));
    if (!report.startedAt.empty()) out += "  (started " + oneLine(report.startedAt, 64) + ")";
    out += "\n";

    const std::vector<LabGroup> groups = groupByLab(report);
    if (groups.empty()) out += "\nNo labs were graded.\n";
    for (const LabGroup& g : groups) {
        std::string header = oneLine(g.lab, kLineBytes);
        if (g.summary && !g.summary->title.empty())
            header += " \xE2\x80\x94 " + oneLine(g.summary->title, kLineBytes);
        out +=
            "\n" + p.bold(header) + "  " + formatPoints(g.score) + "/" + formatPoints(g.maxScore);
        if (g.buildFailed()) out += "  " + p.red("BUILD FAILED");
        out += "\n";
        if (g.buildFailed()) {
            const std::string log = cleanText(g.summary->buildLog);
            if (log.empty())
                out += kIndent + "(the build wrote no log)\n";
            else
                out += indentLines(firstLines(log, kBuildLogLines, kColumns), "| ");
        }
        if (g.summary)
            for (const std::string& note : g.summary->notes)
                out += kIndent + p.dim("note: " + oneLine(note, 4 * kLineBytes)) + "\n";
        // What the lab's tests relied on is the same for each of them: said once.
        std::vector<std::string> reliedOn;
        for (const TestResult* t : g.tests)
            for (const std::string& r : t->reliedOn)
                if (std::find(reliedOn.begin(), reliedOn.end(), r) == reliedOn.end())
                    reliedOn.push_back(r);
        for (const std::string& r : reliedOn)
            out += kIndent + p.dim("relied on: " + oneLine(r, kLineBytes)) + "\n";
        if (g.tests.empty() && !g.buildFailed()) out += kIndent + p.dim("(no tests)") + "\n";
        std::size_t hidden = 0;
        for (const TestResult* t : g.tests) {
            if (options.failuresOnly && t->status == Status::Passed) {
                ++hidden;
                continue;
            }
            out += testLines(*t, p, options.verbose);
        }
        if (hidden > 0)
            out += kIndent +
                   p.dim(std::to_string(hidden) + " passed test" + (hidden == 1 ? "" : "s") +
                         " not shown (--failures)") +
                   "\n";
    }

    const double total = totalScore(report), max = totalMaxScore(report);
    std::string totalLine = formatPoints(total) + "/" + formatPoints(max);
    if (max > 0.0) totalLine += "  (" + formatFixed(100.0 * total / max, 1) + " %)";
    const std::string seed = std::to_string(report.seed);
    out += "\n" + p.bold("Total     ") + " " + p.bold(totalLine) + "\n";
    out += "Seed       " + seed + " (reproduce with --seed " + seed + ")\n";
    out += "Statistics family-wise false-failure probability " +
           formatProbability(report.familyAlpha) +
           "; \xCE\xB1 = " + formatProbability(report.perCheckAlpha) +
           " per check (\xC5\xA0id\xC3\xA1k over " + std::to_string(report.totalChecks) +
           " checks)\n";
    out += "Run time   " + formatSeconds(report.seconds) + "\n";
    return out;
}

} // namespace mc::grade
