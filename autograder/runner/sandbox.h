// Containment of untrusted programs (student compiles and probe runs) on Linux, with bubblewrap
// (namespaces) and a cgroup per run (limits on the whole process tree).
//
// A sandboxed run sees a private root: /usr (and the /bin, /lib... links into it) and the few
// files of /etc that the toolchain needs, read-only; the paths of SandboxSpec::readOnly,
// read-only; SandboxSpec::writable, read-write; a private /proc, /dev, and size-limited /tmp and
// /dev/shm (tmpfs). It has its own PID, network, IPC, UTS and user namespaces: no network, no
// other process visible (not even the grader's, so not its command line), and when the run ends
// every process in it is killed (bubblewrap's --die-with-parent: the namespace's first process
// dies with the run, and the kernel kills the rest). Nothing it wrote outside `writable`
// survives. It runs as an unprivileged user (ChildLimits::runAs), never as root.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace mc::grade {

/// What one sandboxed run may see and use. Paths are absolute.
struct SandboxSpec {
    std::vector<std::string> readOnly; ///< bound read-only at the same path (files or folders)
    std::string writable;              ///< one folder bound read-write at the same path; "" none
    std::string workingDir = "/tmp";   ///< the program's working directory inside
    std::size_t tmpBytes = std::size_t{64} << 20; ///< size of each of /tmp and /dev/shm
    /// Memory of every process of the run together, tmpfs files included (a cgroup); 0: none.
    std::size_t treeMemoryBytes = std::size_t{2} << 30;
    unsigned maxProcesses = 32;                        ///< processes and threads at once
    std::size_t maxFileBytes = std::size_t{256} << 20; ///< largest file it may write
};

/// What this machine offers, probed once (sandboxSupport()).
struct SandboxSupport {
    std::string bwrap;       ///< bubblewrap's path; "" when it is not installed
    bool namespaces = false; ///< bubblewrap started a sandbox as an unprivileged user here
    bool cgroups = false;    ///< a per-run cgroup with memory and process limits can be made
    std::string problem;     ///< why not, one line, when !namespaces or !cgroups
    bool available() const { return namespaces; }
    /// One line for a warning: which protections are in force and which are missing.
    std::string describe() const;
};

/// Probes the machine the first time it is called (runs bubblewrap once as `probeUid`, an
/// unprivileged user when the grader is root) and returns the same answer after.
const SandboxSupport& sandboxSupport(unsigned probeUid, unsigned probeGid);

/// The bubblewrap command line that runs `argv` inside a sandbox made to `spec`.
std::vector<std::string> sandboxedArgv(const SandboxSupport& support, const SandboxSpec& spec,
                                       const std::vector<std::string>& argv);

/// A cgroup holding one run's processes: its memory and process limits apply to all of them
/// together. cgroup v2 where the controllers are delegated to the grader's cgroup, else v1
/// (memory, pids and, where mounted, cpuacct hierarchies). Removed, after every process in it is
/// killed, on destruction.
class RunCgroup {
public:
    /// nullptr when no cgroup can be made here (`problem` says why).
    static std::unique_ptr<RunCgroup> create(std::size_t memoryBytes, unsigned maxProcesses,
                                             std::string& problem);
    ~RunCgroup();
    RunCgroup(const RunCgroup&) = delete;
    RunCgroup& operator=(const RunCgroup&) = delete;

    /// Descriptors of the cgroup.procs files, open for writing: a child that writes "0" to each
    /// joins the cgroup (async-signal-safe, for use between fork and exec).
    const std::vector<int>& procsFds() const { return procsFds_; }
    /// True when the kernel killed a process of the run for passing the memory limit.
    bool oomKilled() const;
    /// CPU time (user + system) of every process that has been in the cgroup, in seconds;
    /// NaN where the machine does not account it (v1 without the cpuacct hierarchy).
    double cpuSeconds() const;
    /// Kills every process in the cgroup and waits (up to a second) until it is empty.
    void killAll();

private:
    RunCgroup() = default;
    std::vector<std::string> dirs_; ///< one per hierarchy (v2: one), memory's first
    std::string cpuDir_;            ///< where the CPU time is read: v2's folder, or v1 cpuacct's
    std::vector<int> procsFds_;
    bool v2_ = false;
};

/// A user id for a sandbox when the grader runs as root and no --run-as user was named: not in
/// the user database, different for every grader process (so one submission's leftovers cannot
/// act on the next one's files). Throws when none is free.
unsigned freshSandboxUid();

} // namespace mc::grade
