// Lab 7 probe: runs the student's power heuristic, light sampling and path tracers at the cases
// of cases.h and hands the numbers over the data channel. It judges nothing; the grader does.
//
//   probe heuristic                        -> "weights": powerHeuristic at heuristicInputs()
//   probe lights probe=K n=N seed=S        -> "samples": N × kLightSampleValues at lightProbes()[K]
//                                             (sample i from u's of Rng(S, i))
//   probe path family=F case=C strategy=T reps=R seed=S
//                                          -> "estimates": R × RGB of the strategy T (0 bsdf,
//                                             1 nee, 2 mis) at furnaceCases() (F = 0) or
//                                             directCases() (F = 1)[C]; replicate r's camera ray
//                                             from Rng(S, 2r), its path from Rng(S, 2r + 1)
//   probe efficiency scene=NAME reps=R seed=S -> "estimates": for each strategy (0 bsdf, 1 nee,
//                                             2 mis), each of efficiencyRays()'s rays, R
//                                             luminances; "rays": each strategy's rays traced
//   probe render scene=NAME strategy=T width=W spp=S seed=X -> the scene's image (image_test.h)

#include "bsdf.h"
#include "integrators.h"
#include "labs/07_path_tracing/cases.h"
#include "labs/probe_args.h"
#include "labs/probe_render.h"
#include "mc/scene_file.h"
#include "path_tracing.h"

#include <vector>

using namespace mc::grade;
namespace cases = mc::grade::lab7;

namespace {

void append(std::vector<double>& out, const mc::Vec3& v) {
    out.insert(out.end(), {v.x, v.y, v.z});
}

::lab7::Strategy strategyArg(const ProbeArgs& args) {
    const std::uint64_t s = probeArg(args, "strategy");
    if (s > 2) throw std::runtime_error("probe: no such strategy");
    return ::lab7::Strategy(s);
}

void heuristic(ChannelWriter& out) {
    std::vector<double> w;
    for (const auto& [a, b] : cases::heuristicInputs())
        w.push_back(::lab7::powerHeuristic(a, b));
    out.put("weights", w);
}

void lights(const ProbeArgs& args, ChannelWriter& out) {
    const std::uint64_t k = probeArg(args, "probe");
    if (k >= cases::lightProbes().size()) throw std::runtime_error("probe: no such light probe");
    const cases::LightProbe& p = cases::lightProbes()[k];
    const mc::Scene scene = cases::buildScene({p.name, p.scene});
    const ::lab7::LightPower power(scene);
    const mc::SurfacePoint x{p.x, mc::Vec3(0.0), p.n};
    const std::uint64_t n = probeArg(args, "n"), seed = probeArg(args, "seed");
    std::vector<double> v;
    v.reserve(n * cases::kLightSampleValues);
    for (std::uint64_t i = 0; i < n; ++i) {
        mc::Rng rng(seed, i);
        const double uLight = rng.uniform();
        const double u1 = rng.uniform(), u2 = rng.uniform();
        ::lab7::LightSample s;
        const bool ok = ::lab7::sampleLight(scene, power, x, uLight, {u1, u2}, s);
        double pdfAtY = 0.0;
        if (ok && s.light < scene.lights.size())
            pdfAtY = ::lab7::lightPdf(scene, power, p.x, scene.lights[s.light].primitive, s.y);
        v.push_back(ok ? 1.0 : 0.0);
        append(v, s.y.p);
        append(v, s.y.n);
        append(v, s.wi);
        v.push_back(s.distance);
        append(v, s.radiance);
        v.push_back(s.pdf);
        v.push_back(double(s.light));
        v.push_back(pdfAtY);
    }
    out.put("samples", v);
}

void path(const ProbeArgs& args, ChannelWriter& out) {
    const std::uint64_t family = probeArg(args, "family"), index = probeArg(args, "case");
    const std::vector<cases::PathCase>& list =
        family == 0 ? cases::furnaceCases() : cases::directCases();
    if (index >= list.size()) throw std::runtime_error("probe: no such case");
    const cases::PathCase& c = list[index];
    const mc::Scene scene = cases::buildScene(c);
    const ::lab7::LightPower power(scene);
    const ::lab7::PathContext context{&power, c.maxDepth};
    const ::lab7::Strategy strategy = strategyArg(args);
    const std::uint64_t reps = probeArg(args, "reps"), seed = probeArg(args, "seed");
    mc::Tracer tracer(scene);
    std::vector<double> estimates;
    estimates.reserve(3 * reps);
    for (std::uint64_t r : probePicks(args, reps)) {
        mc::Rng rayRng(seed, 2 * r), rng(seed, 2 * r + 1);
        const mc::Ray ray = cases::cameraRay(c, rayRng);
        mc::Vec3 l =
            strategy == ::lab7::Strategy::Bsdf  ? ::lab7::pathTraceBsdf(ray, context, tracer, rng)
            : strategy == ::lab7::Strategy::Nee ? ::lab7::pathTraceNee(ray, context, tracer, rng)
                                                : ::lab7::pathTraceMis(ray, context, tracer, rng);
        append(estimates, l);
    }
    out.put("estimates", estimates);
}

// The efficiency test: at each of efficiencyRays()'s rays, `reps` calls of each strategy (the
// luminance of each estimate), and the rays each strategy traced in all, camera rays included.
void efficiency(const ProbeArgs& args, ChannelWriter& out) {
    const bool veach = probeText(args, "scene") == "lab7_veach";
    const mc::Scene scene = mc::loadScene(std::string(MCLAB_SUITE_ROOT) + "/scenes/" +
                                          (veach ? "lab7_veach" : "lab7_cornell") + ".json");
    const ::lab7::LightPower power(scene);
    const ::lab7::PathContext context{&power, scene.render.maxDepth};
    const std::vector<mc::Ray> rays = cases::efficiencyRays(scene, veach);
    const std::uint64_t reps = probeArg(args, "reps"), seed = probeArg(args, "seed");
    std::vector<double> estimates, rayCounts;
    estimates.reserve(3 * rays.size() * reps);
    for (std::uint64_t s = 0; s < 3; ++s) {
        mc::Tracer tracer(scene);
        for (std::size_t i = 0; i < rays.size(); ++i)
            for (std::uint64_t r = 0; r < reps; ++r) {
                mc::Rng rng(seed, (s * rays.size() + i) * reps + r);
                const mc::Vec3 l = s == 0   ? ::lab7::pathTraceBsdf(rays[i], context, tracer, rng)
                                   : s == 1 ? ::lab7::pathTraceNee(rays[i], context, tracer, rng)
                                            : ::lab7::pathTraceMis(rays[i], context, tracer, rng);
                estimates.push_back(mc::luminance(l));
            }
        rayCounts.push_back(double(tracer.stats().total()));
    }
    out.put("estimates", estimates);
    out.put("rays", rayCounts);
}

} // namespace

int main(int argc, char** argv) {
    return runProbe(argc, argv, [](const ProbeArgs& args, ChannelWriter& out) {
        const std::string& command = probeCommand(args);
        if (command == "heuristic") return heuristic(out);
        if (command == "lights") return lights(args, out);
        if (command == "path") return path(args, out);
        if (command == "efficiency") return efficiency(args, out);
        if (command == "render") {
            return renderSceneForGrading(args, out, [&](const mc::Scene& scene) {
                return ::lab7::makeIntegrator(strategyArg(args), scene, scene.render.maxDepth);
            });
        }
        throw std::runtime_error("probe: unknown command " + command);
    });
}
