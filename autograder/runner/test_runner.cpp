// runChild against helper programs (test_children/) that misbehave the ways student code does.
#include "child_process.h"
#include "mclab_catch.h"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <sys/stat.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

using namespace mc::grade;
using Outcome = ChildResult::Outcome;

namespace {

// In a sanitizer build the children are ASan programs too. ASan would turn a segfault into its
// own report and exit(1); the tests are about real signals, so let the signal through. LSan is
// off because a child that calls exit() mid-work holds memory by design.
[[maybe_unused]] const bool kSanitizerOptionsSet = [] {
    if (!memoryLimitEnforced())
        setenv("ASAN_OPTIONS", "handle_segv=0:handle_sigbus=0:handle_sigfpe=0:detect_leaks=0", 1);
    return true;
}();

std::vector<std::string> child(const std::string& name, std::vector<std::string> args = {}) {
    args.insert(args.begin(), std::string(MCGRADE_TEST_CHILDREN_DIR) + "/child_" + name);
    return args;
}

ChildLimits quick(double wallSeconds = 10) {
    ChildLimits limits;
    limits.wallSeconds = wallSeconds;
    return limits;
}

// No child of this process is left, not even a zombie.
bool noChildrenLeft() {
    int status;
    return waitpid(-1, &status, WNOHANG) == -1 && errno == ECHILD;
}

// Gone or a zombie (killed, waiting for init to reap it, which a container's init may never do).
bool processGone(pid_t pid) {
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    if (!std::getline(stat, line)) return true;
    std::size_t close = line.rfind(')'); // the command name may contain anything
    char state = close != std::string::npos && close + 2 < line.size() ? line[close + 2] : '?';
    return state == 'Z' || state == 'X';
}

bool becomesGone(pid_t pid) {
    for (int i = 0; i < 100 && !processGone(pid); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    return processGone(pid);
}

} // namespace

TEST_CASE("runner: a normal probe hands over its values", "[runner]") {
    ChildResult r = runChild(child("normal", {"a b", "", "c"}), quick());
    INFO(r.explanation() << "\n" << r.output);
    REQUIRE(r.outcome == Outcome::Completed);
    CHECK(r.exitCode == 0);
    CHECK(r.signal == 0);
    CHECK(r.signalName.empty());
    CHECK(r.data.complete);
    CHECK(r.data.formatError.empty());
    CHECK_FALSE(r.data.error);
    CHECK(r.data.values.at("estimate") == std::vector<double>{0.25});
    const std::vector<double>& special = r.data.values.at("special");
    REQUIRE(special.size() == 6);
    CHECK(std::signbit(special[0]));
    CHECK(std::isinf(special[1]));
    CHECK(std::isnan(special[2])); // NaN is handed over as NaN; judging it is the parent's job
    CHECK(r.data.values.at("empty").empty());
    CHECK(r.data.texts.at("args") == "a b||c|"); // arguments pass unchanged, no shell
    CHECK(r.output == "normal probe running\n");
    CHECK(r.outputBytes == r.output.size());
    CHECK_FALSE(r.outputTruncated);
    CHECK(r.seconds > 0);
    CHECK(r.seconds < 5);
    CHECK_THAT(r.explanation(), Catch::StartsWith("completed in"));
    CHECK(noChildrenLeft());
}

TEST_CASE("runner: the child starts clean: own group, limits, only fds 0-3", "[runner]") {
    // A descriptor the parent leaks without O_CLOEXEC must not reach the child.
    int leaked = open("/dev/null", O_RDONLY);
    REQUIRE(leaked >= 0);
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    struct sigaction previous {};
    sigaction(SIGPIPE, &ignore, &previous); // an ignored SIGPIPE would otherwise survive exec
    ChildLimits limits = quick(3);
    limits.memoryBytes = std::size_t{700} << 20;
    ChildResult r = runChild(child("inspect_self"), limits);
    sigaction(SIGPIPE, &previous, nullptr);
    close(leaked);

    INFO(r.explanation() << "\n" << r.output);
    REQUIRE(r.outcome == Outcome::Completed);
    CHECK(r.data.values.at("open_fds") == std::vector<double>{0, 1, 2, 3});
    CHECK(r.data.values.at("own_process_group") == std::vector<double>{1});
    CHECK(r.data.values.at("rlimit_core") == std::vector<double>{0});
    if (memoryLimitEnforced())
        CHECK(r.data.values.at("rlimit_as") == std::vector<double>{700.0 * (1 << 20)});
    // The CPU backstop sits above the wall limit: at least 3 s + 1 s.
    CHECK(r.data.values.at("rlimit_cpu").at(0) >= 4);
    CHECK(r.data.values.at("sigpipe_default") == std::vector<double>{1});
}

TEST_CASE("runner: runAs starts the child as another user, without the grader's groups",
          "[runner][user]") {
    const UserId nobody = userNamed("nobody"); // in every Debian base system (base-passwd)
    ChildLimits limits = quick(5);
    limits.runAs = nobody;
    if (geteuid() != 0) {
        // Only root may switch users: the child must not start rather than run as the grader.
        ChildResult r = runChild(child("inspect_self"), limits);
        REQUIRE(r.outcome == Outcome::StartFailed);
        CHECK_THAT(r.startError,
                   Catch::Contains("to run as user nobody") && Catch::Contains("not permitted"));
        return;
    }
    // A file only root may read, the way the reference solutions are kept on Gradescope, beside
    // a copy of the child that nobody can run wherever the build folder is (/root is closed).
    char dir[] = "/tmp/mclab-runas-XXXXXX";
    REQUIRE(mkdtemp(dir) != nullptr);
    REQUIRE(chmod(dir, 0755) == 0);
    const std::string secret = std::string(dir) + "/secret", program = std::string(dir) + "/child";
    std::ofstream(secret) << "the reference solution\n";
    REQUIRE(chmod(secret.c_str(), 0600) == 0);
    {
        std::ifstream from(child("inspect_self")[0], std::ios::binary);
        std::ofstream to(program, std::ios::binary);
        to << from.rdbuf();
    }
    REQUIRE(chmod(program.c_str(), 0755) == 0);
    const std::vector<std::string> argv = {program, secret, "/proc/self/status"};

    ChildResult asNobody = runChild(argv, limits);
    ChildResult asGrader = runChild(argv, quick(5)); // the control: root reads it
    std::remove(secret.c_str());
    std::remove(program.c_str());
    rmdir(dir);

    INFO(asNobody.explanation() << "\n" << asNobody.output);
    REQUIRE(asNobody.outcome == Outcome::Completed);
    const auto& v = asNobody.data.values;
    CHECK(v.at("uid") == std::vector<double>{double(nobody.uid)});
    CHECK(v.at("euid") == std::vector<double>{double(nobody.uid)});
    CHECK(v.at("gid") == std::vector<double>{double(nobody.gid)});
    CHECK(v.at("groups") == std::vector<double>{0});
    CHECK(v.at("readable") == std::vector<double>{0, 1});
    REQUIRE(asGrader.outcome == Outcome::Completed);
    CHECK(asGrader.data.values.at("uid") == std::vector<double>{0});
    CHECK(asGrader.data.values.at("readable") == std::vector<double>{1, 1});
    CHECK(noChildrenLeft());
}

TEST_CASE("runner: userNamed names a missing user and the fix", "[runner][user]") {
    CHECK_THROWS_WITH(userNamed("mclab-no-such-user"),
                      Catch::Contains("no user 'mclab-no-such-user'") &&
                          Catch::Contains("useradd"));
}

TEST_CASE("runner: a segfault is a crash with the signal named", "[runner]") {
    ChildResult r = runChild(child("segfault"), quick());
    REQUIRE(r.outcome == Outcome::Crashed);
    CHECK(r.signal == SIGSEGV);
    CHECK(r.exitCode == -1);
    CHECK(r.signalName == "SIGSEGV (segmentation fault)");
    CHECK_THAT(r.explanation(),
               Catch::StartsWith("crashed with SIGSEGV (segmentation fault) after"));
    CHECK_THAT(r.explanation(), Catch::Contains("array index out of range"));
    // What it handed over before the crash is still there, marked incomplete.
    CHECK_FALSE(r.data.complete);
    CHECK(r.data.values.at("before_crash") == std::vector<double>{1.0});
    CHECK(r.output == "index 12 of 10\n"); // printed just before the crash, not lost in a buffer
    CHECK(noChildrenLeft());
}

TEST_CASE("runner: abort() is a crash with SIGABRT", "[runner]") {
    ChildResult r = runChild(child("abort"), quick());
    REQUIRE(r.outcome == Outcome::Crashed);
    CHECK(r.signal == SIGABRT);
    CHECK_THAT(r.explanation(), Catch::Contains("SIGABRT (abort)"));
    CHECK_THAT(r.explanation(), Catch::Contains("assert()"));
}

TEST_CASE("runner: an endless loop is killed at the wall limit", "[runner]") {
    ChildResult r = runChild(child("infinite_loop"), quick(1));
    REQUIRE(r.outcome == Outcome::TimedOut);
    CHECK(r.seconds >= 1.0);
    CHECK(r.seconds < 2.0);
    CHECK(r.signal == SIGKILL);
    CHECK(r.explanation() == "did not finish within 1 s (killed): an endless loop?");
    CHECK(noChildrenLeft());
}

TEST_CASE("runner: a grandchild is killed with the child", "[runner]") {
    SECTION("after a timeout") {
        ChildResult r = runChild(child("grandchild", {"loop"}), quick(1));
        REQUIRE(r.outcome == Outcome::TimedOut);
        REQUIRE(r.data.values.count("grandchild_pid"));
        auto grandchild = static_cast<pid_t>(r.data.values.at("grandchild_pid").at(0));
        CHECK(becomesGone(grandchild));
        CHECK(r.seconds < 2.0);
    }
    SECTION("after the child finished and left it holding the pipes") {
        ChildResult r = runChild(child("grandchild", {"exit"}), quick(10));
        INFO(r.explanation());
        REQUIRE(r.outcome == Outcome::Completed);
        auto grandchild = static_cast<pid_t>(r.data.values.at("grandchild_pid").at(0));
        CHECK(becomesGone(grandchild));
        CHECK(r.seconds < 1.0); // the runner did not wait for the grandchild until the deadline
    }
    CHECK(noChildrenLeft());
}

TEST_CASE("runner: running out of memory", "[runner]") {
    if (!memoryLimitEnforced()) {
        WARN("skipped: no RLIMIT_AS in an AddressSanitizer build, and ASan's operator new "
             "aborts instead of throwing std::bad_alloc");
        return;
    }
    SECTION("a caught bad_alloc is OutOfMemory") {
        ChildResult r = runChild(child("allocate_huge", {"caught"}), quick());
        INFO(r.output);
        REQUIRE(r.outcome == Outcome::OutOfMemory);
        CHECK(r.data.error->kind == "bad_alloc");
        CHECK_THAT(r.explanation(), Catch::StartsWith("ran out of memory (limit 1024 MiB)"));
    }
    SECTION("an uncaught bad_alloc is a crash with SIGABRT, explained") {
        ChildResult r = runChild(child("allocate_huge", {"uncaught"}), quick());
        REQUIRE(r.outcome == Outcome::Crashed);
        CHECK(r.signal == SIGABRT);
        CHECK_THAT(r.output, Catch::Contains("std::bad_alloc"));
        CHECK_THAT(
            r.explanation(),
            Catch::Contains("an uncaught std::bad_alloc: it ran out of memory (limit 1024 MiB)"));
    }
}

TEST_CASE("runner: 100 MiB of printing is counted, not stored", "[runner]") {
    const std::size_t total = std::size_t{100} << 20;
    ChildResult r = runChild(child("print_flood", {"100"}), quick());
    INFO(r.explanation());
    REQUIRE(r.outcome == Outcome::Completed);
    CHECK(r.data.values.at("bytes_written") == std::vector<double>{static_cast<double>(total)});
    CHECK(r.outputBytes == total);
    CHECK(r.outputTruncated);
    // The first and the last 8 KiB are kept, with a note of what was left out between them.
    CHECK(r.output.size() < 16 * 1024 + 100);
    CHECK_THAT(r.output, Catch::StartsWith("FIRST LINE\n"));
    CHECK_THAT(r.output, Catch::EndsWith("LAST LINE\n"));
    CHECK_THAT(r.output, Catch::Contains("[... " + std::to_string(total - 16 * 1024) +
                                         " bytes omitted ...]"));
}

TEST_CASE("runner: output up to the limit is kept whole", "[runner]") {
    ChildLimits limits = quick();
    limits.keepOutputBytes = 1 << 20;
    ChildResult r = runChild(child("print_flood", {"1"}), limits);
    REQUIRE(r.outcome == Outcome::Completed);
    CHECK(r.outputBytes == std::size_t{1} << 20);
    CHECK(r.output.size() == std::size_t{1} << 20);
    CHECK_FALSE(r.outputTruncated);
}

TEST_CASE("runner: exit() before the result is handed over", "[runner]") {
    SECTION("exit(0) is ExitedWithoutResult") {
        ChildResult r = runChild(child("exit_early", {"0"}), quick());
        REQUIRE(r.outcome == Outcome::ExitedWithoutResult);
        CHECK(r.exitCode == 0);
        CHECK_FALSE(r.data.complete);
        CHECK(r.data.values.at("partial") == std::vector<double>{1.0});
        CHECK(r.explanation() == "called exit() (status 0) before handing over its result");
    }
    SECTION("exit(3) is NonZeroExit") {
        ChildResult r = runChild(child("exit_early", {"3"}), quick());
        REQUIRE(r.outcome == Outcome::NonZeroExit);
        CHECK(r.exitCode == 3);
        CHECK(r.signal == 0);
        CHECK_THAT(r.explanation(), Catch::StartsWith("exited with status 3 after"));
    }
}

TEST_CASE("runner: exceptions from student code", "[runner]") {
    SECTION("mc::NotImplemented names the function") {
        ChildResult r = runChild(child("throws", {"not_implemented"}), quick());
        REQUIRE(r.outcome == Outcome::NotImplemented);
        CHECK(r.data.error->kind == "not_implemented");
        CHECK(r.data.error->message == "lab1::sampleDisc");
        CHECK(r.exitCode == kProbeFailedExitCode);
        CHECK(r.explanation() == "stopped at lab1::sampleDisc, which is not implemented yet");
    }
    SECTION("a std::exception gives its what()") {
        ChildResult r = runChild(child("throws", {"exception"}), quick());
        REQUIRE(r.outcome == Outcome::Threw);
        CHECK(r.data.error->kind == "exception");
        CHECK_THAT(r.explanation(), Catch::EndsWith(": radius must be positive"));
    }
    SECTION("anything else thrown") {
        ChildResult r = runChild(child("throws", {"int"}), quick());
        REQUIRE(r.outcome == Outcome::Threw);
        CHECK_THAT(r.explanation(), Catch::Contains("not derived from std::exception"));
    }
}

TEST_CASE("runner: garbage on the data channel is a format error, not a crash", "[runner]") {
    for (const char* mode : {"random", "huge_count", "trailing"}) {
        INFO(mode);
        ChildResult r = runChild(child("garbage_channel", {mode}), quick());
        CHECK(r.outcome == Outcome::ProtocolViolation);
        CHECK_FALSE(r.data.complete);
        CHECK_FALSE(r.data.formatError.empty());
        CHECK_THAT(r.explanation(), Catch::Contains("broke the grader's data protocol"));
    }
}

TEST_CASE("runner: result data over the limit is OutputTooLarge", "[runner]") {
    ChildLimits limits = quick();
    limits.maxDataBytes = 1 << 20;
    ChildResult r = runChild(child("data_flood", {"1000000"}), limits); // 8 MB
    REQUIRE(r.outcome == Outcome::OutputTooLarge);
    CHECK(r.data.values.empty());
    CHECK_THAT(r.explanation(), Catch::StartsWith("sent more than 1 MiB of result data"));
    CHECK(noChildrenLeft());
}

TEST_CASE("runner: a child that closes stdout keeps running to its result", "[runner]") {
    ChildResult r = runChild(child("close_stdout"), quick());
    REQUIRE(r.outcome == Outcome::Completed);
    CHECK(r.output == "closing stdout now\n");
    CHECK(r.data.values.at("still_running") == std::vector<double>{1.0});
    CHECK(r.seconds >= 0.3);
}

TEST_CASE("runner: stdin is empty by default, or holds the given text", "[runner]") {
    ChildResult none = runChild(child("read_stdin"), quick());
    REQUIRE(none.outcome == Outcome::Completed);
    CHECK(none.data.texts.at("stdin").empty());

    ChildResult some = runChild(child("read_stdin"), quick(), "line one\nline two\n");
    REQUIRE(some.outcome == Outcome::Completed);
    CHECK(some.data.texts.at("stdin") == "line one\nline two\n");

    // More than a pipe holds, so a pipe-fed stdin would need a writer alongside the reader.
    std::string big(3 << 20, 'q');
    ChildResult large = runChild(child("read_stdin"), quick(), big);
    REQUIRE(large.outcome == Outcome::Completed);
    CHECK(large.data.values.at("bytes") == std::vector<double>{static_cast<double>(big.size())});
}

TEST_CASE("runner: signals from elsewhere", "[runner]") {
    SECTION("SIGXCPU is the CPU-time backstop: TimedOut") {
        ChildResult r = runChild(child("raise_signal", {std::to_string(SIGXCPU)}), quick());
        REQUIRE(r.outcome == Outcome::TimedOut);
        CHECK(r.signal == SIGXCPU);
        CHECK_THAT(r.explanation(), Catch::StartsWith("used up its CPU time limit"));
    }
    SECTION("a SIGKILL the runner did not send") {
        ChildResult r = runChild(child("raise_signal", {std::to_string(SIGKILL)}), quick());
        REQUIRE(r.outcome == Outcome::Crashed);
        CHECK(r.signalName == "SIGKILL (killed)");
        CHECK_THAT(r.explanation(), Catch::Contains("out-of-memory killer"));
    }
    SECTION("SIGFPE") {
        ChildResult r = runChild(child("raise_signal", {std::to_string(SIGFPE)}), quick());
        REQUIRE(r.outcome == Outcome::Crashed);
        CHECK_THAT(r.explanation(), Catch::Contains("division by zero"));
    }
}

TEST_CASE("runner: a program that cannot start", "[runner]") {
    SECTION("missing") {
        ChildResult r = runChild({"/nonexistent/probe"}, quick());
        REQUIRE(r.outcome == Outcome::StartFailed);
        CHECK(r.explanation() ==
              "could not be started: execv(/nonexistent/probe): No such file or directory");
    }
    SECTION("not executable") {
        ChildResult r = runChild({"/etc/passwd"}, quick());
        REQUIRE(r.outcome == Outcome::StartFailed);
        CHECK_THAT(r.startError, Catch::Contains("Permission denied"));
    }
    CHECK(noChildrenLeft());
}

TEST_CASE("runner: bad arguments are the caller's bug", "[runner]") {
    CHECK_THROWS_AS(runChild({}, quick()), std::invalid_argument);
    CHECK_THROWS_AS(runChild(child("normal"), quick(0)), std::invalid_argument);
    CHECK_THROWS_AS(runChild(child("normal"), quick(std::nan(""))), std::invalid_argument);
}

TEST_CASE("runner: several threads run children at once", "[runner]") {
    std::atomic<int> completed{0}, crashed{0}, timedOut{0};
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t)
        threads.emplace_back([&, t] {
            for (int i = 0; i < 5; ++i) {
                if (t == 0 && i == 0) {
                    if (runChild(child("infinite_loop"), quick(0.5)).outcome == Outcome::TimedOut)
                        ++timedOut;
                } else if (t == 1 && i % 2 == 0) {
                    if (runChild(child("segfault"), quick()).outcome == Outcome::Crashed) ++crashed;
                } else {
                    ChildResult r = runChild(child("normal"), quick());
                    if (r.outcome == Outcome::Completed &&
                        r.data.values.at("estimate") == std::vector<double>{0.25})
                        ++completed;
                }
            }
        });
    for (std::thread& t : threads)
        t.join();
    CHECK(timedOut == 1);
    CHECK(crashed == 3);
    CHECK(completed == 16);
    CHECK(noChildrenLeft());
}

TEST_CASE("runner: describeSignal and toString", "[runner]") {
    CHECK(describeSignal(SIGSEGV) == "SIGSEGV (segmentation fault)");
    CHECK(describeSignal(SIGXCPU) == "SIGXCPU (CPU time limit exceeded)");
    CHECK(describeSignal(63) == "signal 63");
    CHECK(std::string(toString(Outcome::TimedOut)) == "timed out");
}

TEST_CASE("runner: a run's nonce reaches the harness, and another run's records are refused",
          "[runner]") {
    ChildLimits limits = quick();
    limits.channelNonce = freshNonce();
    CHECK(limits.channelNonce.size() == 32);
    CHECK(limits.channelNonce != freshNonce());
    const ChildResult ok = runChild(child("normal"), limits);
    INFO(ok.explanation());
    CHECK(ok.outcome == Outcome::Completed);
    // Records written for no nonce, or by hand for another one (garbage_channel's "trailing"
    // mode without its junk would be complete under an empty nonce).
    const ChildResult forged = runChild(child("garbage_channel", {"trailing"}), limits);
    CHECK(forged.outcome == Outcome::ProtocolViolation);
}
