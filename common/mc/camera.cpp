#include "mc/camera.h"

namespace mc {

Camera::Camera(const Vec3& eye, const Vec3& lookAt, const Vec3& up, double fovY, int width,
               int height)
    : eye_(eye), lookAt_(lookAt), up_(up), fovY_(fovY), width_(width), height_(height) {
    forward_ = glm::normalize(lookAt - eye);
    Vec3 right = glm::normalize(glm::cross(forward_, up));
    Vec3 trueUp = glm::cross(right, forward_);
    double halfHeight = std::tan(0.5 * fovY * kPi / 180.0);
    double halfWidth = halfHeight * double(width) / double(height);
    // Per-pixel steps on the image plane at distance 1.
    right_ = right * (2.0 * halfWidth / width);
    down_ = -trueUp * (2.0 * halfHeight / height);
    forward_ =
        forward_ - right * halfWidth + trueUp * halfHeight; // points at pixel (0, 0)'s corner
}

Ray Camera::generateRay(double x, double y) const {
    Vec3 d = forward_ + x * right_ + y * down_;
    return Ray{eye_, glm::normalize(d), kInfinity};
}

} // namespace mc
