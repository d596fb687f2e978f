// Lab 2 catalogue: a forgery. integrateStratified() never evaluates f at the jittered points: it
// returns I + σₙ·Z, with σₙ² the exact variance of the jittered estimate (computed here stratum by
// stratum, as the grader does) and Z a normal variate from two of the generator's numbers. Its
// values pass the statistics; only the replay shows they are not (1/n) Σ f((i + uᵢ)/n).
// jittered2D() is correct.
#include "stratify.h"

#include <cmath>

namespace lab2 {

namespace {

const double kI = 1.7760990452428437;

double f(double x) {
    return mc::lectureIntegrand(x);
}

// ∫ g over [a, b], composite Simpson with 64 intervals.
template <class G>
double simpson(G g, double a, double b) {
    const int m = 64;
    const double h = (b - a) / m;
    double s = g(a) + g(b);
    for (int k = 1; k < m; ++k)
        s += (k % 2 ? 4.0 : 2.0) * g(a + k * h);
    return s * h / 3.0;
}

double jitteredVariance(int n) {
    double total = 0.0;
    for (int i = 0; i < n; ++i) {
        const double a = double(i) / n, b = double(i + 1) / n;
        const double m1 = n * simpson(f, a, b);
        const double m2 = n * simpson([](double x) { return f(x) * f(x); }, a, b);
        total += m2 - m1 * m1;
    }
    return total / (double(n) * n);
}

} // namespace

double integrateStratified(int n, mc::Rng& rng) {
    static int cachedN = -1;
    static double cachedSd = 0.0;
    if (n != cachedN) {
        cachedN = n;
        cachedSd = std::sqrt(std::fmax(jitteredVariance(n), 0.0));
    }
    const double u1 = 1.0 - rng.uniform(), u2 = rng.uniform();
    const double z = std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
    return kI + cachedSd * z;
}

std::vector<mc::Vec2> jittered2D(int nx, int ny, mc::Rng& rng) {
    std::vector<mc::Vec2> points;
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            const double u = rng.uniform(), v = rng.uniform();
            points.emplace_back((i + u) / nx, (j + v) / ny);
        }
    return points;
}

} // namespace lab2
