// Probe side of the image tests (header only, compiled into lab probes): hand a render over the
// data channel in the form image_test.h's gradeImages reads.
#pragma once

#include "mc/render.h"
#include "runner/channel.h"

#include <vector>

namespace mc::grade {

inline std::vector<double> imageValues(const mc::Image& image) {
    return std::vector<double>(image.data().begin(), image.data().end());
}

/// Puts "width", "height", "spp", "mean", "variance", "nonfinite_samples" and, when there were
/// any, "first_nonfinite" (x, y).
inline void putRenderedImage(ChannelWriter& out, const mc::RenderResult& r) {
    out.put("width", double(r.mean.width()));
    out.put("height", double(r.mean.height()));
    out.put("spp", double(r.samplesPerPixel));
    out.put("mean", imageValues(r.mean));
    out.put("variance", imageValues(r.variance));
    out.put("nonfinite_samples", double(r.nonFiniteSamples));
    if (r.nonFiniteSamples > 0)
        out.put("first_nonfinite",
                std::vector<double>{double(r.firstNonFinite.x), double(r.firstNonFinite.y)});
}

} // namespace mc::grade
