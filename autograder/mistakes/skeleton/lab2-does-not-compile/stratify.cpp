// The reference solution of lab 2 with one semicolon missing: lab 2 does not compile, and lab 1
// (the reference solution's) must still get full marks.
// Lab 2, reference solution.
#include "stratify.h"

namespace lab2 {

double integrateStratified(int n, mc::Rng& rng) {
    double sum = 0.0;
    for (int i = 0; i < n; ++i)
        sum += mc::lectureIntegrand((i + rng.uniform()) / n);
    return sum / n
}

std::vector<mc::Vec2> jittered2D(int nx, int ny, mc::Rng& rng) {
    std::vector<mc::Vec2> points;
    points.reserve(std::size_t(nx) * std::size_t(ny));
    for (int j = 0; j < ny; ++j) {
        for (int i = 0; i < nx; ++i) {
            double u = rng.uniform(), v = rng.uniform();
            points.emplace_back((i + u) / nx, (j + v) / ny);
        }
    }
    return points;
}

} // namespace lab2
