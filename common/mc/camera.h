// A pinhole camera.
#pragma once

#include "mc/ray.h"

namespace mc {

class Camera {
public:
    Camera() : Camera(Vec3(0, 0, 5), Vec3(0, 0, 0), Vec3(0, 1, 0), 40.0, 256, 256) {}
    /// `fovY`: full vertical field of view in degrees, in (0, 180). width, height ≥ 1 pixels.
    /// `up` must not be parallel to lookAt - eye.
    Camera(const Vec3& eye, const Vec3& lookAt, const Vec3& up, double fovY, int width, int height);

    /// The primary ray through continuous image position (x, y), x rightwards in [0, width),
    /// y downwards in [0, height): pixel (i, j) covers [i, i+1) × [j, j+1), so jittered pixel
    /// samples are (i + u1, j + u2). Unit direction.
    Ray generateRay(double x, double y) const;

    int width() const { return width_; }
    int height() const { return height_; }
    const Vec3& eye() const { return eye_; }
    const Vec3& lookAt() const { return lookAt_; }
    const Vec3& up() const { return up_; }
    double fovY() const { return fovY_; }

private:
    Vec3 eye_, lookAt_, up_;
    double fovY_;
    int width_, height_;
    Vec3 forward_, right_, down_; // image-plane axes at unit distance, scaled to the fov
};

} // namespace mc
