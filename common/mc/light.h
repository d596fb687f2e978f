// Emitters: a shape of the scene that emits a uniform radiance from its front side.
#pragma once

#include "mc/math.h"

#include <cstdint>

namespace mc {

enum class ShapeKind : std::uint8_t { Sphere, Triangle, Quad, Disc };

const char* shapeKindName(ShapeKind kind);

/// An area light. Its geometry is primitive `primitive` of the scene (so camera rays see it and
/// it casts shadows); `shapeIndex` indexes the scene's array of that kind (Scene::quads, ...).
/// It emits `radiance` (W·sr⁻¹·m⁻², linear RGB) from every point on its front side: the +normal
/// side of a quad, disc or triangle, the outside of a sphere. The back side is black.
struct Light {
    ShapeKind shape = ShapeKind::Quad;
    std::uint32_t shapeIndex = 0;
    std::uint32_t primitive = 0;
    Vec3 radiance{0, 0, 0};
};

} // namespace mc
