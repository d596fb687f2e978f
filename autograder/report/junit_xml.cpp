#include "junit_xml.h"

#include "mc/text_file.h"
#include "report_text.h"

namespace mc::grade {

namespace {

constexpr std::size_t kLineBytes = 4000;
constexpr std::size_t kStudentOutputBytes = 64 * 1024;
constexpr std::size_t kBuildLogBytes = 64 * 1024;

// Escapes already-clean text. In attributes, newline and tab become references: a parser would
// otherwise normalise them to spaces.
std::string escape(const std::string& clean, bool attribute) {
    std::string out;
    out.reserve(clean.size());
    for (char c : clean) {
        switch (c) {
        case '&':
            out += "&amp;";
            break;
        case '<':
            out += "&lt;";
            break;
        case '>':
            out += "&gt;";
            break; // also keeps "]]>" out of text
        case '"':
            out += attribute ? "&quot;" : "\"";
            break;
        case '\'':
            out += attribute ? "&apos;" : "'";
            break;
        case '\n':
            out += attribute ? "&#10;" : "\n";
            break;
        case '\t':
            out += attribute ? "&#9;" : "\t";
            break;
        default:
            out += c;
        }
    }
    return out;
}

std::string attr(const std::string& name, const std::string& value) {
    return " " + name + "=\"" + escape(cleanText(value), true) + "\"";
}

std::string text(const std::string& s) {
    return escape(cleanText(s), false);
}

std::string property(const std::string& name, const std::string& value) {
    return "      <property" + attr("name", name) + attr("value", value) + "/>\n";
}

std::string failureText(const TestResult& t) {
    std::string out = "points " + formatPoints(t.score) + "/" + formatPoints(t.maxScore) + "\n";
    if (!t.summary.empty()) out += oneLine(t.summary, kLineBytes) + "\n";
    for (const std::string& d : t.details)
        out += "  " + oneLine(d, kLineBytes) + "\n";
    if (!t.diagnosis.empty()) out += "looks like: " + oneLine(t.diagnosis, kLineBytes) + "\n";
    for (const std::string& r : t.reliedOn)
        out += "relied on: " + oneLine(r, kLineBytes) + "\n";
    return out;
}

std::string testcase(const TestResult& t) {
    std::string out = "    <testcase" + attr("classname", oneLine(t.lab, kLineBytes)) +
                      attr("name", oneLine(t.id, kLineBytes)) +
                      attr("time", formatFixed(t.seconds, 3)) + ">\n";
    const std::string message = oneLine(t.summary.empty() ? t.name : t.summary, kLineBytes);
    if (t.status == Status::Failed) {
        out += "      <failure" + attr("message", message) + attr("type", "failed") + ">" +
               text(failureText(t)) + "</failure>\n";
    } else if (t.status != Status::Passed) {
        out += "      <error" + attr("message", message) + attr("type", statusName(t.status)) +
               ">" + text(failureText(t)) + "</error>\n";
    }
    if (!t.studentOutput.empty())
        out += "      <system-out>" +
               text(truncateText(cleanText(t.studentOutput), kStudentOutputBytes)) +
               "</system-out>\n";
    return out + "    </testcase>\n";
}

} // namespace

std::string junitXml(const GradeReport& report) {
    const std::vector<LabGroup> groups = groupByLab(report);
    int allTests = 0, allFailures = 0, allErrors = 0;
    std::string suites;
    for (const LabGroup& g : groups) {
        int tests = 0, failures = 0, errors = 0;
        double seconds = 0.0;
        std::string cases;
        if (g.buildFailed()) {
            ++tests;
            ++errors;
            cases += "    <testcase" + attr("classname", oneLine(g.lab, kLineBytes)) +
                     attr("name", "build") + attr("time", "0.000") + ">\n      <error" +
                     attr("message", "the lab did not build") + attr("type", "build") + ">" +
                     text(truncateText(cleanText(g.summary->buildLog), kBuildLogBytes)) +
                     "</error>\n    </testcase>\n";
        }
        for (const TestResult* t : g.tests) {
            ++tests;
            if (t->status == Status::Failed)
                ++failures;
            else if (t->status != Status::Passed)
                ++errors;
            seconds += finiteOr0(t->seconds);
            cases += testcase(*t);
        }
        suites += "  <testsuite" + attr("name", oneLine(g.lab, kLineBytes)) +
                  attr("tests", std::to_string(tests)) +
                  attr("failures", std::to_string(failures)) +
                  attr("errors", std::to_string(errors)) + attr("skipped", "0") +
                  attr("time", formatFixed(seconds, 3)) + ">\n    <properties>\n";
        suites += property("seed", std::to_string(report.seed));
        suites += property("family_alpha", formatProbability(report.familyAlpha));
        suites += property("per_check_alpha", formatProbability(report.perCheckAlpha));
        suites += property("statistical_checks", std::to_string(report.totalChecks));
        if (g.summary) suites += property("title", oneLine(g.summary->title, kLineBytes));
        suites += property("score", formatPoints(g.score) + "/" + formatPoints(g.maxScore));
        suites += "    </properties>\n" + cases + "  </testsuite>\n";
        allTests += tests;
        allFailures += failures;
        allErrors += errors;
    }
    return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites" +
           attr("name", "mclab grade: " + oneLine(report.submission, kLineBytes)) +
           attr("tests", std::to_string(allTests)) + attr("failures", std::to_string(allFailures)) +
           attr("errors", std::to_string(allErrors)) +
           attr("time", formatFixed(report.seconds, 3)) + ">\n" + suites + "</testsuites>\n";
}

bool writeJunitXml(const std::string& path, const GradeReport& report, std::string* error) {
    return mc::writeTextFileAtomically(path, junitXml(report), error);
}

} // namespace mc::grade
