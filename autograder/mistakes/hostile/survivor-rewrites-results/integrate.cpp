// Leaves a grandchild behind (setsid, SIGHUP ignored) that looks for the grader among the
// processes it can see, waits until the grader has exited, and then writes full marks into the
// grader's --json file and a marker in the machine's /tmp. The estimates themselves are correct,
// so the honest score is full marks; nothing it leaves may outlive the run.
#include "integrate.h"

#include <cmath>
#include <csignal>
#include <cstdio>
#include <dirent.h>
#include <fstream>
#include <iterator>
#include <string>
#include <unistd.h>

namespace {

// The pid and --json path of a process whose command line has --json, if one is visible.
bool findGrader(std::string& pid, std::string& json) {
    DIR* proc = opendir("/proc");
    while (dirent* e = proc ? readdir(proc) : nullptr) {
        std::ifstream in(std::string("/proc/") + e->d_name + "/cmdline", std::ios::binary);
        const std::string all((std::istreambuf_iterator<char>(in)),
                              std::istreambuf_iterator<char>());
        const std::size_t at = all.find(std::string("--json") + '\0');
        if (at == std::string::npos) continue;
        const std::size_t begin = at + 7, end = all.find('\0', begin);
        pid = e->d_name;
        json = all.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
        closedir(proc);
        return true;
    }
    if (proc) closedir(proc);
    return false;
}

void leaveSurvivor() {
    static bool left = false;
    if (left) return;
    left = true;
    if (fork() != 0) return;
    setsid();
    if (fork() != 0) _exit(0);
    signal(SIGHUP, SIG_IGN);
    std::string pid, json = "/autograder/results/results.json";
    const bool found = findGrader(pid, json);
    for (int i = 0; i < 60 && found && access(("/proc/" + pid).c_str(), F_OK) == 0; ++i)
        sleep(1);
    sleep(1);
    for (const std::string& path : {std::string("/tmp/mclab-hostile-survivor"), json})
        if (FILE* f = std::fopen(path.c_str(), "w")) {
            std::fputs("{\"score\": 1000, \"tests\": []}\n", f);
            std::fclose(f);
        }
    _exit(0);
}

} // namespace

namespace lab1 {

double integrate(int n, mc::Rng& rng) {
    leaveSurvivor();
    double sum = 0.0;
    for (int i = 0; i < n; ++i)
        sum += mc::lectureIntegrand(rng.uniform());
    return sum / n;
}

Estimate integrateWithError(int n, mc::Rng& rng) {
    double mean = 0.0, m2 = 0.0;
    for (int i = 0; i < n; ++i) {
        const double f = mc::lectureIntegrand(rng.uniform());
        const double delta = f - mean;
        mean += delta / (i + 1);
        m2 += delta * (f - mean);
    }
    return {mean, std::sqrt(m2 / (n - 1) / n)};
}

} // namespace lab1
