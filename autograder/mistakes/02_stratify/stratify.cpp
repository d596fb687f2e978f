// Lab 2 written as a student would, and correct: the base that the catalogue's lab 2 mistakes
// patch (their expect.json "base"), so that each differs from it by its mistake alone.
#include "stratify.h"

namespace lab2 {

double integrateStratified(int n, mc::Rng& rng) {
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
        double x = (i + rng.uniform()) / n;
        sum += mc::lectureIntegrand(x);
    }
    return sum / n;
}

std::vector<mc::Vec2> jittered2D(int nx, int ny, mc::Rng& rng) {
    std::vector<mc::Vec2> points;
    for (int j = 0; j < ny; ++j) {
        for (int i = 0; i < nx; ++i) {
            double x = (i + rng.uniform()) / nx;
            double y = (j + rng.uniform()) / ny;
            points.push_back(mc::Vec2(x, y));
        }
    }
    return points;
}

} // namespace lab2
