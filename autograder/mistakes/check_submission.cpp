// check_submission: grade one catalogue folder with mclab-grade and compare the result with the
// folder's expect.json. Exit status 0 when it matches, 1 (with the reasons) when it does not, 2
// for a usage error or a broken catalogue folder.
//
//   check_submission --grader PATH --root SRC --case DIR [--seed S] [--run-as USER]
//   check_submission --root SRC --case DIR --write-submission OUT
//
// --run-as USER grades as Gradescope does (the grader as root, student code as USER).
// --write-submission OUT writes the entry's patched files into the folder OUT, prints their paths
// and grades nothing (the build compiles a catalogued mistake into a lab program so).
//
// A mistake is a patch of the file it breaks, written in its expect.json:
//   "base": "solutions/05_sphere_light/sphere_light.cpp",
//   "replace": [{"old": "return mc::kInv2Pi / (1.0 - cosThetaMax);",
//                "new": "return 1.0 / (1.0 - cosThetaMax);"}]
// "base" is relative to SRC: the lab's reference solution, or for labs 1-2 the student-style
// file beside the lab's entries (autograder/mistakes/01_integrate/integrate.cpp). The pairs apply
// in order, each to the text the pairs before it left; each "old" must occur there exactly once,
// else the entry fails (exit 2) naming the entry, the pair and the fix, so a change to the base
// that a mistake's lines no longer match is seen at once. The patched file, under the base's
// name, is written into a fresh temporary folder, graded, and removed; the entry's folder holds
// only expect.json. A correct alternative or a hostile submission is a patch of its base too.
// A submission of several files (labs 1 and 2 graded together) lists a patch a file instead:
//   "files": [{"base": "autograder/mistakes/01_integrate/integrate.cpp",
//              "replace": [{"old": "sum += mc::lectureIntegrand(x);", "new": "..."}]},
//             {"base": "autograder/mistakes/02_stratify/stratify.cpp"}]
// each file is its base patched by its own "replace" (as above), or without "replace" its base as
// it is; no two of them may share a name, and "files" goes with no top-level "base" or "replace".
// A hostile submission may patch another's whole file (forges-channel-before-main patches
// forges-channel's). Whole files stay only for what is not a patch of a base (the forgeries, a
// hostile file written from scratch), in an entry whose "whole_file" says why; an entry with
// neither a patch, nor "submission", nor "whole_file" is refused (exit 2).
//
// expect.json:
//   "description"  what the submission does (for people)
//   "fails"        test ids that must fail with score 0; [] means every test must pass. An id
//                  names that test in every graded lab that has one; "04_area_light/images"
//                  names one lab's
//   "diagnosis"    a substring every failing test's output must contain ("" for none)
//   "passes"       optional: test ids that must pass with full marks (default: all but "fails"
//                  when "fails" is empty, else none)
//   "labs"         optional: the labs to grade ("1", "2"); default the lab named by DIR's parent
//                  folder (autograder/mistakes/01_integrate/<id> grades lab 1)
//   "time_limit"   optional: seconds per probe run, passed as mclab-grade --time-limit
//   "compile_time_limit" optional: seconds per compile, passed as --compile-time-limit
//   "run_output"   optional: a substring of results.json's top-level output (e.g. a build log)
//   "output_contains" optional: a substring of some test's output
//   "max_output_bytes" optional: no test's output may be longer
//   "max_log_lines" optional: the grader's terminal report (its default view, every test of the
//                  graded labs) may have at most this many lines
//   "log_once"     optional: a substring that the grader's terminal report holds exactly once
//                  (a compiler error is printed once, however many tests it costs)
//   "submission"   optional: grade this folder (relative to SRC) instead of DIR, e.g. "labs" for
//                  the untouched skeleton
//   "base", "replace" the patch that is the submission (above)
//   "files"        the patches that are a submission of several files (above)
//   "whole_file"   for people: why the entry is a whole file rather than a patch
//   "sandbox"      optional: true for a hostile submission that only the sandbox contains; it is
//                  graded without --trust-submission, and skipped (exit 77) on a machine where
//                  mclab-grade --sandbox-status says no sandbox with a cgroup can be made
//   "after_seconds" optional: wait this long after grading, then require results.json unchanged
//                  (nothing the submission left behind may rewrite it)
//   "output_lacks" optional: a substring that no part of results.json may contain
//   "no_file"      optional: paths that must not exist after grading (and after_seconds), e.g.
//                  what a submission tried to write outside its sandbox
// Every entry: no probe process may be left running once mclab-grade has exited, and no
// "Looks like" names a function (lab.json's "examines") every test of which passed.
// Whatever expect.json says, results.json must be valid and complete: every test of every
// graded lab present once, a finite score no larger than max_score, 0 for a failed test, and a
// total that is the sum.

#include "patched_submission.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <spawn.h>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

extern char** environ;

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

[[noreturn]] void die(const std::string& problem) {
    std::fprintf(stderr, "check_submission: %s\n", problem.c_str());
    std::exit(2);
}

json readJson(const fs::path& path) {
    std::ifstream in(path);
    if (!in) die(path.string() + ": cannot open");
    try {
        return json::parse(in);
    } catch (const json::exception& e) {
        die(path.string() + ": not valid JSON: " + e.what());
    }
}

// The lab folder ("01_integrate") for "1" or "01_integrate".
std::string labFolder(const fs::path& root, const std::string& lab) {
    for (const auto& e : fs::directory_iterator(root / "autograder" / "labs")) {
        const std::string name = e.path().filename().string();
        if (!e.is_directory() || name.size() < 3) continue;
        if (name == lab || std::atoi(name.substr(0, 2).c_str()) == std::atoi(lab.c_str()))
            return name;
    }
    die("no lab '" + lab + "' under " + (root / "autograder" / "labs").string());
}

// Runs argv with stdout and stderr into logPath; returns the exit status (-1 for a signal).
// The probe processes still running from the build folder `work`.
std::vector<std::string> probesLeft(const std::string& work) {
    std::vector<std::string> left;
    for (const auto& e : fs::directory_iterator("/proc")) {
        const std::string pid = e.path().filename().string();
        if (pid.empty() || !std::isdigit(static_cast<unsigned char>(pid[0]))) continue;
        std::ifstream in(e.path() / "cmdline", std::ios::binary);
        std::string argv0;
        std::getline(in, argv0, '\0');
        if (argv0.rfind(work + "/", 0) == 0) left.push_back(pid + " " + argv0);
    }
    return left;
}

int runLogged(const std::vector<std::string>& argv, const std::string& logPath) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, logPath.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    std::vector<char*> args;
    for (const std::string& a : argv)
        args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    pid_t pid = 0;
    int rc = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) die("cannot start " + argv[0] + ": " + std::strerror(rc));
    int status = 0;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) die("waitpid failed: " + std::string(std::strerror(errno)));
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string readText(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

std::vector<std::string> strings(const json& expect, const char* key) {
    if (!expect.contains(key)) return {};
    if (!expect[key].is_array())
        die(std::string("expect.json: \"") + key + "\" must be an array of strings");
    return expect[key].get<std::vector<std::string>>();
}

// A test's output without the lines of names the grader withheld ("no diagnosis: \"...\" fits
// here, but ..."): what it shows a student as found.
std::string givenText(const std::string& output) {
    std::string kept, line;
    std::istringstream in(output);
    while (std::getline(in, line))
        if (line.find("no diagnosis: ") == std::string::npos) kept += line + "\n";
    return kept;
}

bool identifierChar(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
}

// Whether `text` holds `name` as a whole identifier ("integrate" is not in "integrateStratified").
bool namesIdentifier(const std::string& text, const std::string& name) {
    for (std::size_t at = text.find(name); at != std::string::npos; at = text.find(name, at + 1))
        if ((at == 0 || !identifierChar(text[at - 1])) &&
            (at + name.size() == text.size() || !identifierChar(text[at + name.size()])))
            return true;
    return false;
}

struct TestInfo {
    std::string lab, id;
};

} // namespace

int main(int argc, char** argv) {
    std::string grader, caseDir, seed = "1", runAs, writeTo;
    fs::path root;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        if (i + 1 >= argc)
            die("usage: check_submission --grader PATH --root SRC --case DIR [--seed S]");
        if (a == "--grader")
            grader = argv[++i];
        else if (a == "--root")
            root = argv[++i];
        else if (a == "--case")
            caseDir = argv[++i];
        else if (a == "--seed")
            seed = argv[++i];
        else if (a == "--run-as")
            runAs = argv[++i];
        else if (a == "--write-submission")
            writeTo = argv[++i];
        else
            die("unknown option '" + a + "'");
    }
    if ((grader.empty() && writeTo.empty()) || root.empty() || caseDir.empty())
        die("usage: check_submission --grader PATH --root SRC --case DIR [--seed S]");
    const json expect = readJson(fs::path(caseDir) / "expect.json");
    const bool patch = catalogue::isPatch(expect);
    if (!patch && !expect.contains("submission") && !expect.contains("whole_file"))
        die(catalogue::entryName(caseDir) +
            "/expect.json: a submission is a patch of a base (\"base\" and \"replace\", or "
            "\"files\"); whole files need \"whole_file\": why they are not one");
    if (!writeTo.empty()) {
        if (!patch)
            die(caseDir + "/expect.json: no \"base\" and \"replace\", nor \"files\": nothing to "
                          "write");
        try {
            for (const fs::path& written :
                 catalogue::writeInto(catalogue::patchedSubmission(expect, root, caseDir), writeTo))
                std::printf("%s\n", written.c_str());
        } catch (const catalogue::PatchError& e) {
            die(e.what());
        }
        return 0;
    }
    if (!expect.contains("fails") || !expect["fails"].is_array())
        die(caseDir + "/expect.json: needs \"fails\": [test ids] ([] when every test must pass)");

    // Which labs to grade, and the test ids and names each defines.
    std::vector<std::string> labs = strings(expect, "labs");
    if (labs.empty())
        labs.push_back(fs::path(caseDir).lexically_normal().parent_path().filename().string());
    std::map<std::string, TestInfo> byName; // results.json names tests by their lab.json name
    std::map<std::string, std::string> nameOf;
    std::map<std::string, std::vector<std::string>> examinedBy; // "<lab>/<function>": its tests
    if (patch && expect.contains("submission"))
        die(caseDir + "/expect.json: \"submission\" and a patch (\"base\", \"replace\", \"files\") "
                      "name two submissions: keep one");
    // A patch that does not apply stops the entry here, before anything is graded.
    std::optional<std::vector<catalogue::PatchedFile>> patched;
    if (patch) {
        try {
            patched = catalogue::patchedSubmission(expect, root, caseDir);
        } catch (const catalogue::PatchError& e) {
            die(e.what());
        }
    }
    std::string submission =
        expect.contains("submission")
            ? (fs::path(root) / expect["submission"].get<std::string>()).string()
            : caseDir;
    std::vector<std::string> gradeArgs{grader, "--seed", seed, "--no-color"};
    // Every test of the graded labs runs, so that each diagnosis can be checked against the
    // outcomes of the other tests (below: no blame for a function whose own tests all passed).
    for (std::string& lab : labs) {
        lab = labFolder(root, lab);
        gradeArgs.push_back("--lab");
        gradeArgs.push_back(lab);
        const json spec = readJson(root / "autograder" / "labs" / lab / "lab.json");
        for (const json& t : spec.at("tests")) {
            const std::string id = t.at("id"), name = t.at("name");
            byName[name] = {lab, id};
            nameOf[lab + "/" + id] = name;
            for (const std::string& f : t.value("examines", std::vector<std::string>{}))
                examinedBy[lab + "/" + f].push_back(lab + "/" + id);
        }
    }
    if (!runAs.empty()) {
        gradeArgs.push_back("--run-as");
        gradeArgs.push_back(runAs);
    }
    const bool sandboxed = expect.value("sandbox", false);
    if (sandboxed) {
        if (runLogged({grader, "--sandbox-status"}, "/dev/null") != 0) {
            std::printf("skipped: this machine cannot make a sandbox (mclab-grade "
                        "--sandbox-status), and this submission is contained by nothing else\n");
            return 77;
        }
    } else {
        // The catalogue's own files: graded even as root where no sandbox can be made.
        gradeArgs.push_back("--trust-submission");
    }
    if (expect.contains("compile_time_limit")) {
        gradeArgs.push_back("--compile-time-limit");
        gradeArgs.push_back(expect["compile_time_limit"].dump());
    }
    if (expect.contains("time_limit")) {
        gradeArgs.push_back("--time-limit");
        gradeArgs.push_back(expect["time_limit"].dump());
    }

    char jsonTemplate[] = "/tmp/check_submission-XXXXXX";
    int fd = mkstemp(jsonTemplate);
    if (fd < 0) die("cannot create a temporary file in /tmp");
    close(fd);
    const std::string resultsPath = jsonTemplate, logPath = resultsPath + ".log",
                      workPath = resultsPath + ".work";
    gradeArgs.push_back("--json");
    gradeArgs.push_back(resultsPath);
    // The probes' own build folder, so that what is left of them can be told from other runs'.
    if (mkdir(workPath.c_str(), 0711) != 0 || chmod(workPath.c_str(), 0711) != 0)
        die("cannot create " + workPath);
    gradeArgs.push_back("--work-dir");
    gradeArgs.push_back(workPath + "/probes");
    // The patched files are graded from this run's own folder, removed with it below.
    if (patched) {
        const std::string patchedDir = workPath + "/submission";
        if (mkdir(patchedDir.c_str(), 0755) != 0) die("cannot create " + patchedDir);
        try {
            catalogue::writeInto(*patched, patchedDir);
        } catch (const catalogue::PatchError& e) {
            fs::remove_all(workPath);
            die(e.what());
        }
        submission = patchedDir;
    }
    gradeArgs.push_back("--submission");
    gradeArgs.push_back(submission);
    std::string command;
    for (const std::string& a : gradeArgs)
        command += a + " ";
    std::printf("%s\n  %s\n", expect.value("description", caseDir).c_str(), command.c_str());

    std::vector<std::string> problems;
    const int status = runLogged(gradeArgs, logPath);
    const std::string log = readText(logPath);
    if (status != 0)
        problems.push_back("mclab-grade exited with status " + std::to_string(status) +
                           " (0 expected)");
    json results;
    const std::string resultsText = readText(resultsPath);
    try {
        results = json::parse(resultsText);
    } catch (const json::exception& e) {
        problems.push_back(std::string("results.json is not valid JSON: ") + e.what());
    }
    if (expect.contains("max_log_lines")) {
        const long lines = std::count(log.begin(), log.end(), '\n');
        if (lines > expect["max_log_lines"].get<long>())
            problems.push_back("the grader's report has " + std::to_string(lines) +
                               " lines, more than " + expect["max_log_lines"].dump() + ":\n" + log);
    }
    if (expect.contains("log_once")) {
        const std::string once = expect["log_once"].get<std::string>();
        std::size_t count = 0;
        for (std::size_t at = log.find(once); !once.empty() && at != std::string::npos;
             at = log.find(once, at + once.size()))
            ++count;
        if (count != 1)
            problems.push_back("the grader's report holds \"" + once + "\" " +
                               std::to_string(count) + " times, not once:\n" + log);
    }
    if (expect.contains("output_lacks") &&
        resultsText.find(expect["output_lacks"].get<std::string>()) != std::string::npos)
        problems.push_back("results.json contains \"" + expect["output_lacks"].get<std::string>() +
                           "\"");
    // At once, before any wait: a leftover may be about to end of itself.
    for (const std::string& p : probesLeft(workPath))
        problems.push_back("a probe process is still running after grading: " + p);
    if (expect.contains("after_seconds")) {
        usleep(useconds_t(expect["after_seconds"].get<double>() * 1e6));
        if (readText(resultsPath) != resultsText)
            problems.push_back("results.json changed after mclab-grade had exited");
    }
    for (const std::string& path : strings(expect, "no_file"))
        if (fs::exists(fs::symlink_status(path))) {
            problems.push_back(path + " exists: the submission wrote outside its sandbox");
            std::remove(path.c_str());
        }
    std::remove(resultsPath.c_str());
    std::remove(logPath.c_str());
    std::error_code ignored;
    fs::remove_all(workPath, ignored);

    // Completeness and consistency of results.json.
    std::map<std::string, const json*> found; // by test id
    if (results.is_object()) {
        if (!results.contains("tests") || !results["tests"].is_array()) {
            problems.push_back("results.json has no tests[]");
            results["tests"] = json::array();
        }
        double sum = 0.0;
        for (const json& t : results["tests"]) {
            const bool shaped = t.is_object() && t.contains("name") && t["name"].is_string() &&
                                t.contains("status") && t.contains("score") &&
                                t["score"].is_number() && t.contains("max_score") &&
                                t.contains("output") && t["output"].is_string() &&
                                t.contains("tags") && t["tags"].is_array();
            if (!shaped) {
                problems.push_back(
                    "a test entry lacks name, status, score, max_score, output or tags: " +
                    t.dump());
                continue;
            }
            const std::string name = t["name"];
            auto it = byName.find(name);
            if (it == byName.end()) {
                problems.push_back("results.json has a test no graded lab defines: \"" + name +
                                   "\"");
                continue;
            }
            const std::string id = it->second.lab + "/" + it->second.id;
            if (found.count(id)) problems.push_back("test " + id + " appears twice");
            found[id] = &t;
            const double score = t["score"], maxScore = t["max_score"];
            const std::string st = t["status"];
            if (!std::isfinite(score) || score < 0 || score > maxScore)
                problems.push_back(id + ": score " + t["score"].dump() + " outside [0, max_score]");
            if (st != "passed" && st != "failed")
                problems.push_back(id + ": status \"" + st + "\" is not passed/failed");
            if (st == "failed" && score != 0.0)
                problems.push_back(id + ": failed but scored " + t["score"].dump());
            sum += score;
        }
        for (const auto& [name, info] : byName)
            if (!found.count(info.lab + "/" + info.id))
                problems.push_back("test " + info.lab + "/" + info.id +
                                   " is missing from results.json");
        if (!results.contains("score") || !results["score"].is_number() ||
            std::fabs(results["score"].get<double>() - sum) > 1e-9)
            problems.push_back("the total score is not the sum of the tests' scores (" +
                               std::to_string(sum) + ")");
    }

    // What expect.json asks for, as "<lab>/<id>" keys.
    auto qualified = [&](const std::vector<std::string>& entries) {
        std::vector<std::string> keys;
        for (const std::string& entry : entries) {
            bool any = false;
            for (const auto& [key, name] : nameOf) {
                const std::string id = key.substr(key.find('/') + 1);
                if (key == entry || id == entry) {
                    keys.push_back(key);
                    any = true;
                }
            }
            if (!any) die("expect.json names test '" + entry + "', which no graded lab defines");
        }
        return keys;
    };
    const std::vector<std::string> fails = qualified(strings(expect, "fails"));
    std::vector<std::string> passes = qualified(strings(expect, "passes"));
    if (fails.empty() && !expect.contains("passes"))
        for (const auto& [id, name] : nameOf)
            passes.push_back(id);
    const std::string diagnosis = expect.value("diagnosis", "");
    auto output = [&](const std::string& id) {
        return (*found.at(id))["output"].get<std::string>();
    };
    std::set<std::string> shown;
    auto show = [&](const std::string& id) {
        if (shown.insert(id).second)
            std::printf("\n--- output of %s ---\n%s", id.c_str(), output(id).c_str());
    };
    for (const std::string& id : fails) {
        if (!found.count(id)) continue;
        const json& t = *found.at(id);
        if (t["status"] != "failed" || t["score"].get<double>() != 0.0) {
            problems.push_back(id + " should fail but " + t["status"].get<std::string>() +
                               " with score " + t["score"].dump());
            show(id);
        } else if (!diagnosis.empty() &&
                   givenText(output(id)).find(diagnosis) == std::string::npos) {
            problems.push_back(id + " failed, but its output does not contain the diagnosis \"" +
                               diagnosis + "\"");
            show(id);
        }
    }
    for (const std::string& id : passes) {
        if (!found.count(id)) continue;
        const json& t = *found.at(id);
        if (t["status"] != "passed" || t["score"] != t["max_score"]) {
            problems.push_back(id + " should pass with full marks but " +
                               t["status"].get<std::string>() + " with score " + t["score"].dump());
            show(id);
        }
    }
    // A diagnosis blames a function only on evidence: some test that examines it failed.
    for (const auto& [id, t] : found) {
        const std::string text = output(id), marker = "Looks like: ";
        const std::size_t at = text.find(marker);
        if (at == std::string::npos) continue;
        const std::string lab = id.substr(0, id.find('/'));
        const std::string looks = text.substr(at, text.find('\n', at) - at);
        for (const auto& [key, tests] : examinedBy) {
            if (key.compare(0, lab.size() + 1, lab + "/") != 0 ||
                !namesIdentifier(looks, key.substr(lab.size() + 1)))
                continue;
            const bool evidence =
                std::any_of(tests.begin(), tests.end(), [&](const std::string& e) {
                    return found.count(e) && (*found.at(e))["status"] != "passed";
                });
            if (!evidence)
                problems.push_back(id + ": its diagnosis names " + key.substr(lab.size() + 1) +
                                   ", every test of which passed: \"" + looks + "\"");
        }
    }
    if (expect.contains("run_output") && results.is_object()) {
        const std::string want = expect["run_output"];
        if (results.value("output", "").find(want) == std::string::npos)
            problems.push_back("results.json's output does not contain \"" + want + "\":\n" +
                               results.value("output", ""));
    }
    if (expect.contains("output_contains")) {
        const std::string want = expect["output_contains"];
        bool any = false;
        for (const auto& [id, t] : found)
            any = any || output(id).find(want) != std::string::npos;
        if (!any) problems.push_back("no test's output contains \"" + want + "\"");
    }
    if (expect.contains("max_output_bytes")) {
        const std::size_t limit = expect["max_output_bytes"];
        for (const auto& [id, t] : found)
            if (output(id).size() > limit)
                problems.push_back(id + ": output of " + std::to_string(output(id).size()) +
                                   " bytes, more than " + std::to_string(limit));
    }

    if (problems.empty()) {
        std::printf("ok: %zu tests; failed as expected: %zu\n", found.size(), fails.size());
        // Each failing test's summary, and the line that names the mistake.
        for (const std::string& id : fails) {
            std::istringstream lines(output(id));
            std::string line, first;
            std::getline(lines, first);
            std::printf("  %s: %s\n", id.c_str(), first.c_str());
            while (std::getline(lines, line))
                if (!diagnosis.empty() && line.find(diagnosis) != std::string::npos &&
                    first.find(diagnosis) == std::string::npos)
                    std::printf("      %s\n", line.c_str());
        }
        return 0;
    }
    std::printf("\nDOES NOT MATCH expect.json:\n");
    for (const std::string& p : problems)
        std::printf("  - %s\n", p.c_str());
    if (status != 0 || !results.is_object())
        std::printf("\nmclab-grade's log:\n%s\n", log.substr(0, 8000).c_str());
    return 1;
}
