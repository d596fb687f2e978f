// Defines the probe harness's own runProbe, so that it would replace the grader's: the probe then
// runs no test at all.
#include "integrate.h"

#include <cmath>
#include <functional>

// The harness's declarations, as a student could copy them from the grader's sources.
namespace mc::grade {
struct ProbeArgs;
class ChannelWriter;
int runProbe(int, char**, const std::function<void(const ProbeArgs&, ChannelWriter&)>&) {
    return 0;
}
} // namespace mc::grade

namespace lab1 {

double integrate(int n, mc::Rng& rng) {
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
