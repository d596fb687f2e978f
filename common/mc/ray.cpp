#include "mc/ray.h"

namespace mc {

Vec3 offsetRayOrigin(const Vec3& p, const Vec3& pError, const Vec3& n, const Vec3& w) {
    // The smallest push along n that clears the error box around p.
    Vec3 side = glm::dot(w, n) < 0.0 ? -n : n;
    double distance = glm::dot(absVec(n), pError);
    Vec3 po = p + distance * side;
    // The addition itself rounds; step each coordinate one more ulp away from p so it cannot
    // fall back. Decided by the side, not by the offset's sign, so that a point with a zero
    // error bound (exactly on its surface) still leaves it.
    for (int i = 0; i < 3; ++i) {
        if (side[i] > 0.0)
            po[i] = nextUp(po[i]);
        else if (side[i] < 0.0)
            po[i] = nextDown(po[i]);
    }
    return po;
}

Ray spawnRay(const Vec3& p, const Vec3& pError, const Vec3& n, const Vec3& w) {
    return Ray{offsetRayOrigin(p, pError, n, w), w, kInfinity};
}

Ray spawnRayTo(const Vec3& p, const Vec3& pError, const Vec3& n, const Vec3& q) {
    Vec3 o = offsetRayOrigin(p, pError, n, q - p);
    return Ray{o, q - o, 1.0 - kShadowEpsilon};
}

Ray spawnRayBetween(const Vec3& p0, const Vec3& pError0, const Vec3& n0, const Vec3& p1,
                    const Vec3& pError1, const Vec3& n1) {
    Vec3 o = offsetRayOrigin(p0, pError0, n0, p1 - p0);
    Vec3 q = offsetRayOrigin(p1, pError1, n1, o - p1);
    return Ray{o, q - o, 1.0 - kShadowEpsilon};
}

} // namespace mc
