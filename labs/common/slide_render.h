// The lecture's larger renders of a lab scene (docs/lecture.md), beside the 320 × 240 ones the lab
// and its grading use.
//
// A slide render keeps the scene's camera position and target and renders it at 16:9, the
// vertical field of view widened where the slide should show more of the scene. Each render is
// kept in options.cache (mc/render_cache.h, the folder OUT/render-cache/) as entry
// slide_<stem>_<tag>, keyed by the program that renders it (its executable's content), the scene
// file, the size, the field of view, the frame and the seed, so a second ./mclab demo with nothing
// changed reads the image back instead of rendering it, and says so.
#pragma once

#include "driver.h"
#include "mc/demo_section.h"
#include "mc/render.h"
#include "mc/scene.h"

#include <functional>
#include <string>
#include <vector>

namespace lab {

struct SlideRenders {
    std::string stem;  ///< the scene file's stem, "lab4_quad"
    int width = 960;   ///< pixels; the height follows at 16:9
    double fovY = 0.0; ///< degrees; 0 keeps the scene's
    std::string title; ///< the figure's title, "lab4_quad for the slides"
    double exposure = 0.0;
};

/// One image of a slide's series: `tag` names its file (slide_<stem>_<tag>.png) and its cache
/// entry, `label` is what the slide's stepper shows.
struct SlideFrame {
    std::string tag, label;
    mc::Integrator integrator;
};

/// The frames of a series over sample counts: tag n0016, label "16 light samples".
std::vector<SlideFrame> countFrames(const std::vector<int>& counts, const std::string& countLabel,
                                    const std::function<mc::Integrator(int)>& integratorFor);

/// Renders (or reads back from the cache) one image of `scene` per frame, one camera ray per
/// pixel, writes slide_<stem>_<tag>.png into options.outDir, and returns the series as a figure
/// for the section. --quick renders a quarter of the width and only the first and last frames.
/// Prints what it rendered and what it reused. Without options.cache, renders every frame.
mc::DemoFigure renderForSlides(const DriverOptions& options, const mc::Scene& scene,
                               const std::string& sceneFile, const SlideRenders& what,
                               std::vector<SlideFrame> frames);

} // namespace lab
