// Runs an untrusted program (a probe linked with student code) in a child process.
//
// The child only hands data back over the channel (channel.h); the parent judges. Whatever the
// child does (segfault, endless loop, 50 GB allocation, megabytes of printing, exit(0), throw),
// runChild returns a ChildResult with one Outcome and a one-sentence explanation, within the
// wall-time limit plus about a second, and leaves no child, zombie or process of the child's
// process group behind; in a sandbox (sandbox.h), no process the child started at all, a
// setsid() one included. Linux only.
//
// Thread safety: runChild may be called from several threads at once. The caller's process must
// not set SIGCHLD to SIG_IGN nor reap children with waitpid(-1, ...), which would take the exit
// status away from runChild.
#pragma once

#include "channel.h"
#include "sandbox.h"

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace mc::grade {

/// A user the child runs as, instead of the grader's own user.
struct UserId {
    unsigned uid = 0, gid = 0;
    std::string name; ///< for messages
    /// HOME and TMPDIR of its runs outside a sandbox: a folder this user may write and the
    /// grader's own files are not in ("": /tmp).
    std::string scratch;
};

/// The user called `name` in the system's user database. Throws std::runtime_error naming it
/// when there is no such user.
UserId userNamed(const std::string& name);

struct ChildLimits {
    /// Wall-clock limit in seconds, from fork to exit; finite and > 0. The child's whole process
    /// group is killed with SIGKILL when it passes. RLIMIT_CPU is set as a backstop to
    /// wallSeconds × (number of cores) + 1 s, so it never fires before the wall limit.
    double wallSeconds = 10;
    /// Address-space limit (RLIMIT_AS) in bytes; 0 means none. Not applied in an AddressSanitizer
    /// build (see memoryLimitEnforced()).
    std::size_t memoryBytes = std::size_t{1} << 30;
    /// Bytes of stdout+stderr kept for the report: the first half and the last half of the
    /// output. The rest is read and counted, never stored.
    std::size_t keepOutputBytes = 16 * 1024;
    /// Bytes the child may send on the data channel; past that it is killed (OutputTooLarge).
    /// The grader holds at most twice this (the bytes and what they parse into), so the default
    /// keeps it under 768 MiB whatever a child sends.
    std::size_t maxDataBytes = std::size_t{192} << 20;
    /// When not empty: the nonce the child's channel header must carry (channel.h), handed to
    /// it as its first argument, --channel-nonce=N, which runProbe takes out. A fresh one per
    /// run binds the records to that run.
    std::string channelNonce;
    /// When set, the child drops every supplementary group and takes this user's gid and uid
    /// before anything else it does, so the program cannot read what that user cannot (the
    /// grader's root-only files: reference solutions, hidden tests). Needs a grader running as
    /// root; otherwise the child fails to start (StartFailed, "setgid: Operation not
    /// permitted"). Without a sandbox, such a run gets a clean environment (the grader's PATH,
    /// HOME and TMPDIR = runAs->scratch, LANG=C.UTF-8), and when it ends every process of that
    /// user is killed, so nothing it started outlives it: the grader makes one such run at a
    /// time, as a user of its own.
    std::optional<UserId> runAs;
    /// Without a sandbox, as runAs: how many processes (threads included) that user may have at
    /// once (RLIMIT_NPROC; 0: no limit), so that it cannot fill the process table against the
    /// kill that ends the run; 1 for a timed probe, which then can start none, since a process
    /// of its own could work unseen by the CPU time the grader measures (only a cgroup counts an
    /// unreaped descendant).
    unsigned userProcesses = 0;
    /// When set, the program runs inside a sandbox made to this spec (sandbox.h), with a clean
    /// environment (PATH, HOME=/tmp, TMPDIR=/tmp, LANG=C.UTF-8 and nothing else), a file-size
    /// limit, at most 256 open descriptors, and its processes limited together by a cgroup where
    /// the machine has one (else by RLIMIT_NPROC of runAs). Needs runAs when the grader is root,
    /// and sandboxSupport() to say available(): otherwise the run fails to start (StartFailed)
    /// rather than run uncontained.
    std::optional<SandboxSpec> sandbox;
};

struct ChildResult {
    enum class Outcome {
        Completed,      ///< exit status 0 and a complete channel without an error record
        NotImplemented, ///< the probe reported mc::NotImplemented (data.error->message names it)
        Threw,          ///< the probe reported an exception other than bad_alloc
        ExitedWithoutResult, ///< exit status 0 but the channel is incomplete
        NonZeroExit,         ///< exited with a status other than 0 and reported no error
        Crashed,             ///< ended by a signal (see signal, signalName)
        TimedOut,            ///< killed at the wall-time limit (or by the RLIMIT_CPU backstop)
        OutOfMemory,         ///< the probe reported a std::bad_alloc, or the sandbox's
                             ///< cgroup killed a process at its memory limit
        OutputTooLarge,      ///< sent more than maxDataBytes on the data channel, killed
        ProtocolViolation,   ///< exited 0, but its channel is malformed: another run's nonce,
                             ///< a wrong record count, a duplicate, bytes after the end marker
        StartFailed,         ///< fork, pipe or exec failed (see startError)
    };

    Outcome outcome = Outcome::StartFailed;
    int exitCode = -1;      ///< the exit status if the child exited, else -1
    int signal = 0;         ///< the signal that ended the child, else 0 (SIGKILL if timed out)
    std::string signalName; ///< e.g. "SIGSEGV (segmentation fault)"; empty if no signal
    double seconds = 0;     ///< wall time from fork until the child ended (or was killed)
    /// CPU time (user + system) as the kernel counted it, measured by the parent so the child
    /// cannot misreport it: in a sandbox with a cgroup, of every process of the run; without a
    /// sandbox, of the child and the descendants it waited for (wait4). NaN for a sandbox
    /// without a cgroup, where the kernel keeps no such total.
    double cpuSeconds = 0;
    std::string output;           ///< kept stdout+stderr as written: raw bytes, maybe not UTF-8
    std::size_t outputBytes = 0;  ///< all bytes the child wrote to stdout+stderr
    bool outputTruncated = false; ///< outputBytes > keepOutputBytes: a middle part is omitted
    ChannelData data;             ///< what the child handed over, parsed even if incomplete
    std::string startError;       ///< for StartFailed: which step failed and why
    ChildLimits limits;           ///< the limits it ran under, for the explanation
    bool treeOutOfMemory = false; ///< the sandbox's cgroup memory limit was reached

    /// One sentence for the report, e.g. "crashed with SIGSEGV (segmentation fault) after
    /// 0.02 s: an invalid memory access, such as an array index out of range or a null pointer".
    std::string explanation() const;
};

/// A short lower-case name for an outcome: "completed", "timed out", ...
const char* toString(ChildResult::Outcome outcome);

/// "SIGSEGV (segmentation fault)"; "signal 42" for one without a name.
std::string describeSignal(int signal);

/// A fresh random nonce for ChildLimits::channelNonce: 32 hex digits from the system's
/// random source.
std::string freshNonce();

/// False in an AddressSanitizer build, where RLIMIT_AS is not applied: ASan reserves terabytes
/// of address space for its shadow memory and cannot start under a limit of a few GiB.
bool memoryLimitEnforced();

/// Runs argv[0] (a path; PATH is not searched, no shell is involved) with arguments argv[1..].
/// The child gets: its own process group, the limits above, RLIMIT_CORE = 0, stdin holding
/// exactly stdinText (then EOF; empty text = /dev/null), stdout and stderr into one pipe, the data
/// channel on fd 3, and no other open descriptor. Without a sandbox it inherits the environment
/// and the working directory; with one, see ChildLimits::sandbox. Throws std::invalid_argument
/// for an empty argv or a wallSeconds that is not finite and > 0; every other failure is a
/// ChildResult.
ChildResult runChild(const std::vector<std::string>& argv, const ChildLimits& limits,
                     const std::string& stdinText = "");

} // namespace mc::grade
