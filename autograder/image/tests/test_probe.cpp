// A stand-in for a lab's image probe: renders a small analytic image with mc::render, with the
// kinds of pixel real renders have, and hands it over like a lab probe would.
//
//   test_image_probe render [width=W height=H] spp=N seed=S
// The image (64×48 by default) has a constant background, a black umbra, a penumbra whose
// visibility is Bernoulli with a probability ramping across it, a region seeing a small bright
// light now and then (a firefly: 400 with probability 1/400), and a smooth noisy gradient.
// $MCLAB_TEST_IMAGE_MODE makes a wrong render for the tests: "scale" (×0.97), "blob" (a 6×6
// region ×1.3), "nan" (pixel (10, 7) NaN), "nonfinite" (NaN samples in pixel (3, 4)), "small"
// (32×24 pixels).
#include "image/probe_image.h"
#include "labs/probe_args.h"
#include "mc/render.h"

#include <cmath>
#include <cstdlib>
#include <string>

using namespace mc::grade;

namespace {

std::uint64_t argOr(const ProbeArgs& args, const std::string& key, std::uint64_t fallback) {
    for (const std::string& a : args.args)
        if (a.rfind(key + "=", 0) == 0) return std::stoull(a.substr(key.size() + 1));
    return fallback;
}

// Radiance of one sample at image position (u, v) in [0, 1)², drawing from rng.
mc::Vec3 radiance(double u, double v, mc::Rng& rng) {
    const mc::Vec3 tint(1.0, 0.8, 0.6);
    if (v < 0.25) return mc::Vec3(0.25, 0.3, 0.5); // sky: constant
    if (u < 0.2) return mc::Vec3(0.0);             // umbra
    if (u < 0.5) {                                 // penumbra: Bernoulli visibility
        const double p = (u - 0.2) / 0.3;
        return rng.uniform() < p ? tint : mc::Vec3(0.0);
    }
    if (u < 0.7) // firefly region: a small bright light seen now and then
        return rng.uniform() < 1.0 / 400.0 ? mc::Vec3(400.0) : 0.1 * tint;
    return (2.0 * rng.uniform() * v) * tint; // smooth, noisy
}

} // namespace

int main(int argc, char** argv) {
    return runProbe(argc, argv, [](const ProbeArgs& args, ChannelWriter& out) {
        if (probeCommand(args) != "render")
            throw std::runtime_error("probe: unknown command " + probeCommand(args));
        const char* env = std::getenv("MCLAB_TEST_IMAGE_MODE");
        const std::string mode = env ? env : "";
        int width = int(argOr(args, "width", 64)), height = int(argOr(args, "height", 48));
        if (mode == "small") width /= 2, height /= 2;
        mc::Scene scene;
        scene.camera = mc::Camera(mc::Vec3(0, 0, 0), mc::Vec3(0, 0, -1), mc::Vec3(0, 1, 0), 60.0,
                                  width, height);
        scene.build();
        const double tanHalf = std::tan(mc::kPi / 6.0);
        const double aspect = double(width) / double(height);
        mc::Integrator integrator = [&](const mc::Ray& ray, mc::Tracer& tracer, mc::Rng& rng) {
            mc::Hit hit;
            tracer.traceCamera(ray, hit);
            // Back from the direction to the image position in [0, 1)².
            const double u = 0.5 + ray.d.x / -ray.d.z / (2.0 * tanHalf * aspect);
            const double v = 0.5 - ray.d.y / -ray.d.z / (2.0 * tanHalf);
            if (mode == "nonfinite" && int(u * width) == 3 && int(v * height) == 4)
                return mc::Vec3(std::nan(""));
            return radiance(u, v, rng);
        };
        mc::RenderOptions options;
        options.samplesPerPixel = int(probeArg(args, "spp"));
        options.seed = probeArg(args, "seed");
        options.threads = 1;
        options.progress = mc::RenderOptions::Progress::Never;
        mc::RenderResult r = mc::render(scene, integrator, options);
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) {
                if (mode == "scale") r.mean.set(x, y, 0.97 * r.mean.at(x, y));
                if (mode == "blob" && x >= 52 && x < 58 && y >= 30 && y < 36)
                    r.mean.set(x, y, 1.3 * r.mean.at(x, y));
            }
        if (mode == "nan") r.mean.set(10, 7, mc::Vec3(std::nan(""), 0.0, 0.0));
        putRenderedImage(out, r);
    });
}
