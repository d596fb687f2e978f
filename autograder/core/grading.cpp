#include "grading.h"

#include "diagnosis_rule.h"
#include "job_runner.h"
#include "lab_test.h"
#include "stats/stats.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <mutex>
#include <set>
#include <thread>

namespace mc::grade {

namespace fs = std::filesystem;

namespace {

const TestDefinition& definition(const std::string& lab, const std::string& id) {
    const auto& tests = labTests(lab);
    auto it = std::find_if(tests.begin(), tests.end(),
                           [&](const TestDefinition& d) { return d.id == id; });
    if (it == tests.end())
        throw std::runtime_error(lab + "/lab.json: test '" + id +
                                 "' is not implemented by the grader");
    return *it;
}

} // namespace

std::vector<std::string> availableLabs(const std::string& root) {
    std::vector<std::string> labs;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(fs::path(root) / "autograder" / "labs", ec))
        if (e.is_directory() && fs::exists(e.path() / "lab.json"))
            labs.push_back(e.path().filename().string());
    std::sort(labs.begin(), labs.end());
    return labs;
}

Grader::Grader(const GradeOptions& options) : options_(options) {
    const fs::path root = suiteRoot();
    for (const std::string& name : options.labs) {
        Lab lab;
        lab.spec = loadLabSpec((root / "autograder" / "labs" / name / "lab.json").string());
        if (options.timeLimit > 0.0) lab.spec.seconds = options.timeLimit;
        for (const TestSpec& t : lab.spec.tests)
            totalChecks_ += definition(name, t.id).statisticalChecks(t);
        labs_.push_back(std::move(lab));
    }
    perCheckAlpha_ = sidakPerTestAlpha(options.familyAlpha, std::size_t(std::max(1, totalChecks_)));
    // Leave out the tests not asked for only now, after they have been counted in α.
    if (!options.onlyTests.empty()) {
        for (Lab& lab : labs_) {
            std::vector<TestSpec>& tests = lab.spec.tests;
            tests.erase(std::remove_if(tests.begin(), tests.end(),
                                       [&](const TestSpec& t) {
                                           return std::find(options.onlyTests.begin(),
                                                            options.onlyTests.end(),
                                                            t.id) == options.onlyTests.end();
                                       }),
                        tests.end());
        }
    }
    for (Lab& lab : labs_) {
        std::fprintf(stderr, "building %s from %s ...\n", lab.spec.lab.c_str(),
                     options.submission.c_str());
        lab.build = buildProbe(lab.spec, options.submission,
                               (fs::path(options.workDir) / lab.spec.lab).string(),
                               options.probeUser, options.sandbox, options.compileSeconds);
    }
    // The reference probes the timed tests compare with are built now, before any student code
    // has run: nothing of the student's is alive while the grader compiles its own files. (A lab
    // whose own probe did not build runs no test, so it needs none.)
    for (Lab& lab : labs_)
        for (const TestSpec& t : lab.spec.tests)
            if (lab.build.ok && definition(lab.spec.lab, t.id).timed) buildReference(lab);
}

void Grader::buildReference(Lab& lab) {
    if (!lab.referenceTried) {
        lab.referenceTried = true;
        const fs::path solutions = fs::path(suiteRoot()) / "solutions";
        if (fs::exists(solutions / lab.spec.lab)) {
            ProbeBuild ref =
                buildProbe(lab.spec, solutions.string(),
                           (fs::path(options_.workDir) / (lab.spec.lab + "-reference")).string(),
                           std::nullopt, false, kCompileSeconds, true);
            if (ref.ok)
                lab.referenceBinary = ref.binary;
            else
                lab.referenceProblem = "the reference solution of " + lab.spec.lab +
                                       " did not build, so nothing can be timed against it "
                                       "(the grader's problem, not the submission's):\n" +
                                       ref.log;
        }
    }
}

std::string Grader::referenceProbe(Lab& lab) {
    buildReference(lab);
    // A release without solutions/ has no reference (the caller skips); a reference that is
    // there and did not build is the grader's error, never a pass.
    if (!lab.referenceProblem.empty()) throw std::runtime_error(lab.referenceProblem);
    return lab.referenceBinary;
}

unsigned Grader::testWorkers() const {
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    // Without a sandbox, each run as the student's user ends by killing every process of that
    // user (runner/child_process.h), so its runs go one at a time.
    if (options_.probeUser && !options_.sandbox) return 1;
    return options_.testJobs ? options_.testJobs : std::min(cores, 4u);
}

TestResult Grader::runTest(Lab& lab, const TestSpec& t, std::uint64_t seed) {
    const LabSpec& spec = lab.spec;
    const TestDefinition& def = definition(spec.lab, t.id);
    TestResult r;
    r.lab = spec.lab;
    r.id = t.id;
    r.name = t.name;
    r.maxScore = t.points;
    r.visibility = t.visibility;
    r.statisticalChecks = def.statisticalChecks(t);
    r.reliedOn = lab.build.reliedOn;
    if (!lab.build.ok) {
        r.status = Status::Error;
        r.summary = lab.build.missing.empty()
                        ? "the submission does not compile (see the build log)"
                        : "no " + lab.build.missing + " in the submission";
    } else {
        TestContext ctx(spec, t, lab.build.binary, testSeed(seed, spec.lab, t.id), perCheckAlpha_,
                        [this, &lab] {
                            const std::lock_guard<std::mutex> lock(referenceMutex_);
                            return referenceProbe(lab);
                        });
        ctx.setAttachments(options_.attachmentsDir, options_.attachmentsPrefix);
        ctx.setProbeUser(options_.probeUser);
        if (options_.sandbox) ctx.setSandbox(probeSandbox(spec));
        ctx.setParallelRuns(def.timed ? 1 : testWorkers());
        ctx.setTimed(def.timed);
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
    return r;
}

GradeReport Grader::run(std::uint64_t seed,
                        const std::function<void(const GradeReport&)>& afterEachTest) {
    const auto start = std::chrono::steady_clock::now();
    GradeReport report;
    report.seed = seed;
    report.familyAlpha = options_.familyAlpha;
    report.totalChecks = totalChecks_;
    report.perCheckAlpha = perCheckAlpha_;
    report.submission = fs::absolute(options_.submission).lexically_normal().string();
    report.startedAt = isoTimeNow();

    struct Job {
        Lab* lab;
        const TestSpec* test;
        TestResult result;
    };
    std::vector<Job> jobs;
    for (Lab& lab : labs_)
        for (const TestSpec& t : lab.spec.tests)
            jobs.push_back({&lab, &t, {}});
    auto runJob = [&](std::size_t i) {
        Job& job = jobs[i];
        try {
            job.result = runTest(*job.lab, *job.test, seed);
        } catch (const std::exception& e) { // runTest reports its own; never end a thread
            job.result.lab = job.lab->spec.lab;
            job.result.id = job.test->id;
            job.result.name = job.test->name;
            job.result.maxScore = job.test->points;
            job.result.status = Status::Error;
            job.result.summary = std::string("grader error: ") + e.what();
        }
    };
    JobRunner runner(
        jobs.size(), testWorkers(),
        [&](std::size_t i) { return definition(jobs[i].lab->spec.lab, jobs[i].test->id).timed; },
        runJob);

    // The report in the tests' order, a lab's tests once all of them are judged.
    std::size_t at = 0;
    for (Lab& lab : labs_) {
        LabSummary summary;
        summary.lab = lab.spec.lab;
        summary.title = lab.spec.title;
        summary.built = lab.build.ok;
        summary.buildLog = lab.build.ok ? "" : lab.build.log;
        // A lab that fails only because an earlier lab's file it uses does not compile (a
        // student's lab 2, used by lab 4) points there instead of printing the errors again.
        const std::string& failed = lab.build.failedSource;
        for (const Lab* earlier = labs_.data(); !failed.empty() && earlier != &lab; ++earlier)
            if (earlier->build.failedSource == failed) {
                summary.buildLog = "this lab uses " + failed +
                                   ", which does not compile: its errors are under " +
                                   earlier->spec.lab + " above";
                break;
            }
        summary.notes = lab.build.notes;
        // A lab's diagnoses are checked against all its tests' outcomes before any is reported.
        std::vector<TestResult*> labResults;
        for (std::size_t k = 0; k < lab.spec.tests.size(); ++k) {
            runner.waitFor(at + k);
            labResults.push_back(&jobs[at + k].result);
        }
        withholdUnfoundedDiagnoses(lab.spec, labResults);
        for (std::size_t k = 0; k < lab.spec.tests.size(); ++k, ++at) {
            TestResult& r = jobs[at].result;
            summary.score += r.score;
            summary.maxScore += r.maxScore;
            report.tests.push_back(std::move(r));
            report.seconds =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            if (afterEachTest) {
                GradeReport partial = report;
                partial.labs.push_back(summary);
                afterEachTest(partial);
            }
        }
        report.labs.push_back(summary);
    }
    report.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report;
}

} // namespace mc::grade
