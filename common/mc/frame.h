// An orthonormal frame (tangent, bitangent, normal) built from one unit vector.
//
// Local coordinates put the normal on +z, the convention of every sampling routine in the labs:
// a direction with local z = cos θ is θ away from the normal.
#pragma once

#include "mc/math.h"

namespace mc {

struct Frame {
    Vec3 s, t, n; // tangent, bitangent, normal: right-handed, s × t = n

    Frame() : s(1, 0, 0), t(0, 1, 0), n(0, 0, 1) {}

    /// The frame around unit vector `normal` (Duff et al. 2017, "Building an Orthonormal Basis,
    /// Revisited"): branch on the sign of z only, so no pole loses precision or gives NaN.
    explicit Frame(const Vec3& normal);

    Vec3 toLocal(const Vec3& world) const {
        return {glm::dot(world, s), glm::dot(world, t), glm::dot(world, n)};
    }
    Vec3 toWorld(const Vec3& local) const { return local.x * s + local.y * t + local.z * n; }
};

} // namespace mc
