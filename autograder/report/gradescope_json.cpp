#include "gradescope_json.h"

#include "mc/text_file.h"
#include "report_text.h"

#include <cmath>
#include <nlohmann/json.hpp>

namespace mc::grade {

namespace {

constexpr std::size_t kLineBytes = 2000;
constexpr std::size_t kBuildLogLines = 40;

// The verdict, the diagnosis and what the test relied on first, then the check lines: output
// past Gradescope's limit is cut from the end, and a long list of checks must not cut the rest.
std::string testOutput(const TestResult& t) {
    std::string out;
    if (!t.summary.empty()) out += oneLine(t.summary, kLineBytes) + "\n";
    if (t.status == Status::NotImplemented) out += "Not implemented yet.\n";
    if (!t.diagnosis.empty()) out += "Looks like: " + oneLine(t.diagnosis, kLineBytes) + "\n";
    for (const std::string& r : t.reliedOn)
        out += "Relied on: " + oneLine(r, kLineBytes) + "\n";
    for (const std::string& d : t.details)
        out += "  " + oneLine(d, kLineBytes) + "\n";
    const std::string student = cleanText(t.studentOutput);
    if (!student.empty()) out += "\nYour program printed:\n" + student;
    return truncateText(out, kGradescopeTestOutputBytes);
}

std::string runOutput(const GradeReport& report, const std::vector<LabGroup>& groups) {
    const std::string seed = std::to_string(report.seed);
    std::string out = "Seed " + seed + " (the grader reproduces this run with --seed " + seed +
                      "). A correct solution fails by chance with probability at most " +
                      formatProbability(report.familyAlpha) + " over the whole run (" +
                      std::to_string(report.totalChecks) + " statistical checks at \xCE\xB1 = " +
                      formatProbability(report.perCheckAlpha) + " each).\n";
    for (const LabGroup& g : groups) {
        if (g.summary)
            for (const std::string& note : g.summary->notes)
                out += "\nLab " + oneLine(g.lab, kLineBytes) + ": " +
                       oneLine(note, 4 * kLineBytes) + "\n";
        if (!g.buildFailed()) continue;
        out += "\nLab " + oneLine(g.lab, kLineBytes) + " did not build:\n" +
               firstLines(cleanText(g.summary->buildLog), kBuildLogLines, kLineBytes);
    }
    return truncateText(out, kGradescopeTestOutputBytes);
}

} // namespace

std::string gradescopeJson(const GradeReport& report) {
    using nlohmann::json;
    const std::vector<LabGroup> groups = groupByLab(report);
    json tests = json::array();
    for (const LabGroup& g : groups) {
        for (std::size_t k = 0; k < g.tests.size(); ++k) {
            const TestResult& t = *g.tests[k];
            const std::string name = t.name.empty() ? t.lab + "/" + t.id : t.name;
            tests.push_back({
                {"score", finiteOr0(t.score)},
                {"max_score", finiteOr0(t.maxScore)},
                {"status", t.status == Status::Passed ? "passed" : "failed"},
                {"name", oneLine(name, kLineBytes)},
                {"number", testNumber(g, k)},
                {"output", testOutput(t)},
                {"output_format", "text"},
                {"tags", json::array({oneLine(t.lab, kLineBytes)})},
                {"visibility", visibilityName(t.visibility)},
            });
        }
    }
    // Gradescope documents execution_time as whole seconds.
    const double seconds = std::max(0.0, finiteOr0(report.seconds));
    const json results = {
        {"score", totalScore(report)},
        {"execution_time", static_cast<long long>(std::ceil(std::min(seconds, 1e15)))},
        {"output", runOutput(report, groups)},
        {"output_format", "text"},
        {"visibility", "visible"},
        {"stdout_visibility", "hidden"},
        {"tests", tests},
    };
    // Every string is already valid UTF-8; "replace" only keeps dump() total should that fail.
    return results.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}

bool writeGradescopeJson(const std::string& path, const GradeReport& report, std::string* error) {
    return mc::writeTextFileAtomically(path, gradescopeJson(report), error);
}

} // namespace mc::grade
