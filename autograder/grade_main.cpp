// mclab-grade: grade a submission's labs and write the reports.
//
//   mclab-grade [--submission DIR] [--lab N ...] [--seed S] [--json FILE] [--junit FILE]
//               [--html FILE] [--strict] [--keep-work] [--no-color]
//
// Exit status: 0 when it could grade (whatever the score), 1 with --strict when a test failed,
// 2 for a usage error or broken grading data.

#include "core/lab_spec.h"
#include "core/lab_test.h"
#include "core/probe_build.h"
#include "report/gradescope_json.h"
#include "report/html_report.h"
#include "report/junit_xml.h"
#include "report/terminal_report.h"
#include "stats/stats.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <random>
#include <set>

namespace fs = std::filesystem;
using namespace mc::grade;

namespace {

struct Options {
    std::string submission;
    std::vector<std::string> labs; // folder names; empty: all
    bool seedGiven = false;
    std::uint64_t seed = 0;
    std::string json, junit, html;
    bool strict = false, keepWork = false, color = true;
};

[[noreturn]] void usage(const std::string& problem) {
    std::fprintf(stderr,
                 "mclab grade: %s\n"
                 "usage: ./mclab grade [--submission DIR] [--lab N ...] [--seed S] [--json FILE]\n"
                 "                     [--junit FILE] [--html FILE] [--strict] [--keep-work] [--no-color]\n",
                 problem.c_str());
    std::exit(2);
}

std::vector<std::string> allLabs(const fs::path& root) {
    std::vector<std::string> labs;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(root / "autograder" / "labs", ec))
        if (e.is_directory() && fs::exists(e.path() / "lab.json")) labs.push_back(e.path().filename().string());
    std::sort(labs.begin(), labs.end());
    return labs;
}

std::string resolveLab(const std::string& arg, const std::vector<std::string>& labs) {
    for (const std::string& l : labs) {
        if (l == arg) return l;
        char* end = nullptr;
        long n = std::strtol(arg.c_str(), &end, 10);
        if (*end == '\0' && n == std::stol(l.substr(0, 2))) return l;
    }
    std::string list;
    for (const std::string& l : labs) list += " " + l;
    usage("no lab '" + arg + "'; the labs are:" + list);
}

Options parse(int argc, char** argv, const std::vector<std::string>& labs) {
    Options o;
    o.submission = (fs::path(suiteRoot()) / "labs").string();
    o.color = isatty(STDOUT_FILENO);
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc || std::string(argv[i + 1]).rfind("--", 0) == 0) usage(a + " needs a value");
            return argv[++i];
        };
        if (a == "--submission") o.submission = value();
        else if (a == "--lab") {
            o.labs.push_back(resolveLab(value(), labs));
            while (i + 1 < argc && std::string(argv[i + 1]).rfind("--", 0) != 0) o.labs.push_back(resolveLab(argv[++i], labs));
        } else if (a == "--seed") {
            std::string v = value();
            char* end = nullptr;
            o.seed = std::strtoull(v.c_str(), &end, 10);
            if (*end != '\0') usage("--seed needs a whole number, got '" + v + "'");
            o.seedGiven = true;
        } else if (a == "--json") o.json = value();
        else if (a == "--junit") o.junit = value();
        else if (a == "--html") o.html = value();
        else if (a == "--strict") o.strict = true;
        else if (a == "--keep-work") o.keepWork = true;
        else if (a == "--no-color") o.color = false;
        else usage("unknown option '" + a + "'");
    }
    if (o.labs.empty()) o.labs = labs;
    std::error_code ec;
    if (!fs::is_directory(o.submission, ec)) usage("the submission folder '" + o.submission + "' does not exist");
    return o;
}

std::string isoNow() {
    std::time_t t = std::time(nullptr);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
    return buf;
}

void writeReports(const Options& o, const GradeReport& report) {
    std::string error;
    if (!o.json.empty() && !writeGradescopeJson(o.json, report, &error)) std::fprintf(stderr, "%s\n", error.c_str());
    if (!o.junit.empty() && !writeJunitXml(o.junit, report, &error)) std::fprintf(stderr, "%s\n", error.c_str());
    if (!o.html.empty() && !writeHtmlReport(o.html, report, &error)) std::fprintf(stderr, "%s\n", error.c_str());
}

} // namespace

int main(int argc, char** argv) {
    const auto start = std::chrono::steady_clock::now();
    const fs::path root = suiteRoot();
    const std::vector<std::string> labs = allLabs(root);
    if (labs.empty()) usage("no labs found under " + (root / "autograder" / "labs").string());
    Options options = parse(argc, argv, labs);
    if (!options.seedGiven) options.seed = (std::uint64_t(std::random_device{}()) << 32) ^ std::random_device{}();

    // Load every lab's grading data and check it against the tests the grader implements.
    std::vector<LabSpec> specs;
    GradeReport report;
    report.seed = options.seed;
    report.submission = fs::absolute(options.submission).lexically_normal().string();
    report.startedAt = isoNow();
    try {
        for (const std::string& lab : options.labs) {
            LabSpec spec = loadLabSpec((root / "autograder" / "labs" / lab / "lab.json").string());
            const auto& implemented = labTests(lab);
            std::set<std::string> known;
            for (const TestDefinition& d : implemented) known.insert(d.id);
            for (const TestSpec& t : spec.tests) {
                if (!known.count(t.id)) throw std::runtime_error(lab + "/lab.json: test '" + t.id + "' is not implemented by the grader");
                for (const TestDefinition& d : implemented)
                    if (d.id == t.id) report.totalChecks += d.statisticalChecks(t);
            }
            specs.push_back(spec);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "mclab grade: %s\n", e.what());
        return 2;
    }
    report.perCheckAlpha = sidakPerTestAlpha(report.familyAlpha, std::size_t(std::max(1, report.totalChecks)));

    const fs::path work = fs::temp_directory_path() / ("mclab-grade-" + std::to_string(getpid()));
    bool anyFailed = false;
    for (const LabSpec& spec : specs) {
        LabSummary summary{spec.lab, spec.title, false, "", 0.0, 0.0};
        std::fprintf(stderr, "building %s from %s ...\n", spec.lab.c_str(), options.submission.c_str());
        ProbeBuild build = buildProbe(spec, options.submission, (work / spec.lab).string());
        summary.built = build.ok;
        if (!build.ok) summary.buildLog = build.log;

        // The reference probe, for tests that compare against it: built on first use.
        std::string referenceBinary;
        bool referenceTried = false;
        auto reference = [&]() -> std::string {
            if (!referenceTried) {
                referenceTried = true;
                const fs::path solutions = root / "solutions";
                if (fs::exists(solutions / spec.lab)) {
                    ProbeBuild ref = buildProbe(spec, solutions.string(), (work / (spec.lab + "-reference")).string());
                    if (ref.ok) referenceBinary = ref.binary;
                    else std::fprintf(stderr, "warning: the reference solution of %s did not build:\n%s\n",
                                      spec.lab.c_str(), ref.log.c_str());
                }
            }
            return referenceBinary;
        };

        const auto& implemented = labTests(spec.lab);
        for (const TestSpec& t : spec.tests) {
            const TestDefinition& def = *std::find_if(implemented.begin(), implemented.end(),
                                                      [&](const TestDefinition& d) { return d.id == t.id; });
            TestResult r;
            r.lab = spec.lab;
            r.id = t.id;
            r.name = t.name;
            r.maxScore = t.points;
            r.visibility = t.visibility;
            r.statisticalChecks = def.statisticalChecks(t);
            if (!build.ok) {
                r.status = Status::Error;
                r.summary = build.missing.empty() ? "the submission does not compile (see the build log)"
                                                  : "no " + build.missing + " in the submission";
            } else {
                TestContext ctx(spec, t, build.binary, testSeed(options.seed, spec.lab, t.id), report.perCheckAlpha, reference);
                try {
                    def.body(ctx, r);
                } catch (const ProbeFailure& f) {
                    r.status = f.status;
                    r.summary = f.what();
                } catch (const std::exception& e) {
                    r.status = Status::Error;
                    r.summary = std::string("grader error: ") + e.what();
                }
                r.seconds = ctx.seconds();
                r.studentOutput = ctx.studentOutput();
            }
            r.score = r.status == Status::Passed ? r.maxScore : 0.0;
            anyFailed = anyFailed || r.status != Status::Passed;
            summary.score += r.score;
            summary.maxScore += r.maxScore;
            report.tests.push_back(r);
            // Partial results after every test: a grader killed mid-run still leaves a whole file.
            report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            if (!options.json.empty()) {
                std::string error;
                GradeReport partial = report;
                partial.labs.push_back(summary);
                writeGradescopeJson(options.json, partial, &error);
            }
        }
        report.labs.push_back(summary);
    }
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fputs(terminalReport(report, options.color).c_str(), stdout);
    writeReports(options, report);
    if (!options.keepWork) {
        std::error_code ec;
        fs::remove_all(work, ec);
    }
    return options.strict && anyFailed ? 1 : 0;
}
