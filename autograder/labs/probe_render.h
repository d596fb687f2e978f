// The probes' "render" command for the image tests (image/image_test.h): one of the repository's
// scenes, resized, rendered with the lab's integrator and handed over the data channel.
#pragma once

#include "image/probe_image.h"
#include "labs/probe_args.h"
#include "mc/render.h"
#include "mc/scene_file.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

namespace mc::grade {

/// Renders scenes/<scene>.json of the suite (MCLAB_SUITE_ROOT, which the probe build defines)
/// at `width` pixels wide, its aspect kept, with `spp` samples per pixel from `seed`, on one
/// thread (the grader's limits are per process: one core is what it promises), through
/// the integrator `integratorFor(scene)` makes for it (a lab whose integrator depends on the
/// scene: its lights, its maxDepth); then putRenderedImage. Arguments: scene=NAME width=W spp=S
/// seed=X.
inline void
renderSceneForGrading(const ProbeArgs& args, ChannelWriter& out,
                      const std::function<mc::Integrator(const mc::Scene&)>& integratorFor) {
    const std::string name = probeText(args, "scene");
    for (char ch : name)
        if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_'))
            throw std::runtime_error("probe: bad scene name " + name);
    mc::Scene scene = mc::loadScene(std::string(MCLAB_SUITE_ROOT) + "/scenes/" + name + ".json");
    const mc::Camera& c = scene.camera;
    const int width = int(probeArg(args, "width"));
    const int height = std::max(1, int(std::lround(double(width) * c.height() / c.width())));
    scene.camera = mc::Camera(c.eye(), c.lookAt(), c.up(), c.fovY(), width, height);
    mc::RenderOptions options;
    options.samplesPerPixel = int(probeArg(args, "spp"));
    options.seed = probeArg(args, "seed");
    options.threads = 1;
    options.progress = mc::RenderOptions::Progress::Never;
    putRenderedImage(out, mc::render(scene, integratorFor(scene), options));
}

/// The same with one integrator for any scene.
inline void renderSceneForGrading(const ProbeArgs& args, ChannelWriter& out,
                                  const mc::Integrator& integrator) {
    renderSceneForGrading(args, out, [&](const mc::Scene&) { return integrator; });
}

} // namespace mc::grade
