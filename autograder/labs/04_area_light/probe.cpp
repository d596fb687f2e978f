// Lab 4 probe: runs the student's directLight() at the probe cases of cases.h and hands the
// estimates over the data channel. It judges nothing; the grader does.
//
//   probe direct case=C samples=N reps=R seed=S  -> "estimates" (R × RGB), "shadow_rays" (R: the
//       shadow rays each call traced through the tracer it was given)
//   probe render scene=NAME light_samples=N width=W spp=S seed=X
//       -> the image of scenes/NAME.json at W pixels wide (its aspect kept), through the lab's
//          given integrator (labs/04_area_light/integrators.h), for image_test.h
// Replicate r draws from mc::Rng(seed, r): independent streams. "pick=i,j,..." computes only those
// replicates (the grader's replay in a fresh process).

#include "area_light.h"
#include "integrators.h"
#include "labs/04_area_light/cases.h"
#include "labs/probe_args.h"
#include "labs/probe_render.h"
#include "mc/render.h"
#include "mc/scene.h"

#include <algorithm>
#include <cmath>
#include <vector>

using namespace mc::grade;
using namespace mc::grade::lab4cases;

namespace {

std::uint32_t addLight(mc::Scene& scene, const LightSpec& l) {
    switch (l.kind) {
    case mc::ShapeKind::Quad:
        return scene.add(mc::Quad{l.a, l.b, l.c}, mc::kNone);
    case mc::ShapeKind::Triangle:
        return scene.add(mc::Triangle{l.a, l.b, l.c}, mc::kNone);
    case mc::ShapeKind::Disc:
        return scene.add(mc::Disc{l.a, l.b, l.radius}, mc::kNone);
    case mc::ShapeKind::Sphere:
        break;
    }
    throw std::logic_error("lab 4 probe: no sphere lights in lab 4");
}

mc::Scene buildScene(const ProbeCase& c) {
    mc::Scene scene;
    scene.materials.push_back(mc::Material{"receiver", c.albedo});
    double reach = 0.0;
    for (const LightSpec& l : c.lights) {
        scene.makeLight(addLight(scene, l), l.radiance);
        reach = std::fmax(reach, glm::length(l.a - c.x));
    }
    for (const mc::Quad& q : c.blockers)
        scene.add(q, 0);
    scene.add(mc::squareFacing(c.x, c.n, 4.0 * reach), 0);
    scene.build();
    return scene;
}

void render(const ProbeArgs& args, ChannelWriter& out) {
    const int lightSamples = int(probeArg(args, "light_samples"));
    renderSceneForGrading(args, out, lab4::makeIntegrator(lab4::Strategy::LightArea, lightSamples));
}

} // namespace

int main(int argc, char** argv) {
    return runProbe(argc, argv, [](const ProbeArgs& args, ChannelWriter& out) {
        const std::string& command = probeCommand(args);
        if (command == "render") return render(args, out);
        if (command != "direct") throw std::runtime_error("probe: unknown command " + command);
        const std::vector<ProbeCase>& cases = allCases();
        const std::uint64_t index = probeArg(args, "case");
        if (index >= cases.size())
            throw std::runtime_error("probe: no case " + std::to_string(index));
        const ProbeCase& c = cases[index];
        const int samples = int(probeArg(args, "samples"));
        const std::uint64_t seed = probeArg(args, "seed"), reps = probeArg(args, "reps");
        const mc::Scene scene = buildScene(c);
        // The receiving point as the renderer would hand it over: its error bound is that of a
        // computed hit point.
        const mc::SurfacePoint x{c.x, mc::gamma(7) * mc::absVec(c.x), c.n};
        std::vector<double> estimates, shadowRays;
        estimates.reserve(3 * reps);
        mc::Tracer tracer(scene);
        for (std::uint64_t r : probePicks(args, reps)) {
            mc::Rng rng(seed, r);
            const std::uint64_t before = tracer.stats().shadowRays;
            mc::Vec3 e = lab4::directLight(x, c.albedo, samples, tracer, rng);
            estimates.insert(estimates.end(), {e.x, e.y, e.z});
            shadowRays.push_back(double(tracer.stats().shadowRays - before));
        }
        out.put("estimates", estimates);
        out.put("shadow_rays", shadowRays);
    });
}
