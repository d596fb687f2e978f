#include "sandbox.h"

#include "child_process.h"

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <pwd.h>
#include <sstream>
#include <stdexcept>
#include <sys/stat.h>
#include <thread>
#include <unistd.h>

namespace mc::grade {

namespace fs = std::filesystem;

namespace {

std::string findBwrap() {
    for (const char* p : {"/usr/bin/bwrap", "/usr/local/bin/bwrap", "/bin/bwrap"})
        if (access(p, X_OK) == 0) return p;
    return "";
}

// The top-level entries of / that are links into /usr on a merged-/usr system (Debian 12+,
// Ubuntu, Fedora) or folders of their own on an older one.
const char* const kSystemEntries[] = {"/usr",   "/bin",   "/sbin",  "/lib",
                                      "/lib32", "/lib64", "/libx32"};
// What the compiler and the dynamic loader read from /etc. /etc/alternatives holds the links
// behind /usr/bin/c++ and friends.
const char* const kEtcEntries[] = {"/etc/alternatives", "/etc/ld.so.cache", "/etc/ld.so.conf",
                                   "/etc/ld.so.conf.d"};

std::string readFile(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

bool writeFile(const std::string& path, const std::string& text) {
    const int fd = open(path.c_str(), O_WRONLY | O_CLOEXEC);
    if (fd < 0) return false;
    const bool ok = write(fd, text.data(), text.size()) == ssize_t(text.size());
    close(fd);
    return ok;
}

struct CgroupMount {
    std::string mountPoint; ///< where the hierarchy is mounted
    std::string ownPath;    ///< this process's cgroup within it
};

// This process's cgroup in the v2 hierarchy ("" controller) or in the v1 hierarchy of
// `controller`, from /proc/self/mountinfo and /proc/self/cgroup.
bool findCgroup(const std::string& controller, CgroupMount& out) {
    std::ifstream mounts("/proc/self/mountinfo");
    std::string line;
    while (std::getline(mounts, line)) {
        // ... mount-point ... - fstype source super-options
        const auto dash = line.find(" - ");
        if (dash == std::string::npos) continue;
        std::istringstream head(line.substr(0, dash)), tail(line.substr(dash + 3));
        std::string id, parent, devno, root, point, fstype, source, options;
        head >> id >> parent >> devno >> root >> point;
        tail >> fstype >> source >> options;
        const bool v2 = controller.empty() && fstype == "cgroup2";
        bool v1 = false;
        if (!controller.empty() && fstype == "cgroup") {
            std::istringstream opts(options);
            for (std::string o; std::getline(opts, o, ',');)
                v1 = v1 || o == controller;
        }
        if (!v2 && !v1) continue;
        std::ifstream self("/proc/self/cgroup");
        for (std::string entry; std::getline(self, entry);) {
            // hierarchy-id:controllers:path
            const auto a = entry.find(':'), b = entry.find(':', a + 1);
            if (a == std::string::npos || b == std::string::npos) continue;
            const std::string controllers = entry.substr(a + 1, b - a - 1);
            bool match = v2 ? controllers.empty() : false;
            std::istringstream names(controllers);
            for (std::string n; !v2 && std::getline(names, n, ',');)
                match = match || n == controller;
            if (!match) continue;
            out.mountPoint = point;
            out.ownPath = entry.substr(b + 1);
            return true;
        }
    }
    return false;
}

std::string uniqueName() {
    static std::atomic<unsigned> counter{0};
    return "mclab-run-" + std::to_string(getpid()) + "-" + std::to_string(counter++);
}

} // namespace

// ---------------------------------------------------------------------------------------------

std::string SandboxSupport::describe() const {
    if (!namespaces)
        return "no sandbox (" + problem +
               "): student code runs with the grader's view of the files, network and processes, "
               "under per-process limits only (time, memory, file size)";
    if (!cgroups)
        return "sandbox without a cgroup (" + problem +
               "): memory is limited per process, not for the process tree as a whole";
    return "sandbox: private files, processes and network; memory and processes limited for "
           "the whole tree";
}

const SandboxSupport& sandboxSupport(unsigned probeUid, unsigned probeGid) {
    static std::once_flag once;
    static SandboxSupport support;
    std::call_once(once, [&] {
        support.bwrap = findBwrap();
        if (support.bwrap.empty()) {
            support.problem = "bubblewrap (bwrap) is not installed";
            return;
        }
        ChildLimits limits;
        limits.wallSeconds = 20;
        limits.memoryBytes = 0;
        if (geteuid() == 0) limits.runAs = UserId{probeUid, probeGid, "a sandbox user", ""};
        SandboxSpec spec;
        std::vector<std::string> argv = sandboxedArgv(support, spec, {"/usr/bin/true"});
        const ChildResult r = runChild(argv, limits);
        support.namespaces =
            r.outcome == ChildResult::Outcome::ExitedWithoutResult && r.exitCode == 0;
        if (!support.namespaces) {
            std::string why = r.output.substr(0, r.output.find('\n'));
            if (why.empty()) why = r.explanation();
            support.problem = "bubblewrap cannot make a sandbox here: " + why;
            return;
        }
        std::string problem;
        support.cgroups = RunCgroup::create(std::size_t{64} << 20, 8, problem) != nullptr;
        if (!support.cgroups) support.problem = problem;
    });
    return support;
}

std::vector<std::string> sandboxedArgv(const SandboxSupport& support, const SandboxSpec& spec,
                                       const std::vector<std::string>& argv) {
    std::vector<std::string> out = {support.bwrap, "--unshare-all", "--die-with-parent",
                                    "--new-session"};
    std::error_code ec;
    for (const char* entry : kSystemEntries) {
        const fs::path p(entry);
        if (fs::is_symlink(p, ec))
            out.insert(out.end(), {"--symlink", fs::read_symlink(p, ec).string(), entry});
        else if (fs::is_directory(p, ec))
            out.insert(out.end(), {"--ro-bind", entry, entry});
    }
    for (const char* entry : kEtcEntries)
        out.insert(out.end(), {"--ro-bind-try", entry, entry});
    out.insert(out.end(), {"--proc", "/proc", "--dev", "/dev"});
    const std::string tmpBytes = std::to_string(spec.tmpBytes);
    out.insert(out.end(),
               {"--size", tmpBytes, "--tmpfs", "/tmp", "--size", tmpBytes, "--tmpfs", "/dev/shm"});
    for (const std::string& p : spec.readOnly)
        out.insert(out.end(), {"--ro-bind", p, p});
    if (!spec.writable.empty()) out.insert(out.end(), {"--bind", spec.writable, spec.writable});
    out.insert(out.end(), {"--chdir", spec.workingDir, "--"});
    out.insert(out.end(), argv.begin(), argv.end());
    return out;
}

// ---------------------------------------------------------------------------------------------

std::unique_ptr<RunCgroup> RunCgroup::create(std::size_t memoryBytes, unsigned maxProcesses,
                                             std::string& problem) {
    std::unique_ptr<RunCgroup> group(new RunCgroup());
    const std::string name = uniqueName();
    auto open = [&](const std::string& dir) {
        const int fd = ::open((dir + "/cgroup.procs").c_str(), O_WRONLY | O_CLOEXEC);
        if (fd >= 0) group->procsFds_.push_back(fd);
        return fd >= 0;
    };
    CgroupMount m;
    if (findCgroup("", m)) {
        // cgroup v2: usable only where the memory and pids controllers are delegated to our
        // cgroup (a systemd unit with Delegate=yes, a container's root).
        const std::string dir = m.mountPoint + m.ownPath + "/" + name;
        if (mkdir(dir.c_str(), 0700) == 0) {
            group->dirs_.push_back(dir);
            group->v2_ = true;
            if (writeFile(dir + "/memory.max", std::to_string(memoryBytes)) &&
                writeFile(dir + "/pids.max", std::to_string(maxProcesses)) && open(dir)) {
                writeFile(dir + "/memory.swap.max", "0");
                group->cpuDir_ = dir;
                return group;
            }
            group.reset(new RunCgroup()); // the destructor of the old one removes the folder
        }
    }
    // cgroup v1: one folder in each of the memory and the pids hierarchies.
    CgroupMount memory, pids;
    if (!findCgroup("memory", memory) || !findCgroup("pids", pids)) {
        problem = "no cgroup with the memory and pids controllers is available to the grader";
        return nullptr;
    }
    const std::string memoryDir = memory.mountPoint + memory.ownPath + "/" + name,
                      pidsDir = pids.mountPoint + pids.ownPath + "/" + name;
    for (const std::string& dir : {memoryDir, pidsDir}) {
        if (mkdir(dir.c_str(), 0700) != 0) {
            problem = "cannot make a cgroup (" + dir + ": " + std::strerror(errno) + ")";
            return nullptr;
        }
        group->dirs_.push_back(dir);
    }
    const std::string bytes = std::to_string(memoryBytes);
    if (!writeFile(memoryDir + "/memory.limit_in_bytes", bytes) ||
        !writeFile(pidsDir + "/pids.max", std::to_string(maxProcesses)) || !open(memoryDir) ||
        !open(pidsDir)) {
        problem = "cannot set the limits of the cgroup " + memoryDir;
        return nullptr;
    }
    writeFile(memoryDir + "/memory.memsw.limit_in_bytes", bytes); // where swap is accounted
    CgroupMount cpu;
    if (findCgroup("cpuacct", cpu)) {
        const std::string cpuDir = cpu.mountPoint + cpu.ownPath + "/" + name;
        if (cpuDir == memoryDir || cpuDir == pidsDir)
            group->cpuDir_ = cpuDir; // mounted together with one of the others
        else if (mkdir(cpuDir.c_str(), 0700) == 0) {
            group->dirs_.push_back(cpuDir);
            if (open(cpuDir)) group->cpuDir_ = cpuDir;
        }
    }
    return group;
}

bool RunCgroup::oomKilled() const {
    if (dirs_.empty()) return false;
    const std::string events =
        readFile(dirs_[0] + (v2_ ? "/memory.events" : "/memory.oom_control"));
    const auto at = events.find("oom_kill ");
    if (at != std::string::npos) return std::atol(events.c_str() + at + 9) > 0;
    return !v2_ && std::atol(readFile(dirs_[0] + "/memory.failcnt").c_str()) > 0;
}

double RunCgroup::cpuSeconds() const {
    if (cpuDir_.empty()) return std::nan("");
    if (v2_) {
        const std::string stat = readFile(cpuDir_ + "/cpu.stat");
        const auto at = stat.find("usage_usec ");
        return at == std::string::npos ? std::nan("") : 1e-6 * std::atof(stat.c_str() + at + 11);
    }
    const std::string usage = readFile(cpuDir_ + "/cpuacct.usage");
    return usage.empty() ? std::nan("") : 1e-9 * std::atof(usage.c_str());
}

void RunCgroup::killAll() {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    for (;;) {
        bool empty = true;
        for (const std::string& dir : dirs_) {
            if (v2_ && writeFile(dir + "/cgroup.kill", "1")) {
                empty = empty && readFile(dir + "/cgroup.procs").empty();
                continue;
            }
            std::istringstream procs(readFile(dir + "/cgroup.procs"));
            for (long pid; procs >> pid;) {
                empty = false;
                if (pid > 0) kill(pid_t(pid), SIGKILL);
            }
        }
        if (empty || std::chrono::steady_clock::now() > until) return;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
}

RunCgroup::~RunCgroup() {
    for (int fd : procsFds_)
        close(fd);
    killAll();
    for (const std::string& dir : dirs_)
        for (int attempt = 0; attempt < 100 && rmdir(dir.c_str()) != 0 && errno == EBUSY; ++attempt)
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
}

unsigned freshSandboxUid() {
    // A range far above the ids that distributions and directory services hand out.
    constexpr unsigned kBase = 1700000000u, kSpan = 100000000u;
    static std::atomic<unsigned> next{kBase + unsigned(getpid()) * 16u % kSpan};
    for (int tries = 0; tries < 1000; ++tries) {
        const unsigned uid = kBase + (next++ - kBase) % kSpan;
        if (!getpwuid(uid)) return uid;
    }
    throw std::runtime_error("no free user id for the sandbox in " + std::to_string(kBase) + "..." +
                             std::to_string(kBase + kSpan));
}

} // namespace mc::grade
