// One grading of one submission: build each lab's probe once, then run its tests for a seed.
//
// mclab-grade grades once per call; the false-failure benchmark grades the same builds over many
// seeds, which is why building and running are separate steps.
#pragma once

#include "lab_spec.h"
#include "probe_build.h"
#include "result.h"

#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace mc::grade {

struct GradeOptions {
    std::string submission;        ///< the student's folder (laid out like labs/, or flat)
    std::vector<std::string> labs; ///< lab folder names to grade, in order
    double timeLimit = 0.0;        ///< seconds per probe run; 0: each lab's own limit
    double compileSeconds = kCompileSeconds; ///< wall-clock limit of one student file's compile
    double familyAlpha = 1e-4;               ///< family-wise false-failure probability of one run
    /// Run only these test ids (empty: every test). The per-check α is still that of the full
    /// run, so a test judges exactly as it does in a full grade; the others are left out of the
    /// report. For the catalogue of mistakes, whose entries only need the tests they must fail.
    std::vector<std::string> onlyTests;
    std::string workDir; ///< where probes are built (removed by the caller)
    /// Where tests save figures for the HTML report ("" for none), and the same folder as the
    /// report's links name it (relative to the report).
    std::string attachmentsDir, attachmentsPrefix;
    /// Compile the student's files and run every probe as this user (the grader must be root),
    /// so that student code cannot read what that user cannot: the reference solutions and the
    /// hidden tests' data, kept root-only (Gradescope; see docs/gradescope.md). nullopt: all
    /// runs as the grader's own user.
    std::optional<UserId> probeUser;
    /// Compile the student's files and run every probe inside a sandbox (runner/sandbox.h):
    /// private files, processes and network, limits on the whole process tree. mclab-grade sets
    /// it wherever the machine can make one.
    bool sandbox = false;
    /// Tests run at once (each in its own probe processes); 0: one per core, at most 4. A test
    /// that times the student's code (TestDefinition::timed) always runs alone. It is also the
    /// number of probe runs a test of many cases may have in flight (TestContext::forEachCase),
    /// so at most testJobs² probes hold their memory limit at once.
    unsigned testJobs = 0;
};

class Grader {
public:
    /// Load and check every lab's grading data (throws std::runtime_error naming the file and the
    /// problem), count the run's statistical checks, and build each lab's probe.
    explicit Grader(const GradeOptions& options);

    /// Grade every test with `seed`. `afterEachTest` sees the report so far (for partial results).
    GradeReport run(std::uint64_t seed,
                    const std::function<void(const GradeReport&)>& afterEachTest = {});

    int totalChecks() const { return totalChecks_; }
    double perCheckAlpha() const { return perCheckAlpha_; }

private:
    struct Lab {
        LabSpec spec;
        ProbeBuild build;
        bool referenceTried = false;
        std::string referenceBinary;  ///< built from solutions/ on first use; "" if none
        std::string referenceProblem; ///< why solutions/'s build failed; "" if it did not
    };
    /// Builds lab's reference probe from solutions/ once (a failure is kept, not thrown).
    void buildReference(Lab& lab);
    /// The reference probe's path, "" when the suite has no solutions/; throws when it failed
    /// to build.
    std::string referenceProbe(Lab& lab);
    /// One test of `lab`, judged.
    TestResult runTest(Lab& lab, const TestSpec& t, std::uint64_t seed);
    /// Tests run at once; also the probe runs one test may have in flight.
    unsigned testWorkers() const;

    GradeOptions options_;
    std::vector<Lab> labs_;
    std::mutex referenceMutex_; ///< guards the first build of a lab's reference probe
    int totalChecks_ = 0;
    double perCheckAlpha_ = 0.0;
};

/// Every lab with grading data under ROOT/autograder/labs, sorted.
std::vector<std::string> availableLabs(const std::string& root);

} // namespace mc::grade
