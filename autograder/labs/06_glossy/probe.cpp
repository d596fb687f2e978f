// Lab 6 probe: evaluates the student's Phong lobe, pdf, mirror direction, BRDF and glossy
// estimator at the inputs of lobe_math.h and hands the numbers over the data channel. It judges
// nothing; the grader does.
//
//   probe lobe exponent=K n=N seed=S  -> "directions": squareToPhongLobe at uniformInputs(S, K, N)
//                                        with exponent lobeExponents()[K]
//   probe jacobian n=N seed=S         -> "points": for each lobe exponent, the lobe at the 5
//                                        stencil points of each jacobianInputs(S, N); "pdf": the
//                                        pdf at each centre's image
//   probe pdf                         -> "values": phongLobePdf at pdfNodes() for each lobe
//                                        exponent (azimuths from a fixed sequence)
//   probe stress                      -> "directions", "pdf": at stressInputs() × stressExponents()
//   probe reflect                     -> "mirror": reflect() at mirrorInputs()
//   probe singular seed=S             -> "mirror", "brdf" (at wi = n), "estimates" (kSingularReps
//                                        × RGB glossyReflection in the furnace) at singularCases()
//   probe brdf                        -> "values": phongBrdf (RGB) at brdfInputs()
//   probe energy                      -> "albedo": Σ weight·phongBrdf·cos θᵢ over the lobe nodes
//                                        (k_s = 1, n = +z) for energyAngles() × energyExponents()
//   probe furnace case=C samples=N reps=R seed=S -> "estimates": R × RGB glossyReflection()
//                                        inside the furnace box; replicate r uses Rng(S, r)
//   probe diffuse side=0|1 samples=N reps=R seed=S -> "estimates": R × RGB glossyReflection() at
//                                        the diffuse-hit case, the frame facing x (0) or away (1)
//   probe render scene=NAME samples=N width=W spp=S seed=X -> the scene's image (image_test.h)
//   (lobe, furnace and diffuse take "pick=i,j,...": only those inputs or replicates, for the
//   grader's replay in a fresh process)

#include "glossy.h"
#include "integrators.h"
#include "labs/06_glossy/lobe_math.h"
#include "labs/probe_args.h"
#include "labs/probe_render.h"
#include "mc/render.h"

#include <algorithm>
#include <vector>

using namespace mc::grade;
using namespace mc::grade::lab6;

namespace {

void append(std::vector<double>& out, const mc::Vec3& v) {
    out.insert(out.end(), {v.x, v.y, v.z});
}

double exponentArg(const ProbeArgs& args) {
    const std::uint64_t k = probeArg(args, "exponent");
    if (k >= lobeExponents().size()) throw std::runtime_error("probe: no such exponent index");
    return lobeExponents()[k];
}

// The furnace: six quad lights facing into a cube about the origin, overlapping at the edges.
mc::Scene furnaceScene(const FurnaceCase& c) {
    mc::Scene scene;
    const double h = kFurnaceHalfSide, e = 1.02 * h;
    for (int axis = 0; axis < 3; ++axis)
        for (double side : {-1.0, 1.0}) {
            mc::Vec3 centre(0.0), u(0.0), v(0.0);
            centre[axis] = side * h;
            u[(axis + 1) % 3] = 2.0 * e;
            v[(axis + 2) % 3] = 2.0 * e;
            // Front side (u × v) must face the inside, −side along the axis.
            if (glm::dot(glm::cross(u, v), centre) > 0.0) std::swap(u, v);
            const mc::Quad q{centre - 0.5 * (u + v), u, v};
            scene.makeLight(scene.add(q, mc::kNone), c.radiance);
        }
    scene.build();
    return scene;
}

// The diffuse-hit scene (lobe_math.h): the diffuse frame facing x, or facing away from it, the
// light in its hole facing away from x, and the light below x's plane.
mc::Scene diffuseHitScene(bool facingAway) {
    mc::Scene scene;
    const double a = kDiffuseHalfSide, b = kBackLightHalfSide, z = kDiffuseHeight;
    mc::Material diffuse;
    diffuse.diffuse = kDiffuseHitAlbedo;
    scene.materials.push_back(diffuse);
    // The frame's four quads, [x0, x1] × [y0, y1] each; u × v = +z faces away from x.
    const double pieces[4][4] = {{-a, -b, -a, a}, {b, a, -a, a}, {-b, b, -a, -b}, {-b, b, b, a}};
    for (const auto& q : pieces) {
        mc::Vec3 u(q[1] - q[0], 0.0, 0.0), v(0.0, q[3] - q[2], 0.0);
        if (!facingAway) std::swap(u, v);
        scene.add(mc::Quad{mc::Vec3(q[0], q[2], z), u, v}, 0);
    }
    const mc::Quad hole{mc::Vec3(-b, -b, z), mc::Vec3(2.0 * b, 0.0, 0.0),
                        mc::Vec3(0.0, 2.0 * b, 0.0)}; // facing +z, away from x
    scene.makeLight(scene.add(hole, mc::kNone), kDiffuseHitRadiance);
    const double l = kHitLightHalfSide;
    const mc::Quad below{mc::Vec3(-l, -l, kHitLightHeight), mc::Vec3(2.0 * l, 0.0, 0.0),
                         mc::Vec3(0.0, 2.0 * l, 0.0)}; // facing +z, toward D
    scene.makeLight(scene.add(below, mc::kNone), kDiffuseHitRadiance);
    scene.build();
    return scene;
}

// "estimates": reps × RGB glossyReflection() at x toward wo in `scene`, for a purely glossy
// material; replicate r uses Rng(seed, r).
void glossyEstimates(const ProbeArgs& args, ChannelWriter& out, const mc::Scene& scene,
                     const mc::SurfacePoint& x, const mc::Vec3& wo, const mc::Vec3& specular,
                     double exponent) {
    mc::Material m;
    m.diffuse = mc::Vec3(0.0);
    m.specular = specular;
    m.exponent = exponent;
    const int samples = int(probeArg(args, "samples"));
    const std::uint64_t reps = probeArg(args, "reps"), seed = probeArg(args, "seed");
    mc::Tracer tracer(scene);
    std::vector<double> estimates;
    estimates.reserve(3 * reps);
    for (std::uint64_t r : probePicks(args, reps)) {
        mc::Rng rng(seed, r);
        append(estimates, ::lab6::glossyReflection(x, wo, m, samples, 1, tracer, rng));
    }
    out.put("estimates", estimates);
}

void diffuseHit(const ProbeArgs& args, ChannelWriter& out) {
    const std::uint64_t side = probeArg(args, "side");
    if (side > 1) throw std::runtime_error("probe: side is 0 (facing x) or 1 (facing away)");
    const mc::Vec3 up(0.0, 0.0, 1.0);
    glossyEstimates(args, out, diffuseHitScene(side == 1), {mc::Vec3(0.0), mc::Vec3(0.0), up}, up,
                    kDiffuseHitSpecular, kDiffuseHitExponent);
}

void render(const ProbeArgs& args, ChannelWriter& out) {
    renderSceneForGrading(args, out, ::lab6::makeIntegrator(int(probeArg(args, "samples"))));
}

void furnace(const ProbeArgs& args, ChannelWriter& out) {
    const std::uint64_t index = probeArg(args, "case");
    if (index >= furnaceCases().size()) throw std::runtime_error("probe: no such furnace case");
    const FurnaceCase& c = furnaceCases()[index];
    glossyEstimates(args, out, furnaceScene(c), {mc::Vec3(0.0), mc::Vec3(0.0), c.normal}, c.wo(),
                    c.specular, c.exponent);
}

} // namespace

int main(int argc, char** argv) {
    return runProbe(argc, argv, [](const ProbeArgs& args, ChannelWriter& out) {
        const std::string& command = probeCommand(args);
        std::vector<double> a, b, b3;
        if (command == "render") return render(args, out);
        if (command == "furnace") return furnace(args, out);
        if (command == "diffuse") return diffuseHit(args, out);
        if (command == "lobe") {
            const double e = exponentArg(args);
            const std::uint64_t k = probeArg(args, "exponent");
            const std::vector<mc::Vec2> us =
                uniformInputs(probeArg(args, "seed"), k, probeArg(args, "n"));
            for (std::uint64_t i : probePicks(args, us.size()))
                append(a, ::lab6::squareToPhongLobe(us[i], e));
            out.put("directions", a);
        } else if (command == "jacobian") {
            const std::vector<mc::Vec2> us =
                jacobianInputs(probeArg(args, "seed"), probeArg(args, "n"));
            for (double e : lobeExponents())
                for (const mc::Vec2& u : us) {
                    for (const mc::Vec2& s : jacobianStencil(u))
                        append(a, ::lab6::squareToPhongLobe(s, e));
                    b.push_back(::lab6::phongLobePdf(::lab6::squareToPhongLobe(u, e), e));
                }
            out.put("points", a);
            out.put("pdf", b);
        } else if (command == "pdf") {
            const std::vector<ZNode> nodes = pdfNodes();
            for (double e : lobeExponents())
                for (std::size_t i = 0; i < nodes.size(); ++i)
                    a.push_back(::lab6::phongLobePdf(
                        directionAt(nodes[i].z, 2.39996322972865332 * double(i)), e));
            out.put("values", a);
        } else if (command == "stress") {
            for (double e : stressExponents())
                for (const mc::Vec2& u : stressInputs()) {
                    const mc::Vec3 w = ::lab6::squareToPhongLobe(u, e);
                    append(a, w);
                    b.push_back(::lab6::phongLobePdf(w, e));
                }
            out.put("directions", a);
            out.put("pdf", b);
        } else if (command == "singular") {
            // reflect, phongBrdf at the mirror direction, and glossyReflection inside the furnace
            // at singularCases(): replicate r of case i draws from Rng(seed, i * reps + r).
            const std::uint64_t seed = probeArg(args, "seed");
            const mc::Scene scene = furnaceScene(furnaceCases()[0]);
            mc::Tracer tracer(scene);
            std::vector<double> e;
            for (std::size_t i = 0; i < singularCases().size(); ++i) {
                const SingularCase& c = singularCases()[i];
                const mc::Vec3 mirror = ::lab6::reflect(c.wo, c.normal);
                append(a, mirror);
                mc::Material m;
                m.diffuse = mc::Vec3(0.0);
                m.specular = mc::Vec3(0.9, 0.7, 0.5);
                m.exponent = c.exponent;
                append(b3, ::lab6::phongBrdf(m, c.normal, c.wo, c.normal));
                const mc::SurfacePoint x{mc::Vec3(0.0), mc::Vec3(0.0), c.normal};
                for (int r = 0; r < kSingularReps; ++r) {
                    mc::Rng rng(seed, i * kSingularReps + std::uint64_t(r));
                    append(e, ::lab6::glossyReflection(x, c.wo, m, 4, 1, tracer, rng));
                }
            }
            out.put("mirror", a);
            out.put("brdf", b3);
            out.put("estimates", e);
        } else if (command == "reflect") {
            for (const MirrorInput& in : mirrorInputs())
                append(a, ::lab6::reflect(in.wo, in.n));
            out.put("mirror", a);
        } else if (command == "brdf") {
            for (const BrdfInput& in : brdfInputs()) {
                mc::Material m;
                m.diffuse = mc::Vec3(0.0);
                m.specular = in.specular;
                m.exponent = in.exponent;
                append(a, ::lab6::phongBrdf(m, in.n, in.wo, in.wi));
            }
            out.put("values", a);
        } else if (command == "energy") {
            const mc::Vec3 n(0, 0, 1);
            for (double theta : energyAngles())
                for (double e : energyExponents()) {
                    mc::Material m;
                    m.diffuse = mc::Vec3(0.0);
                    m.specular = mc::Vec3(1.0);
                    m.exponent = e;
                    const mc::Vec3 wo(-std::sin(theta), 0.0, std::cos(theta));
                    double sum = 0.0;
                    forEachLobeNode(theta, e, [&](const mc::Vec3& wi, double weight) {
                        if (wi.z > 0.0) sum += weight * ::lab6::phongBrdf(m, n, wo, wi).x * wi.z;
                    });
                    a.push_back(sum);
                }
            out.put("albedo", a);
        } else {
            throw std::runtime_error("probe: unknown command " + command);
        }
    });
}
