// How a lab's tests are written: each is a function that runs the lab's probe (student code, in a
// child process), judges the data it hands back, and fills in a TestResult.
#pragma once

#include "lab_spec.h"
#include "result.h"
#include "runner/child_process.h"

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace mc {
class Image;
}

namespace mc::grade {

/// Thrown by TestContext::run when the student's code did not hand over a result: it was not
/// implemented, crashed, hung, ran out of memory, exited early, or sent garbage. The test then
/// scores 0 with this explanation; the other tests still run.
struct ProbeFailure : std::runtime_error {
    ProbeFailure(Status s, const std::string& why) : std::runtime_error(why), status(s) {}
    Status status;
};

class TestContext {
public:
    TestContext(const LabSpec& lab, const TestSpec& test, std::string probe, std::uint64_t seed,
                double perCheckAlpha, std::function<std::string()> referenceProbe);

    const TestSpec& spec() const { return test_; }
    /// This test's seed: a function of the run's seed and the test's id alone.
    std::uint64_t seed() const { return seed_; }
    /// The significance level of each statistical check (Šidák share of the run's family α).
    double alpha() const { return alpha_; }
    int param(const char* key) const { return paramInt(test_, key); }
    double paramNumber(const char* key) const { return grade::paramNumber(test_, key); }

    /// Run the probe with these arguments and return what it handed over. Throws ProbeFailure.
    const ChannelData& run(const std::vector<std::string>& args);
    /// run() that also swaps in another probe binary (e.g. the reference solution's).
    const ChannelData& runWith(const std::string& probe, const std::vector<std::string>& args);

    /// The probe built from the reference solution (solutions/), built on first use; "" when
    /// this tree has no solutions (a student release).
    std::string referenceProbe() const { return referenceProbe_ ? referenceProbe_() : ""; }

    /// The array `name` of the last run, with exactly `count` entries (0: any count). Throws
    /// ProbeFailure ("garbage") when it is missing or the wrong length; NaN and Inf are allowed
    /// through, for the test to judge.
    const std::vector<double>& values(const std::string& name, std::size_t count = 0) const;

    /// Save a figure (SVG text) for the HTML report and list it in `result`, when this run writes
    /// an HTML report; otherwise do nothing.
    void attachSvg(TestResult& result, const std::string& name, const std::string& title,
                   const std::string& svg);
    /// Save an image as an 8-bit sRGB PNG (each channel times 2^exposure) for the HTML report and
    /// list it in `result`, when this run writes an HTML report. False when nothing was written
    /// (no report, or the image is empty or holds NaN/Inf: replace those before).
    bool attachImage(TestResult& result, const std::string& name, const std::string& title,
                     const mc::Image& image, double exposure = 0.0);
    void setAttachments(std::string dir, std::string prefix) {
        attachmentsDir_ = std::move(dir);
        attachmentsPrefix_ = std::move(prefix);
    }
    /// Run every probe (the reference solution's too) as this user; nullopt: as the grader.
    void setProbeUser(std::optional<UserId> user) { probeUser_ = std::move(user); }
    /// Run every probe inside a sandbox made to this spec (the probe binary is added to its
    /// read-only paths); nullopt: without one.
    void setSandbox(std::optional<SandboxSpec> spec) { sandbox_ = std::move(spec); }

    /// CPU time (user + system) of the last probe run, the child and every descendant it waited
    /// for, as the kernel counted it (wait4): measured by the parent, never reported by the child.
    /// It includes the process's start-up and the probe's own work, alike for every probe.
    double lastCpuSeconds() const { return last_.cpuSeconds; }

    /// One array that replayInFreshChild compares: its name, and its entries per item (3 for RGB).
    struct ReplayArray {
        std::string name;
        std::size_t perItem;
    };
    /// The check of answers whose draw order the contract leaves free: choose `picks` of the
    /// `items` items of the last run (made with `args`) at random, from std::random_device, now
    /// that the answers are in; run the probe again in a fresh child with `args` plus
    /// "pick=i,j,..."; and require those items' entries of every array bit for bit the same.
    /// Throws ProbeFailure (Failed) naming the first difference. The last run's values (and
    /// references to them) stay as they were.
    void replayInFreshChild(const std::vector<std::string>& args,
                            const std::vector<ReplayArray>& arrays, std::size_t items,
                            std::size_t picks = 8);

    /// For a test of many independent cases: work(c, i) for each i in [0, count), several at
    /// once (at most parallelRuns() in flight), each on a fresh copy `c` of this context, so
    /// that its run(), values() and replays are its own; then, on the calling thread and in
    /// order, judge(i) for each item before the first whose work threw, and that exception is
    /// rethrown. So the checks recorded are those of the loop `work(*this, i); judge(i);`, and no
    /// item starts once an earlier one has thrown. `work` must touch only its own item's state.
    /// Every item's probe time and output are added to this context, in order.
    void forEachCase(std::size_t count, const std::function<void(TestContext&, std::size_t)>& work,
                     const std::function<void(std::size_t)>& judge);
    /// Probe runs forEachCase may have in flight at once: the grader's share of the cores (1 for
    /// a test that times the student's code, or where runs must hold one memory limit at a time).
    void setParallelRuns(unsigned n) { parallelRuns_ = n ? n : 1; }
    /// Whether the test times the student's code (TestDefinition::timed): without a sandbox its
    /// probe may then start no process or thread, whose CPU time the grader could not see.
    void setTimed(bool timed) { timed_ = timed; }
    unsigned parallelRuns() const { return parallelRuns_; }

    /// What the student's code printed over all runs of this test (truncated).
    const std::string& studentOutput() const { return output_; }
    double seconds() const { return seconds_; }

private:
    const LabSpec& lab_;
    const TestSpec& test_;
    std::string probe_;
    std::uint64_t seed_;
    double alpha_;
    std::function<std::string()> referenceProbe_;
    ChildResult last_;
    std::string output_;
    double seconds_ = 0.0;
    std::string attachmentsDir_, attachmentsPrefix_;
    std::optional<UserId> probeUser_;
    std::optional<SandboxSpec> sandbox_;
    unsigned parallelRuns_ = 1;
    bool timed_ = false;
    void addOutput(const std::string& text);
};

/// What a test body decides. A test passes when every check passes; no partial credit.
struct Verdicts {
    bool passed = true;
    /// Record one check: its line goes to the details, prefixed with "ok    " or "FAIL  ". A line
    /// cannot pass while it contradicts itself: a passing check whose line shows a NaN or an
    /// infinity (as num() and formatNumber() print them), or any of whose `values` is not finite,
    /// is recorded as a failure that says so; so is a passing check whose line reports a
    /// rejected hypothesis test ("p = ... < α"), since the test's verdict is then a failure.
    /// Returns whether the check passed, as recorded.
    bool check(bool pass, const std::string& line, std::vector<std::string>& details,
               std::initializer_list<double> values = {});
};

/// Whether a report line shows a value that is not finite: a word "nan" or "inf" (any case,
/// optionally signed, as printf, num() and formatNumber() print them), or "infinity".
bool showsNonFinite(const std::string& line);
/// Whether a report line reports a rejected hypothesis test: "< α", as judge() writes it.
bool reportsRejection(const std::string& line);

using TestBody = std::function<void(TestContext&, TestResult&)>;

/// How many p-value comparisons a test makes with its parameters (each at TestContext::alpha()):
/// the grader sums them over the run for the Šidák correction.
using CheckCount = std::function<int(const TestSpec&)>;
CheckCount fixedChecks(int k);
CheckCount checksPerEntry(const char* arrayParam); ///< one per entry of params[arrayParam]

struct TestDefinition {
    std::string id;
    CheckCount statisticalChecks;
    TestBody body; ///< fills summary, details, diagnosis and status (Passed/Failed)
    /// The test measures the student's CPU time (against the reference probe's): the grader runs
    /// it with no other test beside it, so that the two do not share the machine's cores.
    bool timed = false;
};

/// The tests implemented for `lab` ("01_integrate", ...). Empty for an unknown lab.
const std::vector<TestDefinition>& labTests(const std::string& lab);

/// `k` distinct indices of [0, items), sorted (all of them when items <= k), chosen from
/// std::random_device: a source the child cannot predict, and not the run's seed, so that which
/// replicates are checked is decided after the child answered. (A correct solution's verdict
/// does not depend on the choice, so --seed still reproduces every verdict.)
std::vector<std::size_t> replayPicks(std::size_t items, std::size_t k);

/// A seed for one test from the run's seed and the test's id.
std::uint64_t testSeed(std::uint64_t runSeed, const std::string& lab, const std::string& testId);

/// Format a number for a report line: 4 significant digits, or scientific when far from 1.
/// NaN prints "NaN" (never "-nan"), infinities "inf" and "-inf".
std::string num(double v);
/// num() with `digits` significant digits (1 to 17).
std::string num(double v, int digits);
/// `v` with enough significant digits (at least 4, at most 17) to resolve a difference of
/// `resolution`: a value checked against a bound to a tolerance, printed with the tolerance as its
/// resolution, never reads as the bound when it is outside it ("1.0000000050", not "1").
std::string numTo(double v, double resolution);
/// `a` and `b` with the same number of significant digits, the fewest (at least 4, at most 17)
/// at which two different values print differently: "2.001e+07" beside "2.000e+07" for values
/// whose difference shows at 4 digits, "20000000.02" beside "20000000" for one that shows only at
/// 10. Equal values print alike.
std::pair<std::string, std::string> numPair(double a, double b);

/// A value checked against `target` to an absolute `tolerance`, for a check line: the value with
/// the digits that show its distance (read back, it is outside the tolerance exactly when the
/// value is), that distance, and the bound, as
/// "1.0000000050 (off by 5.0e-9; needs 1 within 1e-9)".
std::string withinText(double value, double target, double tolerance);
/// A value checked against an upper bound: "1.0004e-9 (needs <= 1e-9)", both printed with the
/// digits that tell them apart.
std::string atMostText(double value, double bound);
/// A value checked against a lower bound: "0.9996 (needs >= 1)".
std::string atLeastText(double value, double bound);
/// Every digit of a double (%.17g), for a report line that compares values bit for bit.
std::string exactText(double v);

} // namespace mc::grade
