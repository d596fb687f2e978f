#include "mc/camera.h"
#include "mclab_catch.h"

using namespace mc;

TEST_CASE("Camera: the image centre looks at look_at and the corners span the field of view",
          "[camera]") {
    Camera cam(Vec3(1, 2, 3), Vec3(1, 2, -7), Vec3(0, 1, 0), 90.0, 200, 100);
    Ray centre = cam.generateRay(100, 50);
    CHECK(glm::length(centre.o - Vec3(1, 2, 3)) == 0.0);
    CHECK(glm::length(centre.d - Vec3(0, 0, -1)) < 1e-15);
    CHECK(std::fabs(glm::length(centre.d) - 1.0) < 1e-15);

    // Vertical fov 90°: the top edge's centre is 45° up; the aspect ratio 2 widens x.
    Ray top = cam.generateRay(100, 0);
    CHECK(top.d.y == Approx(std::sqrt(0.5)).margin(1e-14));
    CHECK(top.d.x == Approx(0.0).margin(1e-14));
    Ray left = cam.generateRay(0, 50);
    CHECK(left.d.x / -left.d.z == Approx(-2.0).epsilon(1e-14)); // x to the left is negative
    Ray bottomRight = cam.generateRay(200, 100);
    CHECK(bottomRight.d.x > 0.0);
    CHECK(bottomRight.d.y < 0.0);
}
