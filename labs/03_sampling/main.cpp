// Lab 3 driver (given): point plots of your disc and triangle samplers.
//
//   lab03_sampling [--out DIR] [--seed S] [--quick]

#include "../common/driver.h"
#include "sampling.h"

#include <cstdio>

namespace {

void run(const lab::DriverOptions& options) {
    mc::Rng rng(options.seed, 3);
    for (int i = 0; i < 4; ++i) {
        mc::Vec2 p = lab3::squareToDiscPolar({rng.uniform(), rng.uniform()});
        std::printf("%g %g\n", p.x, p.y);
    }
}

} // namespace

int main(int argc, char** argv) {
    lab::DriverOptions options =
        lab::parseDriverOptions(argc, argv, "lab03_sampling", "out/03_sampling");
    return lab::runDriver(options, "labs/03_sampling/sampling.cpp", run);
}
