// The sandbox against a program that tries to escape it or to exhaust the machine
// (test_children/escape.cpp). Each check is deterministic: the program either gets out or not.
// Where this machine cannot make a sandbox (no bubblewrap, a chroot, a container without user
// namespaces), the tests say so and check nothing.
#include "child_process.h"
#include "mclab_catch.h"

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <thread>
#include <unistd.h>

using namespace mc::grade;
using Outcome = ChildResult::Outcome;
namespace fs = std::filesystem;

namespace {

const std::string kChildren = MCGRADE_TEST_CHILDREN_DIR;
const std::string kEscape = kChildren + "/child_escape";

struct SandboxRun {
    std::optional<UserId> user;
    std::string writable;

    SandboxRun() {
        if (geteuid() == 0) {
            const unsigned uid = freshSandboxUid();
            user = UserId{uid, uid, "sandbox user " + std::to_string(uid), ""};
        }
        char pattern[] = "/tmp/mclab-sandbox-test-XXXXXX";
        writable = mkdtemp(pattern);
        if (user && chown(writable.c_str(), user->uid, user->gid) != 0) writable.clear();
    }
    ~SandboxRun() {
        std::error_code ec;
        fs::remove_all(writable, ec);
    }
    const SandboxSupport& support() const {
        return sandboxSupport(user ? user->uid : geteuid(), user ? user->gid : getegid());
    }
    ChildLimits limits(double seconds = 20) const {
        ChildLimits l;
        l.wallSeconds = seconds;
        l.memoryBytes = 0;
        l.runAs = user;
        SandboxSpec spec;
        spec.readOnly = {kChildren};
        spec.writable = writable;
        spec.treeMemoryBytes = std::size_t{1} << 30;
        spec.maxProcesses = 16;
        spec.tmpBytes = std::size_t{16} << 20;
        spec.maxFileBytes = std::size_t{32} << 20;
        l.sandbox = spec;
        return l;
    }
};

// True (after a warning) when this machine cannot make a sandbox, so there is nothing to test.
bool unavailable(const SandboxRun& run) {
    if (run.support().available()) return false;
    WARN("sandbox tests skipped: " << run.support().describe());
    return true;
}

// Whether the setsid() grandchild of a run with `limits` (test_children/escape.cpp, "survivor")
// writes `marker` within 3 s, twice the time it waits after the run.
bool survivorWrites(const ChildLimits& limits, const std::string& marker) {
    const ChildResult r = runChild({kEscape, "survivor", marker}, limits);
    INFO(r.explanation());
    for (int i = 0; i < 60; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        if (fs::exists(marker)) return true;
    }
    return false;
}

} // namespace

TEST_CASE("a sandboxed program runs and hands back its output", "[sandbox]") {
    SandboxRun run;
    if (unavailable(run)) return;
    const ChildResult r = runChild({kEscape, "processes"}, run.limits());
    INFO(r.explanation() << "\n" << r.output);
    REQUIRE(r.outcome == Outcome::ExitedWithoutResult);
    CHECK(r.exitCode == 0);
    // Its own process and bubblewrap's first process: the grader's are out of sight.
    CHECK(std::atoi(r.output.c_str()) <= 3);
}

TEST_CASE("a setsid() grandchild does not outlive a sandboxed run", "[sandbox]") {
    SandboxRun run;
    if (unavailable(run)) return;
    CHECK_FALSE(survivorWrites(run.limits(), run.writable + "/survivor-wrote-this"));
    // The same program as the grader itself, outside the sandbox, does survive: the check above
    // can fail.
    ChildLimits asGrader;
    asGrader.wallSeconds = 20;
    CHECK(survivorWrites(asGrader, run.writable + "/control-wrote-this"));
}

TEST_CASE("without a sandbox, nothing a run as another user started outlives it",
          "[sandbox][user]") {
    SandboxRun run;
    if (!run.user) {
        WARN("skipped: only root may run a program as another user");
        return;
    }
    ChildLimits plain;
    plain.wallSeconds = 20;
    plain.runAs = run.user;
    plain.runAs->scratch = run.writable;
    CHECK_FALSE(survivorWrites(plain, run.writable + "/survivor-wrote-this"));
    ChildLimits asGrader; // the control, as above
    asGrader.wallSeconds = 20;
    CHECK(survivorWrites(asGrader, run.writable + "/control-wrote-this"));

    // It starts no more processes than its limit allows: none beside itself at 1 (a timed
    // probe's), some at 4.
    ChildLimits alone = plain;
    alone.userProcesses = 1;
    const ChildResult none = runChild({kEscape, "fork", "3"}, alone);
    INFO(none.output);
    CHECK(std::atoi(none.output.c_str()) == 0);
    alone.userProcesses = 4;
    const ChildResult some = runChild({kEscape, "fork", "8"}, alone);
    INFO(some.output);
    CHECK(std::atoi(some.output.c_str()) > 0);
    CHECK(std::atoi(some.output.c_str()) < 4);

    // It sees none of the grader's environment, and writes its temporary files in its own
    // folder.
    setenv("MCGRADE_TEST_SECRET", "forty-two", 1);
    const ChildResult env = runChild({kEscape, "environment"}, plain);
    unsetenv("MCGRADE_TEST_SECRET");
    INFO(env.output);
    CHECK(env.output.find("forty-two") == std::string::npos);
    CHECK(env.output.find("TMPDIR=" + run.writable + "\n") != std::string::npos);
    CHECK(env.output.find("HOME=" + run.writable + "\n") != std::string::npos);
    // The control: the grader's own runs keep its environment, so the check above can fail.
    setenv("MCGRADE_TEST_SECRET", "forty-two", 1);
    const ChildResult own = runChild({kEscape, "environment"}, asGrader);
    unsetenv("MCGRADE_TEST_SECRET");
    CHECK(own.output.find("MCGRADE_TEST_SECRET=forty-two\n") != std::string::npos);
}

TEST_CASE("the processes of a sandboxed run share one memory limit", "[sandbox]") {
    SandboxRun run;
    if (unavailable(run)) return;
    if (!run.support().cgroups) {
        WARN("no cgroup on this machine: " << run.support().problem);
        return;
    }
    // Four processes of 400 MiB each under a 1 GiB limit for them all.
    const ChildResult r = runChild({kEscape, "memory", "400", "4"}, run.limits());
    INFO(r.explanation() << "\n" << r.output);
    CHECK(r.outcome == Outcome::OutOfMemory);
    CHECK(r.explanation().find("memory limit") != std::string::npos);
    // Two of them fit.
    const ChildResult fits = runChild({kEscape, "memory", "300", "2"}, run.limits());
    INFO(fits.explanation() << "\n" << fits.output);
    CHECK(fits.outcome == Outcome::ExitedWithoutResult);
    CHECK(fits.output.find("0 of 2 failed") != std::string::npos);
    // Their CPU time is the cgroup's, all processes counted (touching 600 MiB takes some).
    CHECK(fits.cpuSeconds > 0.01);
}

TEST_CASE("a sandboxed run has a small private /tmp and /dev/shm", "[sandbox]") {
    SandboxRun run;
    if (unavailable(run)) return;
    const ChildResult shm = runChild({kEscape, "shm", "64"}, run.limits());
    INFO(shm.explanation() << "\n" << shm.output);
    CHECK(shm.output.find("refused") != std::string::npos);
    const ChildResult tmp = runChild({kEscape, "write", "/tmp/big", "64"}, run.limits());
    CHECK(tmp.output.find("refused") != std::string::npos);
    // A file written to /tmp inside is not in the machine's /tmp.
    const ChildResult small =
        runChild({kEscape, "write", "/tmp/mclab-sandbox-leak", "1"}, run.limits());
    CHECK(small.output.find("written") != std::string::npos);
    CHECK_FALSE(fs::exists("/tmp/mclab-sandbox-leak"));
}

TEST_CASE("a sandboxed run cannot write a file past the size limit", "[sandbox]") {
    SandboxRun run;
    if (unavailable(run)) return;
    const ChildResult r = runChild({kEscape, "write", run.writable + "/big", "64"}, run.limits());
    INFO(r.explanation() << "\n" << r.output);
    CHECK(r.outcome == Outcome::Crashed);
    CHECK(r.signalName.find("SIGXFSZ") != std::string::npos);
    std::error_code ec;
    CHECK(fs::file_size(run.writable + "/big", ec) <= (std::size_t{32} << 20));
}

TEST_CASE("a sandboxed run sees none of the machine's other files", "[sandbox]") {
    SandboxRun run;
    if (unavailable(run)) return;
    for (const std::string& secret :
         {std::string("/etc/shadow"), std::string("/etc/passwd"), std::string(__FILE__),
          fs::current_path().string() + "/CMakeCache.txt"}) {
        const ChildResult r = runChild({kEscape, "read", secret}, run.limits());
        INFO(secret << ": " << r.output);
        CHECK(r.output.rfind("denied", 0) == 0);
    }
    // The folder it was given is readable.
    const ChildResult given = runChild({kEscape, "read", kEscape}, run.limits());
    CHECK(given.output.rfind("read", 0) == 0);
}

TEST_CASE("a sandboxed run has no network and a clean environment", "[sandbox]") {
    SandboxRun run;
    if (unavailable(run)) return;
    const ChildResult net = runChild({kEscape, "network"}, run.limits());
    CHECK(net.output.find("offline") != std::string::npos);
    setenv("MCGRADE_TEST_SECRET", "forty-two", 1);
    const ChildResult env = runChild({kEscape, "environment"}, run.limits());
    unsetenv("MCGRADE_TEST_SECRET");
    INFO(env.output);
    CHECK(env.output.find("forty-two") == std::string::npos);
    CHECK(env.output.find("PATH=/usr/bin:/bin\n") != std::string::npos);
    CHECK(env.output.find("TMPDIR=/tmp\n") != std::string::npos);
}

TEST_CASE("a sandboxed run cannot start more processes than its limit", "[sandbox]") {
    SandboxRun run;
    if (unavailable(run)) return;
    const ChildResult r = runChild({kEscape, "fork", "100"}, run.limits());
    INFO(r.explanation() << "\n" << r.output);
    const int started = std::atoi(r.output.c_str());
    CHECK(started > 0);
    CHECK(started < 16);
}

TEST_CASE("a sandboxed run without a user to run as is refused for a root grader", "[sandbox]") {
    if (geteuid() != 0) return;
    SandboxRun run;
    ChildLimits limits = run.limits();
    limits.runAs.reset();
    const ChildResult r = runChild({kEscape, "processes"}, limits);
    CHECK(r.outcome == Outcome::StartFailed);
}
