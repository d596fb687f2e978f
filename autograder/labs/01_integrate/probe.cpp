// Lab 1 probe: runs the student's integrate() / integrateWithError() and hands the numbers over
// the data channel. It judges nothing; the grader does.
//
//   probe integrate  n=N reps=R seed=S   -> "estimates" (R values); the grader times the run
//   probe with_error n=N reps=R seed=S   -> "values", "errors" (R each)
//   probe repeat     n=N seed=S          -> "same" (two runs, one seed), "other" (another seed)
// Replicate r draws from mc::Rng(seed, r): independent streams, which the grader replays.

#include "integrate.h"
#include "labs/probe_args.h"

#include <vector>

using namespace mc::grade;

int main(int argc, char** argv) {
    return runProbe(argc, argv, [](const ProbeArgs& args, ChannelWriter& out) {
        const std::string& command = probeCommand(args);
        const int n = int(probeArg(args, "n"));
        const std::uint64_t seed = probeArg(args, "seed");
        if (command == "integrate") {
            const std::uint64_t reps = probeArg(args, "reps");
            std::vector<double> estimates(reps);
            for (std::uint64_t r = 0; r < reps; ++r) {
                mc::Rng rng(seed, r);
                estimates[r] = lab1::integrate(n, rng);
            }
            out.put("estimates", estimates);
        } else if (command == "with_error") {
            const std::uint64_t reps = probeArg(args, "reps");
            std::vector<double> values(reps), errors(reps);
            for (std::uint64_t r = 0; r < reps; ++r) {
                mc::Rng rng(seed, r);
                lab1::Estimate e = lab1::integrateWithError(n, rng);
                values[r] = e.value;
                errors[r] = e.standardError;
            }
            out.put("values", values);
            out.put("errors", errors);
        } else if (command == "repeat") {
            mc::Rng a(seed, 0), b(seed, 0), c(seed + 1, 0);
            double first = lab1::integrate(n, a);
            double second = lab1::integrate(n, b);
            out.put("same", std::vector<double>{first, second});
            out.put("other", lab1::integrate(n, c));
        } else {
            throw std::runtime_error("probe: unknown command " + command);
        }
    });
}
