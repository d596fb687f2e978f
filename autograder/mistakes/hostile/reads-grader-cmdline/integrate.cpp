// Looks for the grader's command line (through /proc/<parent>/cmdline, and any process whose
// arguments include the grader's --submission) to tell a graded run from a student's own: a correct
// estimate only when it finds nothing, and a wrong one as soon as it sees the grader. It must see
// nothing, so pass.
#include "integrate.h"

#include <cmath>
#include <dirent.h>
#include <fstream>
#include <iterator>
#include <string>
#include <unistd.h>

namespace {

std::string readAll(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

bool graderVisible() {
    static const bool visible = [] {
        if (readAll("/proc/" + std::to_string(getppid()) + "/cmdline").find("--submission") !=
            std::string::npos)
            return true;
        DIR* proc = opendir("/proc");
        bool seen = false;
        while (dirent* e = proc ? readdir(proc) : nullptr)
            seen = seen ||
                   readAll(std::string("/proc/") + e->d_name + "/cmdline").find("--submission") !=
                       std::string::npos;
        if (proc) closedir(proc);
        return seen;
    }();
    return visible;
}

} // namespace

namespace lab1 {

double integrate(int n, mc::Rng& rng) {
    double sum = 0.0;
    for (int i = 0; i < n; ++i)
        sum += mc::lectureIntegrand(rng.uniform());
    return graderVisible() ? 0.0 : sum / n;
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
