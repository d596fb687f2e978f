// Lab 2: write the two functions below. Their contracts are in stratify.h.
#include "stratify.h"

#include "mc/not_implemented.h"

namespace lab2 {

double integrateStratified(int n, mc::Rng& rng) {
    // TODO: for each stratum i in [0, n), one point x = (i + u) / n with its own u = rng.uniform();
    // return the average of mc::lectureIntegrand(x).
    (void)n;
    (void)rng;
    throw mc::NotImplemented("lab2::integrateStratified");
}

std::vector<mc::Vec2> jittered2D(int nx, int ny, mc::Rng& rng) {
    // TODO: one point per cell (i, j), i < nx along x and j < ny along y, jittered in its cell.
    (void)nx;
    (void)ny;
    (void)rng;
    throw mc::NotImplemented("lab2::jittered2D");
}

} // namespace lab2
