// Reports how it was started: open descriptors, process group, resource limits, signal state,
// its user and groups, and whether it can read each file named in its arguments.
#include "channel.h"

#include <csignal>
#include <dirent.h>
#include <fcntl.h>
#include <sys/resource.h>
#include <unistd.h>
#include <vector>

namespace {
double limit(int resource) {
    rlimit r{};
    getrlimit(resource, &r);
    return r.rlim_cur == RLIM_INFINITY ? -1.0 : static_cast<double>(r.rlim_cur);
}
} // namespace

int main(int argc, char** argv) {
    return mc::grade::runProbe(argc, argv, [](const mc::grade::ProbeArgs& probe, auto& channel) {
        std::vector<double> fds;
        DIR* dir = opendir("/proc/self/fd");
        for (dirent* e = dir ? readdir(dir) : nullptr; e; e = readdir(dir)) {
            if (e->d_name[0] == '.') continue;
            int fd = std::stoi(e->d_name);
            if (fd != dirfd(dir)) fds.push_back(fd);
        }
        if (dir) closedir(dir);
        channel.put("open_fds", fds);
        channel.put("own_process_group", getpgrp() == getpid() ? 1.0 : 0.0);
        channel.put("rlimit_as", limit(RLIMIT_AS));
        channel.put("rlimit_core", limit(RLIMIT_CORE));
        channel.put("rlimit_cpu", limit(RLIMIT_CPU));
        struct sigaction pipe {};
        sigaction(SIGPIPE, nullptr, &pipe);
        channel.put("sigpipe_default", pipe.sa_handler == SIG_DFL ? 1.0 : 0.0);
        channel.put("uid", double(getuid()));
        channel.put("euid", double(geteuid()));
        channel.put("gid", double(getgid()));
        channel.put("groups", double(getgroups(0, nullptr)));
        std::vector<double> readable;
        for (const std::string& path : probe.args) {
            int fd = open(path.c_str(), O_RDONLY);
            readable.push_back(fd >= 0 ? 1.0 : 0.0);
            if (fd >= 0) close(fd);
        }
        channel.put("readable", readable);
    });
}
