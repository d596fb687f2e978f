#include "mc/frame.h"
#include "mc/rng.h"
#include "mclab_catch.h"

using namespace mc;

namespace {

void checkOrthonormal(const Frame& f, const Vec3& n) {
    const double tol = 1e-14;
    REQUIRE(isFinite(f.s));
    REQUIRE(isFinite(f.t));
    CHECK(std::fabs(glm::length(f.s) - 1.0) < tol);
    CHECK(std::fabs(glm::length(f.t) - 1.0) < tol);
    CHECK(std::fabs(glm::dot(f.s, f.t)) < tol);
    CHECK(std::fabs(glm::dot(f.s, n)) < tol);
    CHECK(std::fabs(glm::dot(f.t, n)) < tol);
    CHECK(glm::length(glm::cross(f.s, f.t) - n) < 1e-14); // right-handed
}

} // namespace

TEST_CASE("Frame is orthonormal for random normals", "[frame]") {
    Rng rng(3, 1);
    for (int i = 0; i < 10000; ++i) {
        Vec3 n =
            glm::normalize(Vec3(rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5));
        checkOrthonormal(Frame(n), n);
    }
}

TEST_CASE("Frame stays orthonormal at and near both poles", "[frame]") {
    for (double z : {1.0, -1.0})
        checkOrthonormal(Frame(Vec3(0, 0, z)), Vec3(0, 0, z));
    for (double eps : {1e-300, 1e-16, 1e-8, 1e-4}) {
        for (double sign : {1.0, -1.0}) {
            Vec3 n = glm::normalize(Vec3(eps, -eps, sign));
            checkOrthonormal(Frame(n), n);
        }
    }
    // -0.0 for z: the sign of zero must not flip the frame into a NaN.
    checkOrthonormal(Frame(Vec3(1, 0, -0.0)), Vec3(1, 0, 0));
    checkOrthonormal(Frame(Vec3(0, 1, 0.0)), Vec3(0, 1, 0));
}

TEST_CASE("Frame: toLocal and toWorld are inverse, and the normal maps to +z", "[frame]") {
    Rng rng(4, 2);
    for (int i = 0; i < 1000; ++i) {
        Vec3 n =
            glm::normalize(Vec3(rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5));
        Frame f(n);
        Vec3 v(rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5);
        CHECK(glm::length(f.toWorld(f.toLocal(v)) - v) < 1e-14);
        CHECK(glm::length(f.toLocal(n) - Vec3(0, 0, 1)) < 1e-14);
    }
}
