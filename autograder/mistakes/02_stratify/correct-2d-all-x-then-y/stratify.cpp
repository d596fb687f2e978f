// Lab 2: write the two functions below. Their contracts are in stratify.h.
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
    std::vector<mc::Vec2> points(nx * ny);
    // All the x jitters first, then all the y jitters.
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i)
            points[j * nx + i].x = (i + rng.uniform()) / nx;
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i)
            points[j * nx + i].y = (j + rng.uniform()) / ny;
    return points;
}

} // namespace lab2
