// The handouts (docs/labs/0N_*.md) against the grader's manifests (autograder/labs/0N_*/lab.json):
// every figure a handout's "How it is graded" section states about its tests must be the
// manifest's, so that the two cannot drift apart. The rules, for whoever edits a handout:
// - The grading table is the one whose header starts "| test | points |": one row per test of
//   lab.json, in lab.json's order, the id in backticks in the first cell and its points in the
//   second. A test that is not visible says so in its first cell: "`efficiency` (hidden)".
// - Every number of a test's params (each element of a list; of a reference image its spp,
//   reference_spp and the numbers of its "key=value" args; a grid [8, 5] as 8×5) appears in its
//   row, or in the section's text before the table. 20000 may be written 20 000, 2e4 or 2·10⁴,
//   0.02 as 2 %.
// - A number in a row directly before "runs", "calls", "sets", "camera samples" or "-sample" is
//   one of that test's params (unless the test has none: its figures are then judge.cpp's). In
//   the text before the table, "called N times" is one of the lab's reps.
// - "Total: T points" is the sum of the points; when some tests are not visible it goes on
//   "V visible and H hidden".
// - "(S s, M GiB)" or "S s and M GiB" states lab.json's limits.
// - The handout shows the fast loop: ./mclab grade --lab N, --test with one of the lab's test
//   ids, --failures and --html FILE.
// In a student release (no solutions/) lab.json holds the visible tests only: a row marked
// hidden may be missing from it, and the visible total is checked against its points alone.

#include "mclab_catch.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

std::string readFile(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot read " + path.string());
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::string replaceAll(std::string s, const std::string& from, const std::string& to) {
    for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
        s.replace(at, from.size(), to);
    return s;
}

std::string fmt(double v) {
    std::ostringstream s;
    s.precision(10);
    s << v;
    return s.str();
}

/// The handouts' typography in ASCII: thin and no-break spaces as ' ', '−' as '-', '×' and '·' as
/// 'x', and a run of superscripts as '^' and its characters ("10⁻⁶" is "10^-6").
std::string plainText(std::string s) {
    for (const char* space : {"\xE2\x80\x89", "\xE2\x80\xAF", "\xC2\xA0"})
        s = replaceAll(s, space, " ");
    s = replaceAll(s, "\xE2\x88\x92", "-");
    s = replaceAll(s, "\xC3\x97", "x");
    s = replaceAll(s, "\xC2\xB7", "x");
    // Each superscript becomes "^c"; then "^a^b" is joined to "^ab".
    const char* superscripts[][2] = {
        {"\xE2\x81\xBB", "-"}, {"\xE2\x81\xB0", "0"}, {"\xC2\xB9", "1"},     {"\xC2\xB2", "2"},
        {"\xC2\xB3", "3"},     {"\xE2\x81\xB4", "4"}, {"\xE2\x81\xB5", "5"}, {"\xE2\x81\xB6", "6"},
        {"\xE2\x81\xB7", "7"}, {"\xE2\x81\xB8", "8"}, {"\xE2\x81\xB9", "9"}};
    for (const auto& sup : superscripts)
        s = replaceAll(s, sup[0], std::string("^") + sup[1]);
    static const std::regex joined(R"(\^([-0-9]+)\^)");
    for (std::string before; before != s;) {
        before = s;
        s = std::regex_replace(s, joined, "^$1");
    }
    return s;
}

struct Number {
    double value;
    std::size_t end; ///< just past its text
};

/// The numbers of plain text: "20 000", "1.5", "1e-9", "2^-53", "10^-6", "1.3 x 10^-6"; "-1.3"
/// also as 1.3 and "2 %" also as 0.02. Digits glued to a letter ("lab5", "n0016") are no number.
std::vector<Number> numbersIn(const std::string& s) {
    static const std::regex number(
        R"((^|[^\w.])(-?)(\d{1,3}(?: \d{3})+(?![\d.])|\d+)(\.\d+)?)"
        R"((?:[eE]([-+]?\d+)|\^([-+]?\d+(?:\.\d+)?))?(?: ?x ?10\^([-+]?\d+))?( ?%)?)");
    std::vector<Number> found;
    for (auto m = std::sregex_iterator(s.begin(), s.end(), number); m != std::sregex_iterator();
         ++m) {
        double v = std::stod(replaceAll((*m)[3].str(), " ", "") + (*m)[4].str());
        if ((*m)[5].matched) v *= std::pow(10.0, std::stod((*m)[5]));
        if ((*m)[6].matched) v = std::pow(v, std::stod((*m)[6]));
        if ((*m)[7].matched) v *= std::pow(10.0, std::stod((*m)[7]));
        const std::size_t end = std::size_t(m->position() + m->length());
        found.push_back({v, end - (*m)[8].length()});
        if ((*m)[2].length()) found.push_back({-v, found.back().end});
        if ((*m)[8].matched) found.push_back({v / 100.0, end});
    }
    return found;
}

bool sameNumber(double a, double b) {
    return std::fabs(a - b) <= 1e-9 * std::max(std::fabs(a), std::fabs(b));
}

/// Some of `values` are v, and none is another number.
bool allAre(const std::vector<double>& values, double v) {
    return !values.empty() &&
           std::all_of(values.begin(), values.end(), [v](double w) { return sameNumber(v, w); });
}

bool contains(const std::vector<double>& values, double v) {
    return std::any_of(values.begin(), values.end(), [v](double w) { return sameNumber(v, w); });
}

std::vector<double> valuesIn(const std::string& s) {
    std::vector<double> out;
    for (const Number& n : numbersIn(s))
        out.push_back(n.value);
    return out;
}

/// The numbers of `s` directly followed (after spaces, or a '-') by the regex `words`.
std::vector<double> numbersBefore(const std::string& s, const std::string& words) {
    const std::regex after("^ *(" + words + R"()(?!\w))");
    std::vector<double> out;
    for (const Number& n : numbersIn(s))
        if (std::regex_search(s.begin() + long(n.end), s.end(), after)) out.push_back(n.value);
    return out;
}

/// Every number a test's params state, and its grids ("8x5"). Strings (case and image names) are
/// no figures, but the numbers of a reference image's "key=value" args are.
void paramFigures(const nlohmann::json& j, const std::string& key, std::vector<double>& numbers,
                  std::vector<std::string>& grids) {
    if (j.is_number()) {
        numbers.push_back(j.get<double>());
    } else if (j.is_array() && key == "grids") {
        for (const auto& g : j)
            grids.push_back(fmt(g.at(0).get<double>()) + "x" + fmt(g.at(1).get<double>()));
    } else if (j.is_array()) {
        for (const auto& e : j)
            paramFigures(e, key, numbers, grids);
    } else if (j.is_object()) {
        for (auto it = j.begin(); it != j.end(); ++it)
            paramFigures(it.value(), it.key(), numbers, grids);
    } else if (j.is_string() && key == "args") {
        static const std::regex keyValue(R"(^\w+=([0-9.eE+-]+)$)");
        std::smatch m;
        const std::string arg = j.get<std::string>();
        if (std::regex_match(arg, m, keyValue)) numbers.push_back(std::stod(m[1]));
    }
}

std::string visibilityWord(const std::string& visibility) {
    if (visibility == "hidden") return "hidden";
    if (visibility == "after_due_date") return "after the due date";
    if (visibility == "after_published") return "after grades are published";
    return "";
}

struct Row {
    std::string testCell, pointsCell, text; // all plain
    std::string id;
};

/// The section from "## How it is graded" to the next "## " heading.
std::string gradingSection(const std::string& markdown) {
    const auto start = markdown.find("\n## How it is graded");
    if (start == std::string::npos) return "";
    const auto end = markdown.find("\n## ", start + 4);
    return markdown.substr(start + 1, end == std::string::npos ? std::string::npos : end - start);
}

} // namespace

/// Every disagreement between a handout and its lab.json, one line each; empty when they agree.
/// `released`: lab.json is a student release's (visible tests only).
std::vector<std::string> handoutProblems(const std::string& markdown, const nlohmann::json& lab,
                                         bool released) {
    std::vector<std::string> problems;
    const std::string section = plainText(gradingSection(markdown));
    if (section.empty()) return {"no section \"## How it is graded\""};

    // The table, and the text before it.
    std::vector<Row> rows;
    std::string before;
    std::istringstream lines(section);
    bool inTable = false, tableSeen = false;
    for (std::string line; std::getline(lines, line);) {
        if (!tableSeen && line.rfind("| test | points |", 0) == 0) {
            inTable = tableSeen = true;
        } else if (!tableSeen) {
            before += line + "\n";
        } else if (inTable && line.rfind("|", 0) != 0) {
            inTable = false;
        } else if (inTable && line.rfind("|---", 0) != 0) {
            // Cells split at '|' but not at "\|" (a |det J| inside a cell).
            std::vector<std::string> cells;
            const std::string escaped = replaceAll(line, "\\|", "\x01");
            std::istringstream in(escaped.substr(1));
            for (std::string cell; std::getline(in, cell, '|');)
                cells.push_back(cell);
            Row row;
            row.testCell = cells.empty() ? "" : cells[0];
            row.pointsCell = cells.size() > 1 ? cells[1] : "";
            row.text = line;
            static const std::regex id("`([^`]+)`");
            std::smatch m;
            if (std::regex_search(row.testCell, m, id)) row.id = m[1];
            rows.push_back(row);
        }
    }
    if (!tableSeen) return {"no grading table (a table whose header starts \"| test | points |\")"};
    const std::vector<double> beforeNumbers = valuesIn(before);

    // Each test against its row, in lab.json's order.
    double total = 0.0, visibleTotal = 0.0;
    std::vector<double> labReps;
    std::size_t r = 0;
    for (const auto& t : lab.at("tests")) {
        const std::string id = t.at("id").get<std::string>();
        const double points = t.at("points").get<double>();
        const std::string word = visibilityWord(t.value("visibility", std::string("visible")));
        total += points;
        if (word.empty()) visibleTotal += points;
        std::vector<double> numbers;
        std::vector<std::string> grids;
        if (t.contains("params")) paramFigures(t["params"], "", numbers, grids);
        if (t.contains("params") && t["params"].contains("reps"))
            paramFigures(t["params"]["reps"], "reps", labReps, grids);

        // A release's lab.json lacks the hidden tests: pass over their rows.
        while (released && r < rows.size() && rows[r].id != id &&
               rows[r].testCell.find("hidden") != std::string::npos)
            ++r;
        if (r >= rows.size() || rows[r].id != id) {
            problems.push_back("the table has no row for the test `" + id + "` at position " +
                               std::to_string(r + 1) + " (lab.json's order)" +
                               (r < rows.size() ? "; found `" + rows[r].id + "`" : ""));
            continue;
        }
        const Row& row = rows[r++];
        const std::vector<double> pointsCell = valuesIn(row.pointsCell);
        if (pointsCell.empty() || !sameNumber(pointsCell[0], points))
            problems.push_back("`" + id + "`: the table gives" + row.pointsCell +
                               "points, lab.json " + fmt(points));
        if (word.empty() && row.testCell.find("hidden") != std::string::npos)
            problems.push_back("`" + id +
                               "` is visible in lab.json, but the table calls it hidden");
        if (!word.empty() && row.testCell.find(word) == std::string::npos)
            problems.push_back("`" + id +
                               "` is not visible in lab.json: its table cell must say \"" + word +
                               "\"");

        const std::vector<double> rowNumbers = valuesIn(row.text);
        for (double v : numbers)
            if (!contains(rowNumbers, v) && !contains(beforeNumbers, v))
                problems.push_back("`" + id + "`: lab.json's " + fmt(v) +
                                   " is not stated in its row (nor before the table)");
        const std::string squeezed = replaceAll(row.text, " ", "");
        for (const std::string& g : grids)
            if (squeezed.find(g) == std::string::npos)
                problems.push_back("`" + id + "`: lab.json's grid " + g + " is not in its row");
        if (!numbers.empty())
            for (double v : numbersBefore(row.text, "runs|calls|sets|camera samples|-sample"))
                if (!contains(numbers, v))
                    problems.push_back("`" + id + "`: its row states " + fmt(v) +
                                       " runs, calls, sets or samples; lab.json's params have no " +
                                       fmt(v));
    }
    for (; r < rows.size(); ++r)
        if (!(released && rows[r].testCell.find("hidden") != std::string::npos))
            problems.push_back("the table's row `" + rows[r].id + "` is no test of lab.json");

    // One paragraph a line from here on: a figure may be split over two lines of the file.
    const std::string flat = std::regex_replace(section, std::regex(R"(\s+)"), " ");
    const std::string flatBefore = std::regex_replace(before, std::regex(R"(\s+)"), " ");
    static const std::regex called(R"(called (\d{1,3}(?: \d{3})+|\d+) times)");
    for (auto it = std::sregex_iterator(flatBefore.begin(), flatBefore.end(), called);
         it != std::sregex_iterator(); ++it) {
        const double v = std::stod(replaceAll((*it)[1], " ", ""));
        if (!contains(labReps, v))
            problems.push_back("the text says a case is called " + fmt(v) +
                               " times; no test of lab.json has " + fmt(v) + " reps");
    }

    // The total.
    std::smatch m;
    static const std::regex totalLine(R"(Total: (.*?)\.(?: |$))");
    if (!std::regex_search(flat, m, totalLine)) {
        problems.push_back("no \"Total: N points.\" line");
    } else {
        const std::string line = m[1];
        const std::vector<double> stated = numbersBefore(line, "points");
        const std::vector<double> visible = numbersBefore(line, "visible");
        const std::vector<double> hidden = numbersBefore(line, "hidden");
        // A release's lab.json knows its visible tests only: it checks what it can.
        const bool someHidden = released ? !hidden.empty() : visibleTotal != total;
        if (stated.empty())
            problems.push_back("the total line has no \"T points\": Total: " + line);
        else if ((!released || !someHidden) && !allAre(stated, total))
            problems.push_back("the handout's total is " + fmt(stated[0]) + " points, lab.json's " +
                               fmt(total));
        if (someHidden && !allAre(visible, visibleTotal))
            problems.push_back("the total line must say \"" + fmt(visibleTotal) +
                               " visible\" (the visible tests' points): Total: " + line);
        if (someHidden && !released && !allAre(hidden, total - visibleTotal))
            problems.push_back("the total line must say \"" + fmt(total - visibleTotal) +
                               " hidden\": Total: " + line);
        if (!someHidden && (!visible.empty() || !hidden.empty()))
            problems.push_back(
                "every test is visible, yet the total line counts hidden ones: Total: " + line);
    }

    // The limits.
    if (lab.contains("limits")) {
        const double seconds = lab["limits"].value("seconds", 0.0),
                     gib = lab["limits"].value("memory_mib", 0.0) / 1024.0;
        static const std::regex limits(R"((\d+) s(?:,| and) (\d+(?:\.\d+)?) GiB)");
        if (!std::regex_search(flat, m, limits))
            problems.push_back("the grading section does not state the limits (\"" + fmt(seconds) +
                               " s, " + fmt(gib) + " GiB\")");
        else if (!sameNumber(std::stod(m[1]), seconds) || !sameNumber(std::stod(m[2]), gib))
            problems.push_back("the handout's limits are " + m[1].str() + " s and " + m[2].str() +
                               " GiB, lab.json's " + fmt(seconds) + " s and " + fmt(gib) + " GiB");
    }

    // The fast loop, anywhere in the handout.
    const std::string n = std::to_string(std::atoi(lab.value("lab", std::string("0")).c_str()));
    for (const std::string& needle :
         {"./mclab grade --lab " + n, std::string("--failures"), std::string("--html ")})
        if (markdown.find(needle) == std::string::npos)
            problems.push_back("the handout does not show `" + needle + "`");
    bool testShown = false;
    for (const auto& t : lab.at("tests"))
        testShown = testShown ||
                    markdown.find("--test " + t.at("id").get<std::string>()) != std::string::npos;
    if (!testShown)
        problems.push_back("the handout does not show `--test ID` with one of its tests");
    return problems;
}

namespace {

std::string joined(const std::vector<std::string>& lines) {
    std::string s;
    for (const std::string& l : lines)
        s += "  " + l + "\n";
    return s;
}

// A small lab and a handout that agrees with it, for the checker's own tests.
const char* kLab = R"({"lab": "01_demo", "limits": {"seconds": 20, "memory_mib": 1024},
  "tests": [
    {"id": "unbiased", "points": 3, "params": {"n": [1, 1000], "reps": [20000, 2000]}},
    {"id": "standard_error", "points": 2, "params": {"n": 100, "reps": 16000}},
    {"id": "cells", "points": 2, "params": {"grids": [[4, 4], [8, 5]], "tolerance": 0.02}},
    {"id": "images", "points": 1, "params": {"reference_images": [{"name": "lab4_quad",
      "args": ["render", "scene=lab4_quad", "width=64"], "spp": 16, "reference_spp": 256}]}},
    {"id": "stress", "points": 1, "params": {}},
    {"id": "efficiency", "points": 1, "visibility": "hidden", "params": {"min_ratio": 0.5}}]})";

const char* kHandout = R"(# Lab 1

Fix one test: `./mclab grade --lab 1 --test unbiased`, `--failures`, `--html report.html`.

## How it is graded

Each test runs in its own process (20 s, 1 GiB); each case is called 20 000 times.

| test | points | what is measured | passes when |
|---|---|---|---|
| `unbiased` | 3 | n = 1 (20 000 runs) and n = 1000 (2000 runs) | t-test |
| `standard_error` | 2 | 16 000 runs of `integrateWithError(100)` | within 0.5 % |
| `cells` | 2 | grids 4×4, 8 × 5 | within 2 % |
| `images` | 1 | `lab4_quad`, 64 pixels wide, 16 camera samples, against a 256-sample reference | matches |
| `stress` | 1 | 64 calls at odd angles | finite |
| `efficiency` (hidden) | 1 | time | at least 0.5 × the reference's |

Total: 10 points, 9 visible and 1 hidden.

## Common mistakes
)";

struct Lab {
    fs::path handout, manifest;
};

std::vector<Lab> labs() {
    std::vector<Lab> out;
    const fs::path root = MCLAB_SOURCE_DIR;
    for (const auto& entry : fs::directory_iterator(root / "autograder" / "labs"))
        if (fs::exists(entry.path() / "lab.json"))
            out.push_back({root / "docs" / "labs" / (entry.path().filename().string() + ".md"),
                           entry.path() / "lab.json"});
    std::sort(out.begin(), out.end(),
              [](const Lab& a, const Lab& b) { return a.manifest < b.manifest; });
    return out;
}

} // namespace

TEST_CASE("handouts: numbers as the handouts write them", "[handouts]") {
    auto values = [](const std::string& text) { return valuesIn(plainText(text)); };
    CHECK(values("20 000 runs") == std::vector<double>{20000});
    CHECK(values("706 858 points") == std::vector<double>{706858});
    CHECK(values("n = 1, 2, 10 (20 000 runs each)") == std::vector<double>{1, 2, 10, 20000});
    CHECK(values("lab5_small, n0016, x2") == std::vector<double>{});
    CHECK(contains(values("slope \xE2\x88\x92"
                          "1.3"),
                   -1.3));
    const std::vector<double> sup = values("10\xE2\x81\xB4 and 10\xE2\x81\xBB\xE2\x81\xB6");
    REQUIRE(sup.size() == 2);
    CHECK(sameNumber(sup[0], 1e4));
    CHECK(sameNumber(sup[1], 1e-6));
    CHECK(contains(values("1 \xE2\x88\x92 2\xE2\x81\xBB\xE2\x81\xB5\xC2\xB3"), std::pow(2.0, -53)));
    CHECK(contains(values("\xCE\xB1 = 1.3 \xC3\x97 10\xE2\x81\xBB\xE2\x81\xB6"), 1.3e-6));
    const std::vector<double> sci = values("within 1e-9, 5 %");
    CHECK(contains(sci, 1e-9));
    CHECK(contains(sci, 0.05));
    CHECK(numbersBefore("16 000 runs, 2048-sample, 4 light samples", "runs|-sample") ==
          std::vector<double>{16000, 2048});
}

TEST_CASE("handouts: the checker accepts a handout that agrees with its lab.json", "[handouts]") {
    const std::vector<std::string> problems =
        handoutProblems(kHandout, nlohmann::json::parse(kLab), false);
    INFO(joined(problems));
    CHECK(problems.empty());
}

TEST_CASE("handouts: the checker catches each kind of drift", "[handouts]") {
    const nlohmann::json lab = nlohmann::json::parse(kLab);
    auto problemsWith = [&](const std::string& from, const std::string& to) {
        const std::string changed = replaceAll(kHandout, from, to);
        REQUIRE(changed != kHandout);
        return handoutProblems(changed, lab, false);
    };
    auto says = [](const std::vector<std::string>& problems, const std::string& what) {
        INFO(joined(problems));
        return std::any_of(problems.begin(), problems.end(),
                           [&](const std::string& p) { return p.find(what) != std::string::npos; });
    };
    // Lab 1's drift: 4000 runs where lab.json has 16000.
    CHECK(says(problemsWith("16 000 runs", "4000 runs"), "16000 is not stated"));
    CHECK(says(problemsWith("16 000 runs", "4000 runs"), "states 4000 runs"));
    CHECK(says(problemsWith("a 256-sample", "a 512-sample"), "states 512"));
    CHECK(says(problemsWith("64 pixels", "32 pixels"), "64 is not stated"));
    CHECK(says(problemsWith("called 20 000 times", "called 10 000 times"), "called 10000 times"));
    CHECK(says(problemsWith("| `standard_error` | 2 |", "| `standard_error` | 3 |"),
               "the table gives 3 points"));
    // Lab 1's drift: a hidden test shown as visible, and a total that counts it as visible.
    CHECK(says(problemsWith("`efficiency` (hidden)", "`efficiency`"), "must say \"hidden\""));
    CHECK(says(problemsWith("`unbiased` | 3 |", "`unbiased` (hidden) | 3 |"), "calls it hidden"));
    CHECK(says(problemsWith("9 visible", "10 visible"), "\"9 visible\""));
    CHECK(says(problemsWith("1 hidden.", "2 hidden."), "\"1 hidden\""));
    CHECK(says(problemsWith("Total: 10 points, 9 visible and 1 hidden.", "Total: 10 points."),
               "\"9 visible\""));
    CHECK(says(problemsWith("Total: 10", "Total: 11"), "total is 11 points"));
    CHECK(says(problemsWith("Total: 10", "In all: 10"), "no \"Total"));
    CHECK(says(problemsWith("within 2 %", "within 5 %"), "0.02 is not stated"));
    CHECK(says(problemsWith("8 × 5", "8 × 6"), "grid 8x5"));
    CHECK(says(problemsWith("(20 s, 1 GiB)", "(30 s, 1 GiB)"), "limits are 30 s"));
    CHECK(says(problemsWith("(20 s, 1 GiB)", "(in time)"), "does not state the limits"));
    CHECK(says(problemsWith("| `cells` | 2 | grids 4×4, 8 × 5 | within 2 % |\n", ""),
               "no row for the test `cells`"));
    CHECK(says(
        problemsWith("| `stress` | 1 |", "| `stress` | 1 |\n| `extra` | 1 | x | y |\n| `z` | 1 |"),
        "is no test of lab.json"));
    CHECK(says(problemsWith("`--failures`, ", ""), "`--failures`"));
    CHECK(says(problemsWith("`--html report.html`", ""), "`--html "));
    CHECK(says(problemsWith("--lab 1", "--lab 2"), "./mclab grade --lab 1"));
    CHECK(says(problemsWith("--test unbiased", "--test unbiassed"), "`--test ID`"));
    CHECK(says(problemsWith("## How it is graded", "## Grading"), "no section"));
    CHECK(says(problemsWith("| test | points |", "| the test | points |"), "no grading table"));
    // Rows out of lab.json's order.
    CHECK(says(
        problemsWith("| `unbiased` | 3 | n = 1 (20 000 runs) and n = 1000 (2000 runs) | t-test |\n"
                     "| `standard_error` | 2 | 16 000 runs of `integrateWithError(100)` | within "
                     "0.5 % |",
                     "| `standard_error` | 2 | 16 000 runs of `integrateWithError(100)` | within "
                     "0.5 % |\n| `unbiased` | 3 | n = 1 (20 000 runs) and n = 1000 (2000 runs) | "
                     "t-test |"),
        "no row for the test `unbiased` at position 1"));
}

TEST_CASE("handouts: a release's lab.json lacks the hidden tests, and the handout still agrees",
          "[handouts]") {
    nlohmann::json lab = nlohmann::json::parse(kLab);
    lab["tests"].erase(5);
    const std::vector<std::string> agree = handoutProblems(kHandout, lab, true);
    INFO(joined(agree));
    CHECK(agree.empty());
    // The visible total is still checked.
    const std::vector<std::string> drift =
        handoutProblems(replaceAll(kHandout, "9 visible", "10 visible"), lab, true);
    CHECK(!drift.empty());
}

TEST_CASE("handouts: every handout's grading section agrees with its lab.json", "[handouts]") {
    const std::vector<Lab> all = labs();
    REQUIRE(all.size() >= 6);
    // A student release has no solutions/ and its lab.json files hold the visible tests only.
    const bool released = !fs::exists(fs::path(MCLAB_SOURCE_DIR) / "solutions");
    for (const Lab& lab : all) {
        INFO(lab.handout.string() + " against " + lab.manifest.string());
        REQUIRE(fs::exists(lab.handout));
        const std::vector<std::string> problems = handoutProblems(
            readFile(lab.handout), nlohmann::json::parse(readFile(lab.manifest)), released);
        INFO(joined(problems));
        CHECK(problems.empty());
    }
}
