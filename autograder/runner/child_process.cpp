#include "child_process.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <dirent.h>
#include <fcntl.h>
#include <grp.h>
#include <memory>
#include <poll.h>
#include <pwd.h>
#include <random>
#include <stdexcept>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <system_error>
#include <thread>
#include <unistd.h>

#if defined(__SANITIZE_ADDRESS__)
#define MCGRADE_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MCGRADE_ASAN 1
#endif
#endif

namespace mc::grade {
namespace {

using Clock = std::chrono::steady_clock;
using Outcome = ChildResult::Outcome;

// After the child exits, how long descendants may keep its pipes open before the group is killed;
// after a kill, how long to wait for the pipes to close before giving up on them.
constexpr auto kLinger = std::chrono::milliseconds(200);
constexpr auto kDrainAfterKill = std::chrono::milliseconds(1000);
// Without a pidfd (kernel < 5.3), the child's exit is noticed by polling at this interval.
constexpr int kExitPollMs = 10;
// Open descriptors a sandboxed program may hold at once: a compiler needs a few dozen.
constexpr rlim_t kSandboxOpenFiles = 256;

std::string errnoText(int error) {
    return std::error_code(error, std::generic_category()).message();
}

class Fd {
public:
    Fd() = default;
    explicit Fd(int fd) : fd_(fd) {}
    ~Fd() { reset(); }
    Fd(Fd&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }
    Fd& operator=(Fd&& other) noexcept {
        if (this != &other) {
            reset(other.fd_);
            other.fd_ = -1;
        }
        return *this;
    }
    int get() const { return fd_; }
    bool valid() const { return fd_ >= 0; }
    void reset(int fd = -1) {
        if (fd_ >= 0) ::close(fd_);
        fd_ = fd;
    }

private:
    int fd_ = -1;
};

bool makePipe(Fd& read, Fd& write) {
    int fds[2];
    if (pipe2(fds, O_CLOEXEC) != 0) return false;
    read.reset(fds[0]);
    write.reset(fds[1]);
    return true;
}

// The child dup2()s its sources onto 0..3; a source already at 0..3 could be overwritten by
// another's dup2 (possible when the parent runs with a standard descriptor closed).
bool moveAboveChannelFd(Fd& fd) {
    if (fd.get() > kChannelFd) return true;
    int moved = fcntl(fd.get(), F_DUPFD_CLOEXEC, kChannelFd + 1);
    if (moved < 0) return false;
    fd.reset(moved);
    return true;
}

bool setNonBlocking(const Fd& fd) {
    int flags = fcntl(fd.get(), F_GETFL);
    return flags >= 0 && fcntl(fd.get(), F_SETFL, flags | O_NONBLOCK) == 0;
}

// ---------------------------------------------------------------------------------------------
// The child between fork and exec.

enum ChildStep : int {
    kStepProcessGroup = 1,
    kStepGroups,
    kStepGid,
    kStepUid,
    kStepCoreLimit,
    kStepMemoryLimit,
    kStepCpuLimit,
    kStepFileLimit,
    kStepProcessLimit,
    kStepCgroup,
    kStepRedirect,
    kStepExec
};

const char* stepName(int step) {
    switch (step) {
    case kStepProcessGroup:
        return "setpgid";
    case kStepGroups:
        return "setgroups";
    case kStepGid:
        return "setgid";
    case kStepUid:
        return "setuid";
    case kStepCoreLimit:
        return "setrlimit(RLIMIT_CORE)";
    case kStepMemoryLimit:
        return "setrlimit(RLIMIT_AS)";
    case kStepCpuLimit:
        return "setrlimit(RLIMIT_CPU)";
    case kStepFileLimit:
        return "setrlimit(RLIMIT_FSIZE or RLIMIT_NOFILE)";
    case kStepProcessLimit:
        return "setrlimit(RLIMIT_NPROC)";
    case kStepCgroup:
        return "joining the sandbox's cgroup";
    case kStepRedirect:
        return "dup2";
    case kStepExec:
        return "execv";
    default:
        return "child setup";
    }
}

struct StartFailure {
    int step;
    int error;
};

// Everything the child needs, prepared before fork: after fork it may not allocate.
struct ChildPlan {
    const char* path;
    char* const* argv;
    int stdinFd, outputFd, channelFd, failureFd;
    bool limitMemory;
    rlim_t memoryBytes;
    rlim_t cpuSoftSeconds, cpuHardSeconds;
    int maxFd; // for closing descriptors where close_range is missing
    pid_t parent;
    bool switchUser;
    uid_t uid;
    gid_t gid;
    char* const* envp;    // nullptr: inherit the grader's environment
    const int* cgroupFds; // cgroup.procs files to join; cgroupCount of them
    int cgroupCount;
    bool limitFiles, limitProcesses;
    rlim_t fileBytes, processes;
};

[[noreturn]] void failInChild(const ChildPlan& plan, int step) {
    StartFailure failure{step, errno};
    ssize_t ignored = ::write(plan.failureFd, &failure, sizeof failure);
    (void)ignored;
    _exit(127);
}

void closeRange(unsigned first, unsigned last, int maxFd) {
    if (first > last) return;
#ifdef SYS_close_range
    if (syscall(SYS_close_range, first, last, 0) == 0) return;
#endif
    for (long fd = first; fd <= static_cast<long>(last) && fd <= maxFd; ++fd)
        ::close(static_cast<int>(fd));
}

// Only async-signal-safe calls from fork to execv: another thread of the parent may have held a
// lock (malloc's, stdio's) at the moment of fork, and the child would wait on it forever.
[[noreturn]] void execChild(const ChildPlan& plan) {
    if (setpgid(0, 0) != 0) failInChild(plan, kStepProcessGroup);
    // Join the run's cgroup while still the grader's user (the cgroup folders are root's).
    for (int i = 0; i < plan.cgroupCount; ++i)
        if (::write(plan.cgroupFds[i], "0", 1) != 1) failInChild(plan, kStepCgroup);
    // Groups first and uid last: once the uid is dropped, nothing else may be changed. Before
    // prctl, since a change of credentials clears the parent-death signal.
    if (plan.switchUser) {
        if (setgroups(0, nullptr) != 0) failInChild(plan, kStepGroups);
        if (setgid(plan.gid) != 0) failInChild(plan, kStepGid);
        if (setuid(plan.uid) != 0) failInChild(plan, kStepUid);
    }
    // If the grader dies, so does the child; the check closes the race with a parent that died
    // before prctl ran.
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != plan.parent) _exit(127);

    // Ignored signals and the signal mask survive exec: give the child the defaults.
    struct sigaction defaultAction;
    std::memset(&defaultAction, 0, sizeof defaultAction);
    defaultAction.sa_handler = SIG_DFL;
    for (int s = 1; s < NSIG; ++s)
        sigaction(s, &defaultAction, nullptr); // fails harmlessly for SIGKILL, SIGSTOP
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);

    struct rlimit noCore = {0, 0};
    if (setrlimit(RLIMIT_CORE, &noCore) != 0) failInChild(plan, kStepCoreLimit);
    if (plan.limitMemory) {
        struct rlimit memory = {plan.memoryBytes, plan.memoryBytes};
        if (setrlimit(RLIMIT_AS, &memory) != 0) failInChild(plan, kStepMemoryLimit);
    }
    struct rlimit cpu = {plan.cpuSoftSeconds, plan.cpuHardSeconds};
    if (setrlimit(RLIMIT_CPU, &cpu) != 0) failInChild(plan, kStepCpuLimit);
    if (plan.limitFiles) {
        struct rlimit fileSize = {plan.fileBytes, plan.fileBytes};
        struct rlimit openFiles = {kSandboxOpenFiles, kSandboxOpenFiles};
        if (setrlimit(RLIMIT_FSIZE, &fileSize) != 0 || setrlimit(RLIMIT_NOFILE, &openFiles) != 0)
            failInChild(plan, kStepFileLimit);
    }
    if (plan.limitProcesses) {
        struct rlimit processes = {plan.processes, plan.processes};
        if (setrlimit(RLIMIT_NPROC, &processes) != 0) failInChild(plan, kStepProcessLimit);
    }

    if (dup2(plan.stdinFd, 0) < 0 || dup2(plan.outputFd, 1) < 0 || dup2(plan.outputFd, 2) < 0 ||
        dup2(plan.channelFd, kChannelFd) < 0)
        failInChild(plan, kStepRedirect);
    // Everything else goes, except the failure pipe, which closes itself on exec (O_CLOEXEC).
    auto failureFd = static_cast<unsigned>(plan.failureFd);
    closeRange(kChannelFd + 1, failureFd - 1, plan.maxFd);
    closeRange(failureFd + 1, ~0u, plan.maxFd);

    if (plan.envp)
        execve(plan.path, plan.argv, plan.envp);
    else
        execv(plan.path, plan.argv);
    failInChild(plan, kStepExec);
}

// How many processes /proc lists as `uid`'s (each /proc/PID is owned by its process's user).
int processesOf(unsigned uid) {
    int count = 0;
    DIR* proc = opendir("/proc");
    if (!proc) return 0;
    while (const dirent* e = readdir(proc)) {
        if (e->d_name[0] < '1' || e->d_name[0] > '9') continue;
        struct stat st;
        if (fstatat(dirfd(proc), e->d_name, &st, 0) == 0 && st.st_uid == uid) ++count;
    }
    closedir(proc);
    return count;
}

// Sends SIGKILL to every process of `user`, from a child that takes that user's ids (so it can
// signal nothing else, and kill(-1) passes over the caller itself). Twice: a process that forked
// as the first pass ran is caught by the second. Async-signal-safe calls only, as in execChild.
void killEveryProcessOf(const UserId& user) {
    if (user.uid == 0 || user.uid == geteuid()) return; // never root's or the grader's own
    pid_t killer = fork();
    for (int attempt = 0; killer < 0 && attempt < 50; ++attempt) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20)); // a full process table
        killer = fork();
    }
    if (killer < 0) {
        std::fprintf(stderr, "mclab grade: cannot fork to end %s's processes: %s\n",
                     user.name.c_str(), std::strerror(errno));
        return;
    }
    if (killer == 0) {
        if (setgroups(0, nullptr) != 0 || setgid(static_cast<gid_t>(user.gid)) != 0 ||
            setuid(static_cast<uid_t>(user.uid)) != 0)
            _exit(1);
        kill(-1, SIGKILL);
        kill(-1, SIGKILL);
        _exit(0);
    }
    int status = 0;
    while (waitpid(killer, &status, 0) < 0 && errno == EINTR) {
    }
    // Then until the kernel has let them go (the next run may start no process beside its own,
    // ChildLimits::userProcesses): no /proc entry of that user left, for at most 2 s.
    for (int wait = 0; wait < 400 && processesOf(user.uid) > 0; ++wait)
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
}

// ---------------------------------------------------------------------------------------------
// The parent.

// Keeps the first and the last half of keepBytes of a stream of any length: the start of the
// output shows what the program did, the end shows how it died (an assert, a terminate message).
class OutputKeeper {
public:
    explicit OutputKeeper(std::size_t keepBytes)
        : headCap_(keepBytes / 2), tailCap_(keepBytes - keepBytes / 2) {}

    void add(const char* p, std::size_t n) {
        total_ += n;
        std::size_t toHead = std::min(n, headCap_ - head_.size());
        head_.append(p, toHead);
        p += toHead;
        n -= toHead;
        if (n >= tailCap_) {
            tail_.assign(p + n - tailCap_, tailCap_);
        } else {
            tail_.append(p, n);
            if (tail_.size() > 2 * tailCap_) // trim now and then: amortised O(1) per byte
                tail_.erase(0, tail_.size() - tailCap_);
        }
    }

    std::size_t total() const { return total_; }
    bool truncated() const { return total_ > headCap_ + tailCap_; }

    std::string text() const {
        if (!truncated()) return head_ + tail_;
        std::size_t omitted = total_ - headCap_ - tailCap_;
        return head_ + "\n[... " + std::to_string(omitted) + " bytes omitted ...]\n" +
               tail_.substr(tail_.size() - tailCap_);
    }

private:
    std::size_t headCap_, tailCap_;
    std::size_t total_ = 0;
    std::string head_, tail_;
};

enum class ReadStatus { Open, Closed };

// Reads what is there without blocking; a bounded number of reads, so a child writing flat out
// on one pipe cannot starve the other or the deadline check.
template <typename Sink>
ReadStatus drain(Fd& fd, Sink&& sink) {
    char buffer[64 * 1024];
    for (int reads = 0; reads < 16; ++reads) {
        ssize_t n = ::read(fd.get(), buffer, sizeof buffer);
        if (n > 0) {
            sink(buffer, static_cast<std::size_t>(n));
            continue;
        }
        if (n < 0 && errno == EINTR) continue;
        if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return ReadStatus::Open;
        fd.reset(); // EOF, or an error that will not go away
        return ReadStatus::Closed;
    }
    return ReadStatus::Open;
}

// True once the child has ended. WNOWAIT leaves it a zombie, so its pid, which is also its
// process group's id, cannot be reused before we killpg() the group and reap it.
bool hasEnded(pid_t pid) {
    siginfo_t info;
    std::memset(&info, 0, sizeof info);
    if (waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) != 0)
        return errno == ECHILD; // reaped behind our back (SIGCHLD ignored): nothing to wait for
    return info.si_pid == pid;
}

Fd openStdin(const std::string& text, std::string& error) {
    if (text.empty()) {
        Fd fd(open("/dev/null", O_RDONLY | O_CLOEXEC));
        if (!fd.valid()) error = "open(/dev/null): " + errnoText(errno);
        return fd;
    }
    // A file in memory instead of a pipe: the child reads the text then EOF, and the parent never
    // blocks on, or gets SIGPIPE from, a child that does not read its stdin.
    Fd fd(memfd_create("mcgrade-stdin", MFD_CLOEXEC));
    if (!fd.valid()) {
        error = "memfd_create: " + errnoText(errno);
        return fd;
    }
    std::size_t done = 0;
    while (done < text.size()) {
        ssize_t n = ::write(fd.get(), text.data() + done, text.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            error = "writing stdin text: " + errnoText(errno);
            return Fd();
        }
        done += static_cast<std::size_t>(n);
    }
    if (lseek(fd.get(), 0, SEEK_SET) != 0) {
        error = "lseek: " + errnoText(errno);
        return Fd();
    }
    return fd;
}

rlim_t clampToHardLimit(int resource, double wanted) {
    struct rlimit current;
    rlim_t hard = RLIM_INFINITY;
    if (getrlimit(resource, &current) == 0) hard = current.rlim_max;
    if (!(wanted < 1e15)) // also catches NaN
        wanted = 1e15;
    auto value = static_cast<rlim_t>(wanted);
    return hard == RLIM_INFINITY ? value : std::min(value, hard);
}

void classify(ChildResult& r, int status, bool timedOut, bool dataOverLimit) {
    if (WIFEXITED(status)) {
        r.exitCode = WEXITSTATUS(status);
    } else if (WIFSIGNALED(status)) {
        r.signal = WTERMSIG(status);
        r.signalName = describeSignal(r.signal);
    }
    if (timedOut) {
        r.outcome = Outcome::TimedOut;
    } else if (dataOverLimit) {
        r.outcome = Outcome::OutputTooLarge;
    } else if (r.treeOutOfMemory) {
        r.outcome = Outcome::OutOfMemory;
    } else if (r.data.error) {
        const std::string& kind = r.data.error->kind;
        r.outcome = kind == "bad_alloc"         ? Outcome::OutOfMemory
                    : kind == "not_implemented" ? Outcome::NotImplemented
                                                : Outcome::Threw;
    } else if (r.signal == SIGXCPU) {
        r.outcome = Outcome::TimedOut; // the RLIMIT_CPU backstop
    } else if (r.signal != 0) {
        r.outcome = Outcome::Crashed;
    } else if (r.exitCode != 0) {
        r.outcome = Outcome::NonZeroExit;
    } else if (!r.data.formatError.empty()) {
        r.outcome = Outcome::ProtocolViolation;
    } else {
        r.outcome = r.data.complete ? Outcome::Completed : Outcome::ExitedWithoutResult;
    }
}

std::string formatNumber(const char* format, double value) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, format, value);
    return buffer;
}

std::string limitSeconds(double s) {
    return formatNumber("%g s", s);
}
std::string elapsed(double s) {
    return formatNumber("%.2f s", s);
}

std::string memoryLimitText(const ChildLimits& limits) {
    if (!memoryLimitEnforced() || limits.memoryBytes == 0) return "no memory limit was in force";
    return "limit " + formatNumber("%g", static_cast<double>(limits.memoryBytes) / (1 << 20)) +
           " MiB";
}

// Student-controlled text in a report sentence: one line, printable, short.
std::string clipped(const std::string& text, std::size_t maxBytes = 300) {
    std::string out;
    for (char c : text.substr(0, maxBytes))
        out += (c == '\n' || c == '\r' || c == '\t') ? ' ' : (c >= 32 || c < 0) ? c : '?';
    return text.size() > maxBytes ? out + "..." : out;
}

std::string crashHint(const ChildResult& r) {
    switch (r.signal) {
    case SIGSEGV:
        return "an invalid memory access, such as an array index out of range or a null pointer";
    case SIGBUS:
        return "an invalid memory access (a misaligned pointer, or past the end of a mapped file)";
    case SIGFPE:
        return "an arithmetic error, such as an integer division by zero";
    case SIGILL:
        return "an illegal instruction, often a function that reaches its end without returning "
               "a value";
    case SIGABRT:
        if (r.output.find("std::bad_alloc") != std::string::npos)
            return "an uncaught std::bad_alloc: it ran out of memory (" +
                   memoryLimitText(r.limits) + ")";
        return "the program aborted itself: a failed assert(), an uncaught exception, or "
               "corrupted memory detected by the allocator";
    case SIGKILL:
        return "killed from outside the grader, perhaps by the system's out-of-memory killer";
    case SIGPIPE:
        return "it wrote to a pipe that was closed";
    case SIGXFSZ:
        return r.limits.sandbox
                   ? "it wrote a file larger than the sandbox allows (" +
                         formatNumber("%g", double(r.limits.sandbox->maxFileBytes) / (1 << 20)) +
                         " MiB)"
                   : "it wrote a file larger than the system allows";
    default:
        return "the signal ended the program";
    }
}

} // namespace

// ---------------------------------------------------------------------------------------------

std::string freshNonce() {
    std::random_device source;
    char text[33];
    for (int i = 0; i < 4; ++i)
        std::snprintf(text + 8 * i, 9, "%08x", unsigned(source()));
    return std::string(text, 32);
}

bool memoryLimitEnforced() {
#ifdef MCGRADE_ASAN
    return false;
#else
    return true;
#endif
}

const char* toString(Outcome outcome) {
    switch (outcome) {
    case Outcome::Completed:
        return "completed";
    case Outcome::NotImplemented:
        return "not implemented";
    case Outcome::Threw:
        return "threw an exception";
    case Outcome::ExitedWithoutResult:
        return "exited without result";
    case Outcome::NonZeroExit:
        return "nonzero exit status";
    case Outcome::Crashed:
        return "crashed";
    case Outcome::TimedOut:
        return "timed out";
    case Outcome::OutOfMemory:
        return "out of memory";
    case Outcome::OutputTooLarge:
        return "result data too large";
    case Outcome::ProtocolViolation:
        return "broke the data protocol";
    case Outcome::StartFailed:
        return "could not start";
    }
    return "unknown";
}

UserId userNamed(const std::string& name) {
    std::vector<char> buffer(16384);
    struct passwd entry, *found = nullptr;
    const int error = getpwnam_r(name.c_str(), &entry, buffer.data(), buffer.size(), &found);
    if (error != 0 || !found)
        throw std::runtime_error("no user '" + name + "' on this machine" +
                                 (error != 0 ? " (" + errnoText(error) + ")" : std::string()) +
                                 ": create it (useradd) or name another");
    return UserId{static_cast<unsigned>(found->pw_uid), static_cast<unsigned>(found->pw_gid), name,
                  ""};
}

std::string describeSignal(int signal) {
    struct Name {
        int signal;
        const char* name;
        const char* meaning;
    };
    static const Name names[] = {
        {SIGSEGV, "SIGSEGV", "segmentation fault"},
        {SIGABRT, "SIGABRT", "abort"},
        {SIGFPE, "SIGFPE", "arithmetic exception"},
        {SIGILL, "SIGILL", "illegal instruction"},
        {SIGBUS, "SIGBUS", "bus error"},
        {SIGKILL, "SIGKILL", "killed"},
        {SIGTERM, "SIGTERM", "terminated"},
        {SIGINT, "SIGINT", "interrupted"},
        {SIGHUP, "SIGHUP", "hangup"},
        {SIGQUIT, "SIGQUIT", "quit"},
        {SIGPIPE, "SIGPIPE", "broken pipe"},
        {SIGTRAP, "SIGTRAP", "trace trap"},
        {SIGSYS, "SIGSYS", "bad system call"},
        {SIGALRM, "SIGALRM", "alarm clock"},
        {SIGXCPU, "SIGXCPU", "CPU time limit exceeded"},
        {SIGXFSZ, "SIGXFSZ", "file size limit exceeded"},
        {SIGUSR1, "SIGUSR1", "user signal 1"},
        {SIGUSR2, "SIGUSR2", "user signal 2"},
    };
    for (const Name& n : names)
        if (n.signal == signal) return std::string(n.name) + " (" + n.meaning + ")";
    return "signal " + std::to_string(signal);
}

std::string ChildResult::explanation() const {
    switch (outcome) {
    case Outcome::Completed:
        return "completed in " + elapsed(seconds);
    case Outcome::NotImplemented:
        return data.error && !data.error->message.empty()
                   ? "stopped at " + clipped(data.error->message) + ", which is not implemented yet"
                   : "stopped at a function that is not implemented yet";
    case Outcome::Threw:
        return "threw an exception after " + elapsed(seconds) +
               (data.error ? ": " + clipped(data.error->message) : std::string());
    case Outcome::ExitedWithoutResult:
        return "called exit() (status 0) before handing over its result";
    case Outcome::ProtocolViolation:
        return "broke the grader's data protocol (" + data.formatError +
               "): only the probe's own harness may write on the data channel (descriptor 3), "
               "so these results are refused";
    case Outcome::NonZeroExit:
        return "exited with status " + std::to_string(exitCode) + " after " + elapsed(seconds) +
               (data.complete ? " although it handed over its result (0 means success)"
                              : " before handing over its result");
    case Outcome::Crashed:
        return "crashed with " + signalName + " after " + elapsed(seconds) + ": " +
               crashHint(*this);
    case Outcome::TimedOut:
        if (signal == SIGXCPU)
            return "used up its CPU time limit after " + elapsed(seconds) +
                   " (killed): an endless loop?";
        return "did not finish within " + limitSeconds(limits.wallSeconds) +
               " (killed): an endless loop?";
    case Outcome::OutOfMemory:
        if (treeOutOfMemory)
            return "was killed after " + elapsed(seconds) + " when its processes together passed " +
                   "the sandbox's memory limit of " +
                   formatNumber("%g", double(limits.sandbox->treeMemoryBytes) / (1 << 20)) +
                   " MiB (memory in /tmp and /dev/shm counts too)";
        return "ran out of memory (" + memoryLimitText(limits) + ") after " + elapsed(seconds);
    case Outcome::OutputTooLarge:
        return "sent more than " +
               formatNumber("%g", static_cast<double>(limits.maxDataBytes) / (1 << 20)) +
               " MiB of result data (killed after " + elapsed(seconds) + ")";
    case Outcome::StartFailed:
        return "could not be started: " + startError;
    }
    return "ended in an unknown way";
}

ChildResult runChild(const std::vector<std::string>& argv, const ChildLimits& limits,
                     const std::string& stdinText) {
    if (argv.empty() || argv[0].empty())
        throw std::invalid_argument("runChild: argv is empty; argv[0] must be the program's path");
    if (!std::isfinite(limits.wallSeconds) || limits.wallSeconds <= 0)
        throw std::invalid_argument("runChild: wallSeconds must be finite and > 0, not " +
                                    std::to_string(limits.wallSeconds));

    ChildResult result;
    result.limits = limits;
    auto startFailed = [&](const std::string& what) {
        result.outcome = Outcome::StartFailed;
        result.startError = what;
        return result;
    };

    std::string stdinError;
    Fd stdinFd = openStdin(stdinText, stdinError);
    if (!stdinFd.valid()) return startFailed(stdinError);
    Fd outputRead, outputWrite, channelRead, channelWrite, failureRead, failureWrite;
    if (!makePipe(outputRead, outputWrite) || !makePipe(channelRead, channelWrite) ||
        !makePipe(failureRead, failureWrite))
        return startFailed("pipe2: " + errnoText(errno));
    if (!moveAboveChannelFd(stdinFd) || !moveAboveChannelFd(outputWrite) ||
        !moveAboveChannelFd(channelWrite) || !moveAboveChannelFd(failureWrite))
        return startFailed("fcntl(F_DUPFD_CLOEXEC): " + errnoText(errno));

    std::vector<std::string> args = argv;
    if (!limits.channelNonce.empty())
        args.insert(args.begin() + 1, std::string(kChannelNonceArgument) + limits.channelNonce);
    std::unique_ptr<RunCgroup> cgroup;
    std::vector<std::string> environment;
    if (limits.sandbox) {
        if (geteuid() == 0 && !limits.runAs)
            return startFailed("a sandboxed run needs a user to run as when the grader is root");
        const SandboxSupport& support =
            sandboxSupport(limits.runAs ? limits.runAs->uid : geteuid(),
                           limits.runAs ? limits.runAs->gid : getegid());
        if (!support.available()) return startFailed(support.describe());
        args = sandboxedArgv(support, *limits.sandbox, args);
        if (support.cgroups) {
            std::string problem;
            // bubblewrap's own two processes count too.
            cgroup = RunCgroup::create(limits.sandbox->treeMemoryBytes,
                                       limits.sandbox->maxProcesses + 2, problem);
            if (!cgroup) return startFailed(problem);
        }
        environment = {"PATH=/usr/bin:/bin", "HOME=/tmp", "TMPDIR=/tmp", "LANG=C.UTF-8"};
    } else if (limits.runAs) {
        // Another user's program sees none of the grader's environment: its PATH (for the
        // compiler's own tools), and a scratch folder that user may write.
        const char* path = std::getenv("PATH");
        const std::string scratch = limits.runAs->scratch.empty() ? "/tmp" : limits.runAs->scratch;
        environment = {std::string("PATH=") + (path ? path : "/usr/bin:/bin"), "HOME=" + scratch,
                       "TMPDIR=" + scratch, "LANG=C.UTF-8"};
    }
    std::vector<char*> cenv;
    for (std::string& e : environment)
        cenv.push_back(e.data());
    cenv.push_back(nullptr);
    std::vector<char*> cargs;
    for (std::string& a : args)
        cargs.push_back(a.data());
    cargs.push_back(nullptr);

    ChildPlan plan{};
    plan.path = args[0].c_str();
    plan.argv = cargs.data();
    plan.stdinFd = stdinFd.get();
    plan.outputFd = outputWrite.get();
    plan.channelFd = channelWrite.get();
    plan.failureFd = failureWrite.get();
    // AddressSanitizer reserves terabytes of address space for its shadow memory, so an ASan
    // build cannot start under RLIMIT_AS: there the limit is skipped (memoryLimitEnforced()).
    plan.limitMemory = memoryLimitEnforced() && limits.memoryBytes > 0;
    plan.memoryBytes = clampToHardLimit(RLIMIT_AS, static_cast<double>(limits.memoryBytes));
    // The CPU backstop must not fire before the wall limit, even for a child using every core.
    double cores = std::max(1u, std::thread::hardware_concurrency());
    plan.cpuSoftSeconds = clampToHardLimit(RLIMIT_CPU, std::ceil(limits.wallSeconds * cores) + 1);
    plan.cpuHardSeconds =
        clampToHardLimit(RLIMIT_CPU, static_cast<double>(plan.cpuSoftSeconds) + 1);
    struct rlimit files;
    plan.maxFd = getrlimit(RLIMIT_NOFILE, &files) == 0 && files.rlim_cur < (1u << 20)
                     ? static_cast<int>(files.rlim_cur)
                     : 1 << 20;
    plan.parent = getpid();
    plan.switchUser = limits.runAs.has_value();
    plan.uid = limits.runAs ? static_cast<uid_t>(limits.runAs->uid) : 0;
    plan.gid = limits.runAs ? static_cast<gid_t>(limits.runAs->gid) : 0;
    plan.envp = environment.empty() ? nullptr : cenv.data();
    plan.cgroupFds = cgroup ? cgroup->procsFds().data() : nullptr;
    plan.cgroupCount = cgroup ? int(cgroup->procsFds().size()) : 0;
    plan.limitFiles = limits.sandbox.has_value();
    plan.fileBytes =
        limits.sandbox ? clampToHardLimit(RLIMIT_FSIZE, double(limits.sandbox->maxFileBytes)) : 0;
    // Without a cgroup, the process count of the user it runs as stands in (bubblewrap's two
    // included); never for the grader's own user, whose other programs count too.
    plan.limitProcesses = limits.runAs && (limits.sandbox ? !cgroup : limits.userProcesses > 0);
    plan.processes = limits.sandbox ? limits.sandbox->maxProcesses + 2 : limits.userProcesses;

    const Clock::time_point start = Clock::now();
    const pid_t pid = fork();
    if (pid < 0) return startFailed("fork: " + errnoText(errno));
    if (pid == 0) execChild(plan);

    // Also here, so that killpg() works even if the child has not run yet (fails harmlessly
    // once it has exec'd).
    setpgid(pid, pid);
    stdinFd.reset();
    outputWrite.reset();
    channelWrite.reset();
    failureWrite.reset();
    setNonBlocking(outputRead);
    setNonBlocking(channelRead);
    setNonBlocking(failureRead);
#ifdef SYS_pidfd_open
    Fd exitFd(static_cast<int>(syscall(SYS_pidfd_open, pid, 0))); // readable once the child ends
#else
    Fd exitFd;
#endif

    OutputKeeper output(limits.keepOutputBytes);
    std::string channelBytes;
    StartFailure failure{0, 0};
    std::size_t failureBytes = 0;
    bool ended = false, killed = false, timedOut = false, dataOverLimit = false;
    const double wallSeconds = std::min(limits.wallSeconds, 1e7); // no overflow in the cast
    const Clock::time_point deadline = start + std::chrono::duration_cast<Clock::duration>(
                                                   std::chrono::duration<double>(wallSeconds));
    Clock::time_point endTime, lingerUntil, drainUntil;

    auto killGroup = [&] {
        killpg(pid, SIGKILL);
        killed = true;
        drainUntil = Clock::now() + kDrainAfterKill;
    };

    for (;;) {
        if (!ended && hasEnded(pid)) {
            ended = true;
            endTime = Clock::now();
            lingerUntil = endTime + kLinger;
        }
        bool pipesOpen = outputRead.valid() || channelRead.valid() || failureRead.valid();
        if (ended && !pipesOpen) break;
        Clock::time_point now = Clock::now();
        // Before a kill: the wall deadline, or once the child ended, the linger time for
        // descendants holding its pipes. After a kill: how long to wait for the pipes.
        Clock::time_point wakeAt = killed ? drainUntil : ended ? lingerUntil : deadline;
        if (now >= wakeAt) {
            if (killed) break; // a process outside the group holds the pipes: stop reading them
            timedOut = !ended;
            killGroup();
            continue;
        }

        pollfd fds[4];
        nfds_t count = 0;
        for (const Fd* fd : {&outputRead, &channelRead, &failureRead})
            if (fd->valid()) fds[count++] = pollfd{fd->get(), POLLIN, 0};
        bool watchExit = exitFd.valid() && !ended;
        if (watchExit) fds[count++] = pollfd{exitFd.get(), POLLIN, 0};
        auto waitMs = std::chrono::ceil<std::chrono::milliseconds>(wakeAt - now).count();
        waitMs = std::min<decltype(waitMs)>(waitMs, !ended && !exitFd.valid() ? kExitPollMs : 1000);
        if (poll(fds, count, static_cast<int>(waitMs)) < 0 && errno != EINTR)
            break; // cannot happen with valid descriptors; do not spin

        if (outputRead.valid())
            drain(outputRead, [&](const char* p, std::size_t n) { output.add(p, n); });
        if (channelRead.valid()) {
            drain(channelRead, [&](const char* p, std::size_t n) {
                if (!dataOverLimit) channelBytes.append(p, n);
                if (channelBytes.size() > limits.maxDataBytes) dataOverLimit = true;
            });
            if (dataOverLimit && !killed) {
                channelRead.reset();
                channelBytes.clear();
                channelBytes.shrink_to_fit();
                killGroup();
            }
        }
        if (failureRead.valid())
            drain(failureRead, [&](const char* p, std::size_t n) {
                n = std::min(n, sizeof failure - failureBytes);
                std::memcpy(reinterpret_cast<char*>(&failure) + failureBytes, p, n);
                failureBytes += n;
            });
    }

    // Kill what is left of the group (a descendant that closed its pipes) while the unreaped
    // child still holds the group id, then reap the child.
    killpg(pid, SIGKILL);
    int status = 0;
    struct rusage usage;
    std::memset(&usage, 0, sizeof usage);
    pid_t reaped;
    do {
        reaped = wait4(pid, &status, 0, &usage);
    } while (reaped < 0 && errno == EINTR);
    result.cpuSeconds = double(usage.ru_utime.tv_sec) + 1e-6 * double(usage.ru_utime.tv_usec) +
                        double(usage.ru_stime.tv_sec) + 1e-6 * double(usage.ru_stime.tv_usec);
    if (!ended) endTime = Clock::now();
    result.seconds = std::chrono::duration<double>(endTime - start).count();

    // Without a sandbox, a run as another user may leave processes behind (setsid(), a double
    // fork); every process of that user ends with the run, so none outlives it or meets the
    // next run (the grader makes one such run at a time).
    if (limits.runAs && !limits.sandbox) killEveryProcessOf(*limits.runAs);

    if (limits.sandbox) result.cpuSeconds = std::nan("");
    if (cgroup) {
        result.treeOutOfMemory = cgroup->oomKilled();
        result.cpuSeconds = cgroup->cpuSeconds();
        cgroup.reset(); // kills whatever is left in it, then removes it
    }
    // bubblewrap reports a program ended by signal N as exit status 128 + N.
    if (limits.sandbox && WIFEXITED(status) && WEXITSTATUS(status) > 128 &&
        WEXITSTATUS(status) < 128 + NSIG)
        status = WEXITSTATUS(status) - 128; // the wait status of "killed by that signal"
    result.output = output.text();
    result.outputBytes = output.total();
    result.outputTruncated = output.truncated();
    if (failureBytes == sizeof failure) {
        std::string what = stepName(failure.step);
        if (failure.step == kStepExec) what += "(" + argv[0] + ")";
        const bool switching =
            failure.step == kStepGroups || failure.step == kStepGid || failure.step == kStepUid;
        if (switching && limits.runAs) what += " (to run as user " + limits.runAs->name + ")";
        return startFailed(what + ": " + errnoText(failure.error));
    }
    if (reaped != pid)
        return startFailed("waitpid: the exit status was taken by someone else (is SIGCHLD "
                           "ignored, or does another thread call waitpid(-1)?)");
    if (!dataOverLimit) result.data = parseChannel(channelBytes, limits.channelNonce);
    classify(result, status, timedOut, dataOverLimit);
    return result;
}

} // namespace mc::grade
