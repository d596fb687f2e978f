#include "batch.h"

#include "core/probe_build.h"
#include "mc/text_file.h"
#include "report/report_text.h"
#include "runner/child_process.h"
#include "runner/sandbox.h"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <random>
#include <stdexcept>
#include <thread>
#include <unistd.h>

namespace mc::grade {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string testName(const LabSpec& lab, const TestSpec& t) {
    // As results.json names a test (gradescope_json.cpp).
    return t.name.empty() ? lab.lab + "/" + t.id : t.name;
}

bool taggedWith(const json& test, const std::string& lab) {
    const json* tags = test.contains("tags") ? &test["tags"] : nullptr;
    if (!tags || !tags->is_array()) return false;
    return std::any_of(tags->begin(), tags->end(),
                       [&](const json& tag) { return tag.is_string() && tag == lab; });
}

double number(const json& test, const char* key) {
    const auto it = test.find(key);
    if (it == test.end() || !it->is_number()) return 0.0;
    return finiteOr0(it->get<double>());
}

std::string text(const json& object, const char* key) {
    const auto it = object.find(key);
    return it != object.end() && it->is_string() ? it->get<std::string>() : std::string();
}

std::string firstLine(const std::string& s) {
    return s.substr(0, s.find('\n'));
}

std::string formatScore(double v) {
    std::string s = formatPoints(v);
    if (s.size() > 2 && s.compare(s.size() - 2, 2, ".0") == 0) s.erase(s.size() - 2);
    return s;
}

// One entry of the batch folder and what became of it.
struct Submission {
    std::string name;
    fs::path path;
    std::uint64_t seed = 0;
    std::string note; // set when grading did not finish normally
    json results;
    double seconds = 0.0;
};

std::uint64_t randomSeed() {
    std::random_device device;
    return (std::uint64_t(device()) << 32) ^ device();
}

std::string graderNote(const ChildResult& r, double limit) {
    using O = ChildResult::Outcome;
    switch (r.outcome) {
    case O::TimedOut:
        return "grading stopped: not finished within the batch's limit of " + formatSeconds(limit) +
               " per submission (--submission-timeout)";
    case O::Crashed:
        return "grading stopped: the grader crashed with " + r.signalName;
    case O::NonZeroExit: {
        // The grader's last line names the problem (bad grading data, a usage error).
        std::string out = r.output;
        while (!out.empty() && (out.back() == '\n' || out.back() == '\r'))
            out.pop_back();
        const std::string last = out.substr(out.find_last_of('\n') + 1);
        return "grading stopped: the grader exited with status " + std::to_string(r.exitCode) +
               (last.empty() ? "" : " (" + oneLine(last, 300) + ")");
    }
    default:
        return "grading stopped: the grader " + r.explanation();
    }
}

// Grade one entry of the batch folder into outDir/<name>/.
void gradeOne(Submission& s, const BatchOptions& o, const std::vector<LabSpec>& labs,
              const fs::path& outDir, const fs::path& workDir) {
    const auto start = std::chrono::steady_clock::now();
    const fs::path dir = outDir / s.name;
    const fs::path resultsFile = dir / "results.json";
    std::error_code ec;
    fs::create_directories(dir, ec);
    fs::remove(resultsFile, ec);
    std::string log;

    if (!fs::is_directory(s.path, ec)) {
        s.note = "not a folder: nothing graded (each student's files go in a folder of their own)";
        log = s.note + "\n";
    } else {
        std::vector<std::string> argv = {o.grader,
                                         "--submission",
                                         s.path.string(),
                                         "--json",
                                         resultsFile.string(),
                                         "--seed",
                                         std::to_string(s.seed),
                                         "--work-dir",
                                         workDir.string(),
                                         "--no-color",
                                         "--lab"};
        for (const LabSpec& lab : labs)
            argv.push_back(lab.lab);
        if (o.timeLimit > 0.0) {
            argv.push_back("--time-limit");
            argv.push_back(std::to_string(o.timeLimit));
        }
        // The submissions graded at once share the cores with the tests each runs at once.
        argv.push_back("--test-jobs");
        argv.push_back(std::to_string(std::max(
            1u, std::max(1u, std::thread::hardware_concurrency()) / std::max(1u, o.jobs))));
        if (o.trustSubmission) argv.push_back("--trust-submission");
        if (!o.runAs.empty()) {
            argv.push_back("--run-as");
            argv.push_back(o.runAs);
        }
        ChildLimits limits;
        limits.wallSeconds = o.submissionSeconds;
        limits.memoryBytes = 0;             // the compiler needs more than a probe does
        limits.keepOutputBytes = 256 << 10; // the terminal report of every lab fits
        limits.maxDataBytes = 64 << 10;     // the grader sends nothing on the channel
        const ChildResult r = runChild(argv, limits);
        fs::remove_all(workDir, ec);
        log = r.output;
        // mclab-grade writes no channel data, so a clean exit is "exited without result".
        const bool finished =
            r.exitCode == 0 && (r.outcome == ChildResult::Outcome::ExitedWithoutResult ||
                                r.outcome == ChildResult::Outcome::Completed);
        if (!finished) s.note = graderNote(r, o.submissionSeconds);
    }

    json partial;
    {
        std::ifstream in(resultsFile);
        if (in) partial = json::parse(in, nullptr, false); // a discarded value when malformed
    }
    if (s.note.empty() && !partial.is_object())
        s.note = "grading stopped: the grader wrote no readable results.json";
    s.results = completeResults(partial, labs, s.note, s.seed);
    std::string error;
    if (!mc::writeTextFileAtomically(resultsFile.string(), s.results.dump(2) + "\n", &error))
        std::fprintf(stderr, "mclab grade: %s\n", error.c_str());
    if (!s.note.empty()) log += "\nmclab grade --batch: " + s.note + "\n";
    if (!mc::writeTextFileAtomically((dir / "grade.log").string(), log, &error))
        std::fprintf(stderr, "mclab grade: %s\n", error.c_str());
    s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string summaryCsv(const std::vector<Submission>& subs, const std::vector<LabSpec>& labs) {
    std::string csv = "student,lab,score,max_score,failed_tests,seed,note\r\n";
    for (const Submission& s : subs) {
        for (const LabRow& row : labRows(s.results, labs)) {
            std::string failed;
            for (const std::string& id : row.failed)
                failed += (failed.empty() ? "" : " ") + id;
            const std::string note = s.note.empty() ? row.note : s.note;
            csv += csvField(s.name) + "," + csvField(row.lab) + "," + formatScore(row.score) + "," +
                   formatScore(row.maxScore) + "," + csvField(failed) + "," +
                   std::to_string(s.seed) + "," + csvField(note) + "\r\n";
        }
    }
    return csv;
}

} // namespace

std::string defaultBatchOut(const std::string& dir) {
    std::string d = dir;
    while (d.size() > 1 && d.back() == '/')
        d.pop_back();
    return d + "-results";
}

double defaultSubmissionSeconds(const std::vector<LabSpec>& labs, double timeLimit) {
    double seconds = 0.0;
    for (const LabSpec& lab : labs)
        seconds +=
            120.0 + 2.0 * double(lab.tests.size()) * (timeLimit > 0 ? timeLimit : lab.seconds);
    return std::max(seconds, 60.0);
}

std::string csvField(const std::string& value) {
    std::string v = value;
    if (!v.empty() && std::string("=+-@").find(v[0]) != std::string::npos) v = "'" + v;
    const bool quote = v.find_first_of(",\"\r\n") != std::string::npos ||
                       (!v.empty() && (v.front() == ' ' || v.back() == ' '));
    if (!quote) return v;
    std::string out = "\"";
    for (char c : v) {
        if (c == '"') out += '"';
        out += c;
    }
    return out + "\"";
}

json completeResults(const json& partial, const std::vector<LabSpec>& labs, const std::string& note,
                     std::uint64_t seed) {
    // mclab-grade's placeholder, put in place before grading began, holds nothing of the run.
    const bool placeholder = partial.is_object() && partial.contains("output") &&
                             partial["output"].is_string() &&
                             partial["output"].get<std::string>().rfind(kUnfinishedOutput, 0) == 0;
    json results = partial.is_object() && !placeholder ? partial : json::object();
    json tests = json::array();
    if (results.contains("tests") && results["tests"].is_array())
        for (const json& t : results["tests"])
            if (t.is_object()) tests.push_back(t);
    const std::string notGraded = note.empty() ? "Not graded." : "Not graded: " + note + ".";
    for (const LabSpec& lab : labs) {
        for (std::size_t k = 0; k < lab.tests.size(); ++k) {
            const TestSpec& t = lab.tests[k];
            const std::string name = testName(lab, t);
            const bool present = std::any_of(tests.begin(), tests.end(), [&](const json& r) {
                return taggedWith(r, lab.lab) && text(r, "name") == name;
            });
            if (present) continue;
            tests.push_back({
                {"score", 0.0},
                {"max_score", finiteOr0(t.points)},
                {"status", "failed"},
                {"name", name},
                {"number", std::to_string(lab.number) + "." + std::to_string(k + 1)},
                {"output", notGraded + "\n"},
                {"output_format", "text"},
                {"tags", json::array({lab.lab})},
                {"visibility", visibilityName(t.visibility)},
            });
        }
    }
    double score = 0.0;
    for (const json& t : tests)
        score += number(t, "score");
    std::string output = text(results, "output");
    if (output.empty())
        output = "Seed " + std::to_string(seed) + " (the grader reproduces this run with --seed " +
                 std::to_string(seed) + ").\n";
    if (!note.empty()) output = note + ".\n\n" + output;
    results["output"] = output;
    results["tests"] = tests;
    results["score"] = score;
    if (!results.contains("execution_time")) results["execution_time"] = 0;
    results["output_format"] = "text";
    results["visibility"] = "visible";
    results["stdout_visibility"] = "hidden";
    return results;
}

std::vector<LabRow> labRows(const json& results, const std::vector<LabSpec>& labs) {
    const json empty = json::array();
    const json& tests =
        results.contains("tests") && results["tests"].is_array() ? results["tests"] : empty;
    const std::string output = text(results, "output");
    std::vector<LabRow> rows;
    for (const LabSpec& lab : labs) {
        LabRow row;
        row.lab = lab.lab;
        std::map<std::string, std::string> idOf;
        for (const TestSpec& t : lab.tests)
            idOf[testName(lab, t)] = t.id;
        bool allNotImplemented = true, anyFailed = false;
        std::string missingFile;
        for (const json& t : tests) {
            if (!t.is_object() || !taggedWith(t, lab.lab)) continue;
            row.score += number(t, "score");
            row.maxScore += number(t, "max_score");
            if (text(t, "status") == "passed") {
                allNotImplemented = false;
                continue;
            }
            anyFailed = true;
            const std::string name = text(t, "name");
            row.failed.push_back(idOf.count(name) ? idOf[name] : name);
            const std::string out = text(t, "output");
            const std::string first = firstLine(out);
            if (first.rfind("no ", 0) == 0 && first.find(" in the submission") != std::string::npos)
                missingFile = first;
            if (out.find("Not implemented yet.") == std::string::npos) allNotImplemented = false;
        }
        // A missing file also shows as a lab that "did not build"; the file's name says more.
        if (!missingFile.empty())
            row.note = missingFile;
        else if (output.find("Lab " + lab.lab + " did not build") != std::string::npos)
            row.note = "did not build";
        else if (anyFailed && allNotImplemented)
            row.note = "not implemented";
        rows.push_back(row);
    }
    return rows;
}

int runBatch(const BatchOptions& options) {
    BatchOptions o = options;
    std::error_code ec;
    if (!fs::is_directory(o.dir, ec)) {
        std::fprintf(stderr, "mclab grade: the batch folder '%s' does not exist or is no folder\n",
                     o.dir.c_str());
        return 2;
    }
    if (o.out.empty()) o.out = defaultBatchOut(o.dir);
    const fs::path outDir = fs::absolute(o.out).lexically_normal();
    fs::create_directories(outDir, ec);
    if (!fs::is_directory(outDir, ec) || access(outDir.c_str(), W_OK) != 0) {
        std::fprintf(stderr,
                     "mclab grade: cannot write the results folder '%s'; choose another "
                     "with --out\n",
                     outDir.c_str());
        return 2;
    }
    if (fs::weakly_canonical(outDir, ec) == fs::weakly_canonical(o.dir, ec)) {
        std::fprintf(stderr, "mclab grade: --out must not be the batch folder itself\n");
        return 2;
    }
    std::vector<LabSpec> labs;
    for (const std::string& name : o.labs)
        labs.push_back(loadLabSpec(
            (fs::path(suiteRoot()) / "autograder" / "labs" / name / "lab.json").string()));
    if (o.submissionSeconds <= 0.0)
        o.submissionSeconds = defaultSubmissionSeconds(labs, o.timeLimit);
    if (o.jobs == 0) o.jobs = std::max(1u, std::thread::hardware_concurrency());
    if (!o.runAs.empty() && o.jobs > 1) {
        // Without a sandbox every submission's code runs as that one user, and each run ends by
        // killing all of its processes: submissions graded at once would see and stop each
        // other's. One at a time, nothing of one is alive while the next is graded.
        const UserId user = userNamed(o.runAs);
        if (!sandboxSupport(user.uid, user.gid).available()) {
            std::printf("no sandbox here, and every submission runs as %s: grading them one at a "
                        "time (--jobs 1), so that none can reach another\n",
                        o.runAs.c_str());
            o.jobs = 1;
        }
    }

    // Every entry but hidden ones and the results folder itself (when it is inside DIR).
    std::vector<Submission> subs;
    const fs::path outCanonical = fs::weakly_canonical(outDir, ec);
    for (const fs::directory_entry& e : fs::directory_iterator(o.dir, ec)) {
        const std::string name = e.path().filename().string();
        if (name.empty() || name[0] == '.') continue;
        std::error_code ec2;
        if (fs::weakly_canonical(e.path(), ec2) == outCanonical) continue;
        Submission s;
        s.name = name;
        s.path = fs::absolute(e.path()).lexically_normal();
        s.seed = o.seedGiven ? o.seed : randomSeed();
        subs.push_back(s);
    }
    if (ec) {
        std::fprintf(stderr, "mclab grade: cannot list '%s': %s\n", o.dir.c_str(),
                     ec.message().c_str());
        return 2;
    }
    std::sort(subs.begin(), subs.end(),
              [](const Submission& a, const Submission& b) { return a.name < b.name; });
    const unsigned jobs = std::max(1u, std::min<unsigned>(o.jobs, unsigned(subs.size())));
    std::printf("grading %zu submissions from %s with %u job%s (at most %s each); results in %s\n",
                subs.size(), o.dir.c_str(), jobs, jobs == 1 ? "" : "s",
                formatSeconds(o.submissionSeconds).c_str(), outDir.c_str());
    std::fflush(stdout);

    const auto start = std::chrono::steady_clock::now();
    // A new folder of a name nobody could have made beforehand; each submission's graders pass
    // through it to a folder of their own.
    const std::string parent = buildFolderParent();
    std::string pattern = (fs::path(parent) / "mclab-batch-XXXXXX").string();
    if (!mkdtemp(pattern.data()))
        throw std::runtime_error("cannot make a work folder in " + parent + ": " +
                                 std::strerror(errno));
    const fs::path workRoot = pattern;
    fs::permissions(workRoot, fs::perms::owner_all | fs::perms::group_exec | fs::perms::others_exec,
                    fs::perm_options::replace);
    std::atomic<std::size_t> next{0};
    std::size_t done = 0;
    std::mutex printing;
    auto worker = [&] {
        for (std::size_t i = next++; i < subs.size(); i = next++) {
            Submission& s = subs[i];
            gradeOne(s, o, labs, outDir, workRoot / std::to_string(i));
            double score = 0.0, max = 0.0;
            for (const LabRow& row : labRows(s.results, labs)) {
                score += row.score;
                max += row.maxScore;
            }
            std::lock_guard<std::mutex> lock(printing);
            std::printf("[%zu/%zu] %s: %s/%s in %s (seed %llu)%s%s\n", ++done, subs.size(),
                        s.name.c_str(), formatScore(score).c_str(), formatScore(max).c_str(),
                        formatSeconds(s.seconds).c_str(), (unsigned long long)s.seed,
                        s.note.empty() ? "" : ": ", s.note.c_str());
            std::fflush(stdout);
        }
    };
    std::vector<std::thread> threads;
    for (unsigned j = 0; j < jobs; ++j)
        threads.emplace_back(worker);
    for (std::thread& t : threads)
        t.join();
    fs::remove_all(workRoot, ec);

    const fs::path csv = outDir / "summary.csv";
    std::string error;
    if (!mc::writeTextFileAtomically(csv.string(), summaryCsv(subs, labs), &error)) {
        std::fprintf(stderr, "mclab grade: %s\n", error.c_str());
        return 2;
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("graded %zu submissions in %s with %u job%s; summary: %s\n", subs.size(),
                formatSeconds(seconds).c_str(), jobs, jobs == 1 ? "" : "s", csv.c_str());
    return 0;
}

} // namespace mc::grade
