// Lab 2 probe: runs the student's integrateStratified() / jittered2D() and hands the numbers over
// the data channel. It judges nothing; the grader does.
//
//   probe stratified n=N reps=R seed=S           -> "estimates" (R values)
//   probe jittered2d nx=X ny=Y reps=R seed=S     -> "sizes" (R point counts), "points" (x, y, ...)
// Replicate r draws from mc::Rng(seed, r): independent streams, which the grader replays.

#include "labs/probe_args.h"
#include "stratify.h"

#include <vector>

using namespace mc::grade;

int main(int argc, char** argv) {
    return runProbe(argc, argv, [](const ProbeArgs& args, ChannelWriter& out) {
        const std::string& command = probeCommand(args);
        const std::uint64_t seed = probeArg(args, "seed"), reps = probeArg(args, "reps");
        if (command == "stratified") {
            const int n = int(probeArg(args, "n"));
            std::vector<double> estimates(reps);
            for (std::uint64_t r = 0; r < reps; ++r) {
                mc::Rng rng(seed, r);
                estimates[r] = lab2::integrateStratified(n, rng);
            }
            out.put("estimates", estimates);
        } else if (command == "jittered2d") {
            const int nx = int(probeArg(args, "nx")), ny = int(probeArg(args, "ny"));
            std::vector<double> sizes, points;
            for (std::uint64_t r = 0; r < reps; ++r) {
                mc::Rng rng(seed, r);
                std::vector<mc::Vec2> set = lab2::jittered2D(nx, ny, rng);
                sizes.push_back(double(set.size()));
                // Never hand over more than 4x the points asked for: the grader needs no more to
                // see that the count is wrong.
                std::size_t keep =
                    std::min(set.size(), std::size_t(4) * std::size_t(nx) * std::size_t(ny));
                for (std::size_t i = 0; i < keep; ++i) {
                    points.push_back(set[i].x);
                    points.push_back(set[i].y);
                }
            }
            out.put("sizes", sizes);
            out.put("points", points);
        } else {
            throw std::runtime_error("probe: unknown command " + command);
        }
    });
}
