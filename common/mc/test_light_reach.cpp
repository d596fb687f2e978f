#include "mc/light_reach.h"
#include "mclab_catch.h"

using namespace mc;

TEST_CASE("lightMayReach culls lights facing away or below the horizon, and only those",
          "[light_reach]") {
    Scene s;
    // A unit quad light at height 2 facing down (edge1 × edge2 = -y).
    std::uint32_t quad =
        s.makeLight(s.add(Quad{Vec3(0, 2, 0), Vec3(1, 0, 0), Vec3(0, 0, 1)}, kNone), Vec3(1));
    std::uint32_t disc =
        s.makeLight(s.add(Disc{Vec3(0, 2, 0), Vec3(0, -1, 0), 0.5}, kNone), Vec3(1));
    std::uint32_t tri = s.makeLight(
        s.add(Triangle{Vec3(0, 2, 0), Vec3(1, 2, 0), Vec3(0, 2, 1)}, kNone), Vec3(1)); // faces down
    std::uint32_t sphere = s.makeLight(s.add(Sphere{Vec3(0, 2, 0), 0.5}, kNone), Vec3(1));
    const Vec3 up(0, 1, 0);
    for (std::uint32_t l : {quad, disc, tri, sphere}) {
        INFO("light " << l);
        CHECK(lightMayReach(s, s.lights[l], Vec3(0.3, 0, 0.3), up));        // under it, facing it
        CHECK_FALSE(lightMayReach(s, s.lights[l], Vec3(0.3, 0, 0.3), -up)); // facing away
        CHECK_FALSE(lightMayReach(s, s.lights[l], Vec3(0.3, 5, 0.3), up));  // above it
    }
    for (std::uint32_t l : {quad, disc, tri}) {
        CHECK_FALSE(
            lightMayReach(s, s.lights[l], Vec3(0.3, 5, 0.3), -up)); // behind the emitting side
        CHECK_FALSE(lightMayReach(s, s.lights[l], Vec3(0.3, 2, 0.3), up)); // in the light's plane
    }
    CHECK(lightMayReach(s, s.lights[sphere], Vec3(0.3, 5, 0.3), -up)); // a sphere emits all round

    // Grazing: a wall at x = 3 facing -x sees part of each light above its horizon.
    CHECK(lightMayReach(s, s.lights[quad], Vec3(3, 0, 0.5), Vec3(-1, 0, 0)));
    // A wall facing +x: the disc's rim reaches x = 0.5, so x = 0.4 sees its edge, x = 0.6 nothing.
    CHECK(lightMayReach(s, s.lights[disc], Vec3(0.4, 0, 0), Vec3(1, 0, 0)));
    CHECK_FALSE(lightMayReach(s, s.lights[disc], Vec3(0.6, 0, 0), Vec3(1, 0, 0)));
    CHECK_FALSE(lightMayReach(s, s.lights[sphere], Vec3(0.6, 0, 0), Vec3(1, 0, 0)));
    CHECK(lightMayReach(s, s.lights[sphere], Vec3(0.4, 0, 0), Vec3(1, 0, 0)));
}
