// Scene files: one JSON object describing the camera, render settings, materials, shapes and
// lights, read into an mc::Scene. The format's reference is docs/scene-format.md.
//
// The loader is strict: every key it does not know is an error (with a "did you mean" for a
// near miss), every value is range-checked, and degenerate geometry is rejected here, so the
// tracer and the labs never see a NaN-producing scene.
#pragma once

#include "mc/scene.h"

#include <stdexcept>
#include <string>

namespace mc {

/// A scene file that cannot be used. what() is the complete message, ready to print, naming the
/// file, the place and the fix:
///   "<file>:<line>:<col>: <what is wrong>; <expected / fix>" plus a line excerpt with a caret,
///       for JSON syntax errors (line and column 1-based; column counts UTF-8 code points);
///   "<file>: <JSON pointer, e.g. /shapes/3/radius>: <what is wrong>; <expected / fix>" for
///       errors in content ("top level" names the outermost object);
///   "<file>: <what is wrong>; <fix>" for an unreadable, missing or empty file.
class SceneError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Largest accepted image width or height, pixels.
inline constexpr int kMaxImageSide = 16384;
/// Largest accepted samples per pixel.
inline constexpr int kMaxSamplesPerPixel = 1 << 24;
/// Largest accepted render thread count (0 means one per hardware thread).
inline constexpr int kMaxThreads = 4096;
/// Largest accepted path depth, render.max_depth (RenderSettings::maxDepth).
inline constexpr int kMaxPathDepth = 1000;
/// Largest accepted |exposure| (stops).
inline constexpr double kMaxExposure = 64.0;
/// Largest accepted magnitude of any number in a scene (coordinates, radii, radiance,
/// exponents): products of larger coordinates lose all precision or overflow.
inline constexpr double kMaxSceneNumber = 1e12;
/// A quad whose edges, or a triangle whose edges, make an angle with sine below this (or a
/// triangle with 2·area / longest edge² below it) is rejected as zero-area.
inline constexpr double kMinShapeSine = 1e-12;
/// A camera whose up vector makes an angle with sine below this with the view direction is
/// rejected as parallel.
inline constexpr double kMinCameraUpSine = 1e-6;

/// Read and parse the scene file at `path` (relative to the current directory), then build its
/// acceleration structure. Scene::name is the file's "name", else the file's stem.
/// Throws SceneError.
Scene loadScene(const std::string& path);

/// Parse scene text. `nameForMessages` is the file name used in error messages (and, through
/// its stem, the default Scene::name). The scene is built and ready for queries.
/// Throws SceneError.
Scene parseScene(const std::string& text, const std::string& nameForMessages);

} // namespace mc
