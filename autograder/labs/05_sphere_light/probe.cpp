// Lab 5 probe: runs the student's estimators and cone helpers at the inputs of cases.h and hands
// the results over the data channel. It judges nothing; the grader does.
//
//   probe direct case=C strategy=naive|area|cone samples=N reps=R seed=S
//       -> "estimates" (R × RGB); replicate r draws from mc::Rng(seed, r)
//   (direct and cone take "pick=i,j,...": only those replicates or inputs, for the grader's
//   replay in a fresh process)
//   probe cone cos=I n=N seed=S   -> "directions" (N × xyz) of squareToCone at coneCosines()[I]
//   probe cone_pdf                -> "pdf": conePdf at each of coneCosines()
//   probe cos_max                 -> "cos": coneCosThetaMax at each of precisionInputs()
//   probe render scene=NAME strategy=TAG samples=N width=W spp=S seed=X
//       -> the image of scenes/NAME.json at W pixels wide through the lab's given integrator

#include "integrators.h"
#include "labs/05_sphere_light/cases.h"
#include "labs/probe_args.h"
#include "labs/probe_render.h"
#include "mc/render.h"
#include "mc/scene.h"
#include "sphere_light.h"

#include <algorithm>
#include <cmath>
#include <vector>

using namespace mc::grade;
using namespace mc::grade::lab5cases;

namespace {

lab5::Strategy strategyOf(const ProbeArgs& args) {
    const std::string s = probeText(args, "strategy");
    for (lab5::Strategy k : {lab5::Strategy::Naive, lab5::Strategy::Area, lab5::Strategy::Cone})
        if (s == lab5::strategyTag(k)) return k;
    throw std::runtime_error("probe: unknown strategy " + s);
}

mc::Scene buildScene(const ProbeCase& c) {
    mc::Scene scene;
    scene.materials.push_back(mc::Material{"receiver", c.albedo});
    double reach = 1.0;
    for (const SphereLightSpec& l : c.lights) {
        scene.makeLight(scene.add(mc::Sphere{l.centre, l.radius}, mc::kNone), l.radiance);
        reach = std::fmax(reach, glm::length(l.centre - c.x) + l.radius);
    }
    if (c.quadLight)
        scene.makeLight(scene.add(mc::Quad{c.x + mc::Vec3(1.0, -0.5, 1.5), mc::Vec3(0, 1, 0),
                                           mc::Vec3(1, 0, 0)},
                                  mc::kNone),
                        mc::Vec3(20, 20, 20));
    for (const mc::Quad& q : c.blockers)
        scene.add(q, 0);
    scene.add(mc::squareFacing(c.x, c.n, 4.0 * reach), 0);
    scene.build();
    return scene;
}

void direct(const ProbeArgs& args, ChannelWriter& out) {
    const std::vector<ProbeCase>& cases = allCases();
    const std::uint64_t index = probeArg(args, "case");
    if (index >= cases.size()) throw std::runtime_error("probe: no case " + std::to_string(index));
    const ProbeCase& c = cases[index];
    const lab5::Strategy strategy = strategyOf(args);
    const int samples = int(probeArg(args, "samples"));
    const std::uint64_t seed = probeArg(args, "seed"), reps = probeArg(args, "reps");
    const mc::Scene scene = buildScene(c);
    // The receiving point as the renderer would hand it over: its error bound is that of a
    // computed hit point.
    const mc::SurfacePoint x{c.x, mc::gamma(7) * mc::absVec(c.x), c.n};
    std::vector<double> estimates;
    estimates.reserve(3 * reps);
    mc::Tracer tracer(scene);
    for (std::uint64_t r : probePicks(args, reps)) {
        mc::Rng rng(seed, r);
        mc::Vec3 e(0.0);
        switch (strategy) {
        case lab5::Strategy::Naive:
            e = lab5::sphereLightNaive(x, c.albedo, samples, tracer, rng);
            break;
        case lab5::Strategy::Area:
            e = lab5::sphereLightArea(x, c.albedo, samples, tracer, rng);
            break;
        case lab5::Strategy::Cone:
            e = lab5::sphereLightCone(x, c.albedo, samples, tracer, rng);
            break;
        }
        estimates.insert(estimates.end(), {e.x, e.y, e.z});
    }
    out.put("estimates", estimates);
}

void cone(const ProbeArgs& args, ChannelWriter& out) {
    const std::uint64_t i = probeArg(args, "cos");
    if (i >= coneCosines().size()) throw std::runtime_error("probe: no cone " + std::to_string(i));
    const std::uint64_t n = probeArg(args, "n");
    mc::Rng rng(probeArg(args, "seed"), 7);
    std::vector<mc::Vec2> us(n);
    for (mc::Vec2& u : us) {
        u.x = rng.uniform();
        u.y = rng.uniform();
    }
    std::vector<double> dirs;
    dirs.reserve(3 * n);
    for (std::uint64_t k : probePicks(args, n)) {
        const mc::Vec3 w = lab5::squareToCone(us[k], coneCosines()[i]);
        dirs.insert(dirs.end(), {w.x, w.y, w.z});
    }
    out.put("directions", dirs);
}

void render(const ProbeArgs& args, ChannelWriter& out) {
    renderSceneForGrading(args, out,
                          lab5::makeIntegrator(strategyOf(args), int(probeArg(args, "samples"))));
}

} // namespace

int main(int argc, char** argv) {
    return runProbe(argc, argv, [](const ProbeArgs& args, ChannelWriter& out) {
        const std::string& command = probeCommand(args);
        if (command == "direct") return direct(args, out);
        if (command == "cone") return cone(args, out);
        if (command == "render") return render(args, out);
        if (command == "cone_pdf") {
            std::vector<double> pdf;
            for (double c : coneCosines())
                pdf.push_back(lab5::conePdf(c));
            return out.put("pdf", pdf);
        }
        if (command == "cos_max") {
            std::vector<double> cos;
            for (const SizeInput& in : precisionInputs())
                cos.push_back(lab5::coneCosThetaMax(in.radius, in.distance));
            return out.put("cos", cos);
        }
        throw std::runtime_error("probe: unknown command " + command);
    });
}
