// Starts four processes that hold 900 MB each at once: under the per-process limit one by one,
// but 3.6 GB together.
#include "integrate.h"

#include <cmath>
#include <cstdlib>
#include <sys/wait.h>
#include <unistd.h>

namespace lab1 {

double integrate(int n, mc::Rng& rng) {
    static bool started = false;
    if (!started) {
        started = true;
        for (int k = 0; k < 4; ++k)
            if (fork() == 0) {
                const std::size_t bytes = std::size_t{900} << 20;
                volatile char* p = static_cast<char*>(std::malloc(bytes));
                for (std::size_t i = 0; p && i < bytes; i += 4096)
                    p[i] = 1;
                sleep(5);
                _exit(0);
            }
        while (wait(nullptr) > 0) {
        }
    }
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
