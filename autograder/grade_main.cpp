// mclab-grade: grade a submission's labs and write the reports.
//
//   mclab-grade [--submission DIR] [--lab N ...] [--seed S] [--json FILE] [--junit FILE]
//               [--html FILE] [--time-limit SECONDS] [--strict] [--keep-work] [--no-color]
//               [--repeat K] [--work-dir DIR] [--run-as USER]
//   mclab-grade --batch DIR [--out OUTDIR] [--jobs J] [--submission-timeout SECONDS]
//               [--lab N ...] [--seed S] [--time-limit SECONDS] [--run-as USER]
//
// --time-limit overrides every lab's wall-clock limit per probe run (lab.json "limits").
// --repeat K grades the same builds with K consecutive seeds and prints, per test, how often it
// failed: run on the reference solutions, it measures the grader's false-failure rate.
// --work-dir: where the probes are built (default a fresh temporary folder); removed afterwards
// unless --keep-work.
// --run-as USER (the grader running as root): student code is compiled and run as USER, so it
// cannot read the root-only reference solutions and hidden tests (Gradescope, docs/gradescope.md).
// --batch grades each folder in DIR by running this program once per submission, J at once
// (batch/batch.h says where the results go).
// Student code is compiled and run in a sandbox (runner/sandbox.h) wherever the machine can make
// one; a root grader without one refuses to grade unless --run-as or --trust-submission is given.
// --sandbox-status prints what this machine offers and exits 0 for a sandbox with a cgroup, 3
// for one without a cgroup, 1 for none.
//
// Exit status: 0 when it could grade (whatever the score), 1 with --strict when a test failed,
// 2 for a usage error or broken grading data.

#include "batch/batch.h"
#include "core/grading.h"
#include "mc/text_file.h"
#include "report/gradescope_json.h"
#include "report/html_report.h"
#include "report/junit_xml.h"
#include "report/terminal_report.h"
#include "stats/stats.h"

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <random>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace mc::grade;

namespace {

struct Options {
    GradeOptions grade;
    bool seedGiven = false;
    std::uint64_t seed = 0;
    std::string json, junit, html;
    bool strict = false, keepWork = false, color = true;
    bool verbose = false, failuresOnly = false; ///< --verbose, --failures
    long repeat = 0;
    std::string workDir;
    std::string batch, batchOut;  ///< --batch DIR, --out OUTDIR
    std::string runAs;            ///< --run-as USER
    bool trustSubmission = false; ///< --trust-submission: root may grade without a sandbox
    bool sandboxStatus = false;   ///< --sandbox-status
    bool noSandbox = false;       ///< --no-sandbox
    unsigned jobs = 0;
    double submissionSeconds = 0.0;
};

const char* const kUsage =
    "usage: ./mclab grade [--submission DIR] [--lab N ...] [--seed S] [--json FILE]\n"
    "                     [--junit FILE] [--html FILE] [--time-limit SECONDS] [--strict]\n"
    "                     [--keep-work] [--work-dir DIR] [--no-color] [--verbose]\n"
    "                     [--failures] [--repeat K]\n"
    "                     [--run-as USER] [--trust-submission] [--no-sandbox]\n"
    "                     [--sandbox-status]\n"
    "       ./mclab grade --batch DIR [--out OUTDIR] [--jobs J] [--submission-timeout S]\n"
    "                     [--lab N ...] [--seed S] [--time-limit SECONDS] [--run-as USER]\n";

[[noreturn]] void usage(const std::string& problem) {
    std::fprintf(stderr, "mclab grade: %s\n%s(--help explains every option)\n", problem.c_str(),
                 kUsage);
    std::exit(2);
}

[[noreturn]] void help() {
    std::printf(
        "%s\n"
        "Grades the student's files of each lab (default: every lab, from labs/) and writes a\n"
        "report. Student code runs in child processes; the grader judges what they hand back.\n\n"
        "  --submission DIR    the student's files: DIR/<lab>/<file> or DIR/<file> (flat)\n"
        "  --lab N ...         only these labs (number or folder name, e.g. 3 or 03_sampling)\n"
        "  --test ID[,ID...]   only these tests (judged with the full run's per-check alpha)\n"
        "  --seed S            reproduce a run exactly (every report prints its seed)\n"
        "  --json FILE         Gradescope results.json\n"
        "  --junit FILE        JUnit XML\n"
        "  --html FILE         an HTML report, its figures in a folder beside it\n"
        "  --time-limit S      wall-clock seconds per probe run, overriding each lab.json\n"
        "  --compile-time-limit S   wall-clock seconds per student file's compile (default 120)\n"
        "  --test-jobs J       tests run at once (default: one per core, at most 4; a test that\n"
        "                      times the student's code always runs alone)\n"
        "  --strict            exit 1 when any test failed\n"
        "  --keep-work         keep the probe build folder afterwards (see --work-dir)\n"
        "  --work-dir DIR      build the probes here instead of a fresh temporary folder\n"
        "  --no-color          plain terminal output\n"
        "  --failures          list only the tests that did not pass\n"
        "  --verbose           under a failed test, its passed checks too\n"
        "  --run-as USER       as root: compile and run student code as USER, who must not be\n"
        "                      able to read solutions/ or the hidden tests (docs/gradescope.md)\n"
        "  --trust-submission  as root on a machine without a sandbox: grade anyway, as root\n"
        "                      (only for code you trust, such as your own solutions)\n"
        "  --no-sandbox        contain student code by per-process limits only (to compare);\n"
        "                      as root this too needs --run-as or --trust-submission\n"
        "  --sandbox-status    say what containment this machine offers; exit 0 for a sandbox\n"
        "                      with a cgroup, 3 for one without, 1 for none\n"
        "  --repeat K          grade K consecutive seeds and count each test's failures (on the\n"
        "                      reference solutions: the grader's false-failure rate)\n"
        "  --batch DIR         grade every submission folder in DIR, J at once; results and a\n"
        "                      summary.csv go to --out OUTDIR (default: beside DIR, DIR-results)\n"
        "  --jobs J            parallel submissions in a batch (default: the number of cores)\n"
        "  --submission-timeout S   overall limit of one submission in a batch\n\n"
        "Exit status: 0 when it could grade (whatever the score), 1 with --strict when a test\n"
        "failed, 2 for a usage error or broken grading data. See docs/autograder.md.\n",
        kUsage);
    std::exit(0);
}

std::string resolveLab(const std::string& arg, const std::vector<std::string>& labs) {
    for (const std::string& l : labs) {
        if (l == arg) return l;
        char* end = nullptr;
        long n = std::strtol(arg.c_str(), &end, 10);
        if (!arg.empty() && *end == '\0' && n == std::stol(l.substr(0, 2))) return l;
    }
    std::string list;
    for (const std::string& l : labs)
        list += " " + l;
    usage("no lab '" + arg + "'; the labs are:" + list);
}

double positiveNumber(const std::string& flag, const std::string& v, double max) {
    char* end = nullptr;
    double x = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0' || !(x > 0.0 && x <= max))
        usage(flag + " needs a number > 0 and <= " + std::to_string(long(max)) + ", got '" + v +
              "'");
    return x;
}

Options parse(int argc, char** argv, const std::vector<std::string>& labs) {
    Options o;
    std::vector<std::string> given; // single-submission options, refused with --batch
    o.grade.submission = (fs::path(suiteRoot()) / "labs").string();
    o.color = isatty(STDOUT_FILENO);
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc || std::string(argv[i + 1]).rfind("--", 0) == 0)
                usage(a + " needs a value");
            return argv[++i];
        };
        if (a == "-h" || a == "--help") help();
        if (a == "--test") {
            std::string list = value();
            for (std::size_t at = 0; at <= list.size();) {
                std::size_t comma = std::min(list.find(',', at), list.size());
                if (comma > at) o.grade.onlyTests.push_back(list.substr(at, comma - at));
                at = comma + 1;
            }
            given.push_back("--test");
            continue;
        }
        if (a == "--submission") {
            o.grade.submission = value();
            given.push_back(a);
        } else if (a == "--batch")
            o.batch = value();
        else if (a == "--out")
            o.batchOut = value();
        else if (a == "--jobs")
            o.jobs = unsigned(positiveNumber(a, value(), 1024));
        else if (a == "--submission-timeout")
            o.submissionSeconds = positiveNumber(a, value(), 1e6);
        else if (a == "--work-dir")
            o.workDir = value();
        else if (a == "--run-as")
            o.runAs = value();
        else if (a == "--trust-submission")
            o.trustSubmission = true;
        else if (a == "--sandbox-status")
            o.sandboxStatus = true;
        else if (a == "--no-sandbox")
            o.noSandbox = true;
        else if (a == "--lab") {
            o.grade.labs.push_back(resolveLab(value(), labs));
            while (i + 1 < argc && std::string(argv[i + 1]).rfind("--", 0) != 0)
                o.grade.labs.push_back(resolveLab(argv[++i], labs));
        } else if (a == "--seed") {
            std::string v = value();
            char* end = nullptr;
            o.seed = std::strtoull(v.c_str(), &end, 10);
            if (*end != '\0') usage("--seed needs a whole number, got '" + v + "'");
            o.seedGiven = true;
        } else if (a == "--json") {
            o.json = value();
            given.push_back(a);
        } else if (a == "--junit") {
            o.junit = value();
            given.push_back(a);
        } else if (a == "--html") {
            o.html = value();
            given.push_back(a);
        } else if (a == "--time-limit")
            o.grade.timeLimit = positiveNumber(a, value(), 1e6);
        else if (a == "--compile-time-limit")
            o.grade.compileSeconds = positiveNumber(a, value(), 1e6);
        else if (a == "--test-jobs")
            o.grade.testJobs = unsigned(positiveNumber(a, value(), 64));
        else if (a == "--repeat")
            o.repeat = long(positiveNumber(a, value(), 1e7));
        else if (a == "--strict")
            o.strict = true;
        else if (a == "--keep-work")
            o.keepWork = true;
        else if (a == "--no-color")
            o.color = false;
        else if (a == "--verbose")
            o.verbose = true;
        else if (a == "--failures")
            o.failuresOnly = true;
        else
            usage("unknown option '" + a + "'");
    }
    if (o.grade.labs.empty()) o.grade.labs = labs;
    std::error_code ec;
    if (!o.runAs.empty()) {
        if (geteuid() != 0)
            usage("--run-as " + o.runAs + " needs the grader to run as root (only root may " +
                  "switch users); leave it out to grade as yourself");
        try {
            o.grade.probeUser = userNamed(o.runAs);
        } catch (const std::exception& e) {
            usage(std::string("--run-as: ") + e.what());
        }
        if (o.grade.probeUser->uid == 0)
            usage("--run-as " + o.runAs +
                  " would run student code as root; name a user of the "
                  "grader's own, who owns nothing (docs/gradescope.md, \"Isolation\")");
        // Switching users protects only what the user cannot read.
        for (const char* secret : {"solutions", "autograder"}) {
            const fs::path dir = fs::path(suiteRoot()) / secret;
            const fs::perms p = fs::status(dir, ec).permissions();
            if (!ec && (p & (fs::perms::others_read | fs::perms::others_exec)) != fs::perms::none)
                std::fprintf(stderr,
                             "mclab grade: warning: %s is readable by every user, %s included, "
                             "so student code can read it (chmod -R go-rwx %s; "
                             "docs/gradescope.md, \"Isolation\")\n",
                             dir.c_str(), o.runAs.c_str(), dir.c_str());
        }
    }
    if (!o.batch.empty()) {
        // One submission's options make no sense for a batch: each gets its own results.json.
        if (o.repeat > 0) given.push_back("--repeat");
        if (o.keepWork) given.push_back("--keep-work");
        if (!o.workDir.empty()) given.push_back("--work-dir");
        if (!given.empty()) usage(given.front() + " does not go with --batch");
        if (!fs::is_directory(o.batch, ec))
            usage("the batch folder '" + o.batch + "' does not exist or is not a folder");
        return o;
    }
    if (!o.batchOut.empty() || o.jobs > 0 || o.submissionSeconds > 0)
        usage("--out, --jobs and --submission-timeout go with --batch DIR");
    if (!fs::is_directory(o.grade.submission, ec))
        usage("the submission folder '" + o.grade.submission + "' does not exist");
    return o;
}

void writeReports(const Options& o, const GradeReport& report) {
    std::string error;
    if (!o.json.empty() && !writeGradescopeJson(o.json, report, &error))
        std::fprintf(stderr, "%s\n", error.c_str());
    if (!o.junit.empty() && !writeJunitXml(o.junit, report, &error))
        std::fprintf(stderr, "%s\n", error.c_str());
    if (!o.html.empty()) {
        if (writeHtmlReport(o.html, report, &error))
            std::printf("HTML report: %s\n", fs::absolute(o.html).lexically_normal().c_str());
        else
            std::fprintf(stderr, "%s\n", error.c_str());
    }
}

// --repeat: K gradings with consecutive seeds; how often did each test fail? Returns the number
// of runs in which some test failed.
long repeatRuns(Grader& grader, const Options& o) {
    std::map<std::string, long> failures;
    std::vector<std::string> order;
    long runsWithAFailure = 0;
    const auto start = std::chrono::steady_clock::now();
    for (long k = 0; k < o.repeat; ++k) {
        GradeReport r = grader.run(o.seed + std::uint64_t(k));
        bool any = false;
        for (const TestResult& t : r.tests) {
            const std::string key = t.lab + "/" + t.id;
            if (!failures.count(key)) order.push_back(key);
            failures[key] += t.status != Status::Passed;
            if (t.status != Status::Passed) {
                any = true;
                std::printf("seed %llu: %s failed: %s\n", (unsigned long long)r.seed, key.c_str(),
                            t.summary.c_str());
            }
        }
        runsWithAFailure += any;
        if ((k + 1) % 50 == 0) std::fprintf(stderr, "%ld of %ld runs graded\n", k + 1, o.repeat);
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("\n%-48s %10s\n", "test", "failures");
    for (const std::string& key : order)
        std::printf("%-48s %6ld/%ld\n", key.c_str(), failures[key], o.repeat);
    // Exact one-sided 95% upper bound on the per-run failure probability (Clopper-Pearson).
    double upper = runsWithAFailure == 0 ? 1.0 - std::pow(0.05, 1.0 / double(o.repeat)) : -1.0;
    std::printf("\nruns with any failure: %ld of %ld (seeds %llu to %llu), %.1f s per run\n",
                runsWithAFailure, o.repeat, (unsigned long long)o.seed,
                (unsigned long long)(o.seed + std::uint64_t(o.repeat) - 1),
                seconds / double(o.repeat));
    std::printf("stated family-wise false-failure probability: %g (%d checks at alpha = %.3g)\n",
                grader.totalChecks() ? 1e-4 : 0.0, grader.totalChecks(), grader.perCheckAlpha());
    if (upper >= 0) std::printf("95%% upper bound on the observed rate: %.2g\n", upper);
    return runsWithAFailure;
}

// --batch: each submission graded by this very program in a child process (see batch.h).
int gradeBatch(const Options& o) {
    BatchOptions b;
    b.dir = o.batch;
    b.out = o.batchOut;
    std::error_code ec;
    b.grader = fs::read_symlink("/proc/self/exe", ec).string();
    if (ec) {
        std::fprintf(stderr, "mclab grade: cannot find this program's path: %s\n",
                     ec.message().c_str());
        return 2;
    }
    b.labs = o.grade.labs;
    b.jobs = o.jobs;
    b.submissionSeconds = o.submissionSeconds;
    b.timeLimit = o.grade.timeLimit;
    b.seedGiven = o.seedGiven;
    b.seed = o.seed;
    b.runAs = o.runAs;
    b.trustSubmission = o.trustSubmission;
    try {
        return runBatch(b);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "mclab grade: %s\n", e.what());
        return 2;
    }
}

} // namespace

// Decides how student code is contained: in a sandbox where the machine can make one (as a
// fresh user id when the grader is root and no --run-as user is named), else as the --run-as
// user, else (not root, or --trust-submission) as the grader. Returns false when a root grader
// would have to run student code as root and was not told it may.
bool chooseContainment(Options& o) {
    const bool root = geteuid() == 0;
    std::optional<UserId> user = o.grade.probeUser;
    if (root && !user) {
        const unsigned uid = freshSandboxUid();
        user = UserId{uid, uid, "user id " + std::to_string(uid), ""};
    }
    const SandboxSupport& support =
        sandboxSupport(user ? user->uid : geteuid(), user ? user->gid : getegid());
    if (o.sandboxStatus) {
        std::printf("%s\n", support.describe().c_str());
        std::exit(!support.available() ? 1 : support.cgroups ? 0 : 3);
    }
    if (support.available() && !o.noSandbox) {
        o.grade.sandbox = true;
        o.grade.probeUser = user;
        if (!support.cgroups)
            std::fprintf(stderr, "mclab grade: warning: %s\n", support.describe().c_str());
        return true;
    }
    const std::string why = o.noSandbox ? "--no-sandbox" : support.problem;
    if (root && !o.grade.probeUser && !o.trustSubmission) {
        std::fprintf(stderr,
                     "mclab grade: refusing to run student code as root without a sandbox (%s). "
                     "Install bubblewrap (apt-get install bubblewrap) on a machine that allows "
                     "user namespaces, or pass --run-as USER (a user who owns nothing and cannot "
                     "read solutions/), or --trust-submission for code you trust (your own "
                     "solutions): docs/autograder.md, \"The sandbox\"\n",
                     why.c_str());
        return false;
    }
    std::fprintf(stderr, "mclab grade: warning: %s%s\n",
                 o.noSandbox ? "no sandbox (--no-sandbox): student code runs under per-process "
                               "limits only"
                             : support.describe().c_str(),
                 o.grade.probeUser ? ("; it runs as " + o.grade.probeUser->name).c_str()
                 : root            ? "; --trust-submission: it runs as root"
                                   : "");
    return true;
}

// A results file that says grading did not finish, put in place before any student code runs,
// so that a grader killed or stopped midway never leaves an earlier run's results behind.
void writeUnfinishedJson(const std::string& path) {
    std::string error;
    if (!mc::writeTextFileAtomically(path,
                                     std::string("{\"score\": 0, \"output\": \"") +
                                         kUnfinishedOutput +
                                         " The grader was stopped before it wrote the results; "
                                         "grade again.\", \"tests\": []}\n",
                                     &error))
        std::fprintf(stderr, "mclab grade: %s\n", error.c_str());
}

// A new folder `name`-XXXXXX in `work`, readable and writable by its owner alone (mkdtemp's
// 0700): the grader's, or `owner`'s when given. Exits with a message when it cannot be made.
std::string privateFolder(const fs::path& work, const std::string& name,
                          const std::optional<UserId>& owner = std::nullopt) {
    std::string pattern = (work / (name + "-XXXXXX")).string();
    if (!mkdtemp(pattern.data()) ||
        (owner && chown(pattern.c_str(), owner->uid, owner->gid) != 0)) {
        std::fprintf(stderr, "mclab grade: cannot make a folder %s: %s\n", pattern.c_str(),
                     std::strerror(errno));
        std::exit(2);
    }
    return pattern;
}

int main(int argc, char** argv) {
    const auto start = std::chrono::steady_clock::now();
    const std::vector<std::string> labs = availableLabs(suiteRoot());
    if (labs.empty()) usage("no labs found under " + suiteRoot() + "/autograder/labs");
    Options options = parse(argc, argv, labs);
    if (!options.json.empty()) writeUnfinishedJson(options.json);
    if (!options.batch.empty() && !options.sandboxStatus) return gradeBatch(options);
    if (!chooseContainment(options)) return 2;
    if (!options.seedGiven)
        options.seed = (std::uint64_t(std::random_device{}()) << 32) ^ std::random_device{}();
    fs::path work = options.workDir;
    if (work.empty()) {
        // A new folder of a name nobody could have made beforehand.
        const fs::path parent = buildFolderParent();
        std::string pattern = (parent / "mclab-grade-XXXXXX").string();
        if (!mkdtemp(pattern.data())) {
            std::fprintf(stderr, "mclab grade: cannot make a build folder in %s: %s\n",
                         parent.c_str(), std::strerror(errno));
            return 2;
        }
        work = pattern;
        // The probes' user passes through to its own folders inside, and lists nothing.
        fs::permissions(work, fs::perms::owner_all | fs::perms::group_exec | fs::perms::others_exec,
                        fs::perm_options::replace);
    }
    options.grade.workDir = work.string();
    std::error_code workError;
    fs::create_directories(work, workError);
    // Root's own compiles and links (the course's files) keep their temporary files in a folder
    // of the grader's alone, never in a TMPDIR or HOME another user may write: there a process
    // of the student's could swap them before the assembler or the linker reads them.
    if (geteuid() == 0) {
        const std::string own = privateFolder(work, "grader-tmp");
        setenv("TMPDIR", own.c_str(), 1);
        setenv("HOME", own.c_str(), 1);
    }
    // Without a sandbox, student code run as another user writes its temporary files in a
    // folder of that user's, removed with the build folder.
    if (options.grade.probeUser && !options.grade.sandbox)
        options.grade.probeUser->scratch =
            privateFolder(work, "student-tmp", options.grade.probeUser);
    if (options.grade.probeUser) {
        // The user runs its probes from the build folder: every folder above it must let others
        // pass through.
        for (fs::path p = fs::absolute(work).parent_path(); !p.empty(); p = p.parent_path()) {
            std::error_code ec;
            const fs::perms perms = fs::status(p, ec).permissions();
            if (!ec && (perms & fs::perms::others_exec) == fs::perms::none) {
                std::fprintf(stderr,
                             "mclab grade: student code runs as %s, who cannot reach the build "
                             "folder %s, as %s is closed to others (chmod o+x it, or give "
                             "--work-dir a folder under /tmp)\n",
                             options.grade.probeUser->name.c_str(), work.c_str(), p.c_str());
                return 2;
            }
            if (p == p.root_path()) break;
        }
    }
    if (!options.html.empty()) {
        // Figures go beside the report, in REPORT_files/.
        const fs::path html(options.html);
        const std::string folder = html.stem().string() + "_files";
        options.grade.attachmentsDir = (html.parent_path() / folder).string();
        options.grade.attachmentsPrefix = folder + "/";
    }

    int status = 0;
    try {
        Grader grader(options.grade);
        if (options.repeat > 0) {
            long failedRuns = repeatRuns(grader, options);
            status = options.strict && failedRuns > 0 ? 1 : 0;
        } else {
            GradeReport report = grader.run(options.seed, [&](const GradeReport& partial) {
                // Partial results after every test: a grader killed mid-run still leaves a whole
                // file.
                std::string error;
                if (!options.json.empty()) writeGradescopeJson(options.json, partial, &error);
            });
            report.seconds =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            TerminalOptions terminal;
            terminal.color = options.color;
            terminal.verbose = options.verbose;
            terminal.failuresOnly = options.failuresOnly;
            std::fputs(terminalReport(report, terminal).c_str(), stdout);
            writeReports(options, report);
            bool anyFailed = false;
            for (const TestResult& t : report.tests)
                anyFailed = anyFailed || t.status != Status::Passed;
            status = options.strict && anyFailed ? 1 : 0;
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "mclab grade: %s\n", e.what());
        status = 2;
    }
    if (!options.keepWork) {
        std::error_code ec;
        fs::remove_all(work, ec);
    }
    return status;
}
