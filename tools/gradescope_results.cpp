// mclab-gradescope-results: make sure Gradescope always gets a whole results.json, and check one.
//
//   mclab-gradescope-results complete --root SRC --in PARTIAL --out FILE [--note TEXT]
//                                     [--lab LAB ...]
//       Write FILE: PARTIAL (mclab-grade's --json, possibly missing, cut short or not JSON) with
//       every test of the labs (default: all under SRC/autograder/labs) listed once; a test that
//       was not graded is failed with 0 points and the note, the total is recomputed, and the
//       note (why grading stopped) heads the top-level output. Visibility comes from lab.json, so
//       a hidden test stays hidden even when the grader never reached it.
//
//   mclab-gradescope-results check FILE [--suite SRC] [--full-marks LAB ...] [--score X]
//                                  [--output-contains TEXT]
//       Exit 0 when FILE is a valid Gradescope results.json (the keys and values Gradescope
//       accepts, a finite score equal to the sum of the tests' scores) and, with --suite, lists
//       every test of every lab under SRC exactly once with lab.json's visibility; --full-marks:
//       those labs' tests all passed with full marks and the score is exactly their points;
//       --score: the total is X. Exit 1 with the reasons when not.
//
// Run by autograder/gradescope/run_autograder (as root, on the grader's output) and by the
// Gradescope test (tests/gradescope). Exit 2: usage error or unreadable grading data.

#include "batch/batch.h"
#include "core/grading.h"
#include "core/lab_spec.h"
#include "mc/text_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using nlohmann::json;
using namespace mc::grade;

namespace {

[[noreturn]] void usage(const std::string& problem) {
    std::fprintf(stderr,
                 "mclab-gradescope-results: %s\n"
                 "usage: mclab-gradescope-results complete --root SRC --in PARTIAL --out FILE "
                 "[--note TEXT] [--lab LAB ...]\n"
                 "       mclab-gradescope-results check FILE [--suite SRC] [--full-marks LAB ...] "
                 "[--score X] [--output-contains TEXT]\n",
                 problem.c_str());
    std::exit(2);
}

struct Args {
    std::string command, file, root, in, out, note, suite, outputContains;
    std::vector<std::string> labs, fullMarks;
    bool scoreGiven = false;
    double score = 0.0;
};

Args parse(int argc, char** argv) {
    if (argc < 2) usage("no command");
    Args a;
    a.command = argv[1];
    if (a.command != "complete" && a.command != "check")
        usage("unknown command '" + a.command + "'");
    for (int i = 2; i < argc; ++i) {
        const std::string arg = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) usage(arg + " needs a value");
            return argv[++i];
        };
        auto list = [&](std::vector<std::string>& into) {
            while (i + 1 < argc && std::string(argv[i + 1]).rfind("--", 0) != 0)
                into.push_back(argv[++i]);
            if (into.empty()) usage(arg + " needs at least one lab");
        };
        if (arg == "--root")
            a.root = value();
        else if (arg == "--in")
            a.in = value();
        else if (arg == "--out")
            a.out = value();
        else if (arg == "--note")
            a.note = value();
        else if (arg == "--suite")
            a.suite = value();
        else if (arg == "--output-contains")
            a.outputContains = value();
        else if (arg == "--lab")
            list(a.labs);
        else if (arg == "--full-marks")
            list(a.fullMarks);
        else if (arg == "--score") {
            const std::string v = value();
            char* end = nullptr;
            a.score = std::strtod(v.c_str(), &end);
            if (v.empty() || *end != '\0') usage("--score needs a number, got '" + v + "'");
            a.scoreGiven = true;
        } else if (arg.rfind("--", 0) != 0 && a.file.empty())
            a.file = arg;
        else
            usage("unknown argument '" + arg + "'");
    }
    return a;
}

// A lab named by folder ("01_integrate") or number ("1", "01").
std::string resolveLab(const std::string& arg, const std::vector<std::string>& labs) {
    for (const std::string& l : labs) {
        if (l == arg) return l;
        char* end = nullptr;
        const long n = std::strtol(arg.c_str(), &end, 10);
        if (!arg.empty() && *end == '\0' && n == std::stol(l.substr(0, 2))) return l;
    }
    usage("no lab '" + arg + "' in the suite");
}

std::vector<LabSpec> loadLabs(const std::string& root, const std::vector<std::string>& wanted) {
    const std::vector<std::string> all = availableLabs(root);
    if (all.empty()) usage("no labs under " + root + "/autograder/labs");
    std::vector<std::string> names;
    for (const std::string& w : wanted)
        names.push_back(resolveLab(w, all));
    if (names.empty()) names = all;
    std::vector<LabSpec> labs;
    try {
        for (const std::string& name : names)
            labs.push_back(
                loadLabSpec((fs::path(root) / "autograder" / "labs" / name / "lab.json").string()));
    } catch (const std::exception& e) {
        usage(e.what());
    }
    return labs;
}

json readJsonOrNull(const std::string& path) {
    std::ifstream in(path);
    if (!in) return nullptr;
    try {
        return json::parse(in);
    } catch (const json::exception&) {
        return nullptr;
    }
}

std::string testName(const LabSpec& lab, const TestSpec& t) {
    return t.name.empty() ? lab.lab + "/" + t.id : t.name;
}

bool taggedWith(const json& test, const std::string& lab) {
    if (!test.contains("tags") || !test["tags"].is_array()) return false;
    for (const json& tag : test["tags"])
        if (tag.is_string() && tag.get<std::string>() == lab) return true;
    return false;
}

bool isFiniteNumber(const json& object, const char* key) {
    return object.contains(key) && object[key].is_number() &&
           std::isfinite(object[key].get<double>());
}

bool oneOf(const json& object, const char* key, const std::set<std::string>& allowed) {
    return !object.contains(key) ||
           (object[key].is_string() && allowed.count(object[key].get<std::string>()));
}

const std::set<std::string> kVisibilities = {"hidden", "after_due_date", "after_published",
                                             "visible"};
const std::set<std::string> kFormats = {"text", "html", "simple_format", "md", "ansi"};

// Gradescope's format, as far as a results.json must hold it to be accepted.
std::vector<std::string> formatProblems(const json& r) {
    std::vector<std::string> problems;
    if (!r.is_object()) return {"not a JSON object"};
    if (!isFiniteNumber(r, "score")) problems.push_back("no finite top-level \"score\"");
    if (!r.contains("tests") || !r["tests"].is_array()) {
        problems.push_back("no \"tests\" array");
        return problems;
    }
    if (r.contains("execution_time") && !isFiniteNumber(r, "execution_time"))
        problems.push_back("\"execution_time\" is not a number");
    if (r.contains("output") && !r["output"].is_string())
        problems.push_back("top-level \"output\" is not a string");
    if (!oneOf(r, "visibility", kVisibilities) || !oneOf(r, "stdout_visibility", kVisibilities))
        problems.push_back("a top-level visibility is not one of Gradescope's four");
    if (!oneOf(r, "output_format", kFormats)) problems.push_back("bad top-level output_format");
    double sum = 0.0;
    for (std::size_t i = 0; i < r["tests"].size(); ++i) {
        const json& t = r["tests"][i];
        const std::string where = "tests[" + std::to_string(i) + "]";
        if (!t.is_object()) {
            problems.push_back(where + " is not an object");
            continue;
        }
        if (!isFiniteNumber(t, "score") || !isFiniteNumber(t, "max_score"))
            problems.push_back(where + ": score and max_score must be finite numbers");
        else {
            sum += t["score"].get<double>();
            if (t["score"].get<double>() > t["max_score"].get<double>() + 1e-9)
                problems.push_back(where + ": score above max_score");
        }
        if (!t.contains("name") || !t["name"].is_string())
            problems.push_back(where + ": no \"name\" string");
        if (t.contains("output") && !t["output"].is_string())
            problems.push_back(where + ": \"output\" is not a string");
        if (!oneOf(t, "status", {"passed", "failed"}))
            problems.push_back(where + ": status is not passed or failed");
        if (!oneOf(t, "visibility", kVisibilities))
            problems.push_back(where + ": visibility is not one of Gradescope's four");
        if (!oneOf(t, "output_format", kFormats)) problems.push_back(where + ": bad output_format");
    }
    if (isFiniteNumber(r, "score") && std::fabs(r["score"].get<double>() - sum) > 1e-6)
        problems.push_back("score " + std::to_string(r["score"].get<double>()) +
                           " is not the sum of the tests' scores " + std::to_string(sum));
    return problems;
}

int complete(const Args& a) {
    if (a.root.empty() || a.out.empty()) usage("complete needs --root SRC and --out FILE");
    const std::vector<LabSpec> labs = loadLabs(a.root, a.labs);
    json partial = a.in.empty() ? json(nullptr) : readJsonOrNull(a.in);
    std::string note = a.note;
    // A file that is JSON but not Gradescope's shape is not trusted at all.
    if (!partial.is_null() && !formatProblems(partial).empty()) {
        partial = nullptr;
        if (note.empty()) note = "the grader's results file was malformed";
    }
    if (partial.is_null() && note.empty()) note = "the grader wrote no results";
    const json results = completeResults(partial, labs, note, 0);
    std::string error;
    if (!mc::writeTextFileAtomically(
            a.out, results.dump(2, ' ', false, json::error_handler_t::replace) + "\n", &error)) {
        std::fprintf(stderr, "mclab-gradescope-results: %s\n", error.c_str());
        return 2;
    }
    return 0;
}

int check(const Args& a) {
    if (a.file.empty()) usage("check needs the results file");
    const json r = readJsonOrNull(a.file);
    if (r.is_null()) {
        std::printf("%s: missing or not valid JSON\n", a.file.c_str());
        return 1;
    }
    std::vector<std::string> problems = formatProblems(r);
    if (problems.empty() && !a.suite.empty()) {
        for (const LabSpec& lab : loadLabs(a.suite, {})) {
            const bool full =
                std::find(a.fullMarks.begin(), a.fullMarks.end(), lab.lab) != a.fullMarks.end() ||
                std::find(a.fullMarks.begin(), a.fullMarks.end(), std::to_string(lab.number)) !=
                    a.fullMarks.end();
            for (const TestSpec& t : lab.tests) {
                const std::string name = testName(lab, t);
                int count = 0;
                for (const json& rt : r["tests"]) {
                    if (!taggedWith(rt, lab.lab) || rt["name"] != name) continue;
                    ++count;
                    const std::string vis = rt.value("visibility", "visible");
                    if (vis != visibilityName(t.visibility))
                        problems.push_back(lab.lab + "/" + t.id + ": visibility " + vis +
                                           ", lab.json says " + visibilityName(t.visibility));
                    if (full && (rt.value("status", "") != "passed" ||
                                 rt["score"].get<double>() != t.points))
                        problems.push_back(lab.lab + "/" + t.id +
                                           ": not full marks: " + rt.value("output", ""));
                }
                if (count != 1)
                    problems.push_back(lab.lab + "/" + t.id + ": listed " + std::to_string(count) +
                                       " times, not once");
            }
        }
    }
    if (problems.empty() && !a.fullMarks.empty()) {
        if (a.suite.empty()) usage("--full-marks needs --suite SRC");
        double expected = 0.0;
        for (const LabSpec& lab : loadLabs(a.suite, a.fullMarks))
            for (const TestSpec& t : lab.tests)
                expected += t.points;
        if (std::fabs(r["score"].get<double>() - expected) > 1e-9)
            problems.push_back("score " + std::to_string(r["score"].get<double>()) +
                               ", expected the full marks " + std::to_string(expected));
    }
    if (problems.empty() && a.scoreGiven && std::fabs(r["score"].get<double>() - a.score) > 1e-9)
        problems.push_back("score " + std::to_string(r["score"].get<double>()) + ", expected " +
                           std::to_string(a.score));
    if (problems.empty() && !a.outputContains.empty() &&
        r.value("output", "").find(a.outputContains) == std::string::npos)
        problems.push_back("the top-level output does not contain '" + a.outputContains + "'");
    for (const std::string& p : problems)
        std::printf("%s: %s\n", a.file.c_str(), p.c_str());
    if (!problems.empty()) return 1;
    std::printf("%s: valid, score %g, %zu tests\n", a.file.c_str(), r["score"].get<double>(),
                r["tests"].size());
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    const Args a = parse(argc, argv);
    return a.command == "complete" ? complete(a) : check(a);
}
