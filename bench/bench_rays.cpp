// mclab-bench-rays: rays per second of mc's BVH, single-threaded, on three scenes built here,
// side by side with Embree 3's single-ray API on the same geometry and the same rays (when
// Embree is available). Prints figures; asserts nothing. See docs/performance.md.
//
//   mclab-bench-rays [repetitions [scene]]
//     repetitions: best of this many timed passes (default 5)
//     scene: lab, spheres, mesh or threshold (the BVH layouts compared); default all
#include "mc/bvh.h"
#include "mc/cpu_time.h"
#include "mc/rng.h"
#include "mc/scene.h"

#ifdef MCLAB_HAVE_EMBREE
#include <embree3/rtcore.h>
#endif

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <string>
#include <vector>

using namespace mc;

namespace {

constexpr int kImageSize = 512;

struct BenchScene {
    std::string name;
    Scene scene;
    Quad light; ///< the quad light that shadow rays aim at
};

Vec3 spherical(double theta, double phi) {
    return {std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)};
}

std::uint32_t addLight(Scene& scene, const Quad& q) {
    return scene.makeLight(scene.add(q, kNone), Vec3(10.0));
}

/// A Cornell-box-sized lab scene: ground, three spheres, two quads, two triangles, two discs and
/// a quad light (11 primitives).
BenchScene labScene() {
    BenchScene b;
    b.name = "lab (11 primitives)";
    Scene& s = b.scene;
    s.add(Quad{Vec3(-5, 0, -5), Vec3(0, 0, 10), Vec3(10, 0, 0)}, kNone); // ground, facing +y
    s.add(Sphere{Vec3(-1.2, 0.6, 0.0), 0.6}, kNone);
    s.add(Sphere{Vec3(0.3, 0.4, 0.8), 0.4}, kNone);
    s.add(Sphere{Vec3(1.4, 0.8, -0.6), 0.8}, kNone);
    s.add(Quad{Vec3(-3, 0, -3), Vec3(6, 0, 0), Vec3(0, 3, 0)}, kNone); // back wall
    s.add(Quad{Vec3(2.2, 0, 0.8), Vec3(0, 0, 1), Vec3(0, 1.2, 0)}, kNone);
    s.add(Triangle{Vec3(-2.5, 0, 1.5), Vec3(-1.5, 0, 1.5), Vec3(-2.0, 1.2, 1.2)}, kNone);
    s.add(Triangle{Vec3(0.5, 0.01, -2), Vec3(1.5, 0.01, -2), Vec3(1.0, 1.5, -2.2)}, kNone);
    s.add(Disc{Vec3(-0.5, 0.01, 2.0), Vec3(0, 1, 0), 0.5}, kNone);
    s.add(Disc{Vec3(0.0, 1.8, -2.9), Vec3(0, 0, 1), 0.6}, kNone);
    b.light = Quad{Vec3(-0.75, 3.5, -0.75), Vec3(1.5, 0, 0), Vec3(0, 0, 1.5)}; // faces -y
    addLight(s, b.light);
    s.camera =
        Camera(Vec3(0, 1.8, 6.5), Vec3(0, 0.8, 0), Vec3(0, 1, 0), 45.0, kImageSize, kImageSize);
    s.build();
    return b;
}

/// A ground quad, 100 spheres on a jittered 10 x 10 grid, and a quad light.
BenchScene spheresScene() {
    BenchScene b;
    b.name = "100 spheres";
    Scene& s = b.scene;
    Rng rng(5);
    s.add(Quad{Vec3(-20, 0, -20), Vec3(0, 0, 40), Vec3(40, 0, 0)}, kNone);
    for (int i = 0; i < 10; ++i)
        for (int j = 0; j < 10; ++j) {
            double r = 0.2 + 0.25 * rng.uniform();
            Vec3 c(-4.5 + i + 0.3 * (rng.uniform() - 0.5), r + 0.5 * rng.uniform(),
                   -4.5 + j + 0.3 * (rng.uniform() - 0.5));
            s.add(Sphere{c, r}, kNone);
        }
    b.light = Quad{Vec3(-2, 6, -2), Vec3(4, 0, 0), Vec3(0, 0, 4)};
    addLight(s, b.light);
    s.camera = Camera(Vec3(0, 6, 11), Vec3(0, 0, 0), Vec3(0, 1, 0), 45.0, kImageSize, kImageSize);
    s.build();
    return b;
}

/// A displaced sphere tessellated into 2 · 230 · 230 = 105,800 triangles, a ground quad and a
/// quad light.
BenchScene meshScene() {
    BenchScene b;
    const int n = 230; // rings and segments
    b.name = "displaced sphere (" + std::to_string(2 * n * n) + " triangles)";
    Scene& s = b.scene;
    s.add(Quad{Vec3(-10, 0, -10), Vec3(0, 0, 20), Vec3(20, 0, 0)}, kNone);
    auto vertex = [&](int i, int j) {
        double theta = kPi * i / n, phi = kTwoPi * j / n;
        double r = 1.5 * (1.0 + 0.08 * std::sin(7.0 * theta) * std::sin(9.0 * phi) +
                          0.03 * std::sin(31.0 * theta + 2.0) * std::cos(27.0 * phi));
        return Vec3(0, 1.8, 0) + r * spherical(theta, phi);
    };
    std::vector<Vec3> v((n + 1) * (n + 1));
    for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j)
            v[i * (n + 1) + j] = vertex(i, j % n);
    auto at = [&](int i, int j) { return v[i * (n + 1) + j]; };
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            // Near the poles one triangle of a cell is degenerate; nudge it off the pole so
            // that every triangle has area > 0 (mc's contract) and the count stays 2 n².
            Vec3 a = at(i, j), bb = at(i, j + 1), c = at(i + 1, j + 1), d = at(i + 1, j);
            if (i == 0)
                a = a + 1e-3 * (at(1, j) - a),
                bb = bb + 1e-3 * (at(1, j + 1) - bb) + Vec3(1e-4, 0, 0);
            if (i == n - 1)
                c = c + 1e-3 * (at(n - 1, j + 1) - c) + Vec3(1e-4, 0, 0),
                d = d + 1e-3 * (at(n - 1, j) - d);
            s.add(Triangle{a, bb, c}, kNone);
            s.add(Triangle{a, c, d}, kNone);
        }
    b.light = Quad{Vec3(-2, 7, -2), Vec3(4, 0, 0), Vec3(0, 0, 4)};
    addLight(s, b.light);
    s.camera =
        Camera(Vec3(0, 2.5, 6.0), Vec3(0, 1.6, 0), Vec3(0, 1, 0), 45.0, kImageSize, kImageSize);
    s.build();
    return b;
}

/// CPU time of this thread running f: on a shared machine, time spent descheduled would
/// otherwise count against whichever tracer happened to be running.
double seconds(const std::function<void()>& f) {
    double t0 = threadCpuSeconds();
    f();
    return threadCpuSeconds() - t0;
}

double bestOf(int repetitions, const std::function<void()>& f) {
    double best = kInfinity;
    for (int r = 0; r < repetitions; ++r)
        best = std::min(best, seconds(f));
    return best;
}

/// One primary ray through each pixel centre.
std::vector<Ray> cameraRays(const Camera& camera) {
    std::vector<Ray> rays;
    rays.reserve(std::size_t(camera.width()) * std::size_t(camera.height()));
    for (int y = 0; y < camera.height(); ++y)
        for (int x = 0; x < camera.width(); ++x)
            rays.push_back(camera.generateRay(x + 0.5, y + 0.5));
    return rays;
}

/// From each camera hit (not on the light itself) to a random point on the light.
std::vector<Ray> shadowRays(const BenchScene& b, const std::vector<Ray>& camera) {
    const Scene& s = b.scene;
    const Quad& q = b.light;
    const Vec3 n = q.normal();
    Rng rng(11);
    std::vector<Ray> rays;
    for (const Ray& r : camera) {
        Hit hit;
        if (!s.intersect(r, hit) || s.lightOf(hit.primitive)) continue;
        double u = rng.uniform(), v = rng.uniform();
        Vec3 p = q.pointAt(u, v);
        Vec3 pError = gamma(6) * (absVec(q.corner) + absVec(u * q.edge1) + absVec(v * q.edge2));
        rays.push_back(
            spawnRayBetween(hit.surface.p, hit.surface.pError, hit.surface.n, p, pError, n));
    }
    return rays;
}

struct Figures {
    double cameraSeconds = 0.0, shadowSeconds = 0.0;
    std::vector<char> cameraHit, shadowBlocked;
};

/// FNV-1a over raw bytes: a fingerprint of query results, so a change to the tracer that is
/// meant to be invisible can be checked to return the same bits (compare with an older build).
struct Fingerprint {
    std::uint64_t h = 0xcbf29ce484222325ull;
    void add(const void* data, std::size_t size) {
        const auto* bytes = static_cast<const unsigned char*>(data);
        for (std::size_t i = 0; i < size; ++i)
            h = (h ^ bytes[i]) * 0x100000001b3ull;
    }
    void add(double x) { add(&x, sizeof x); }
    void add(const Vec3& v) { add(v.x), add(v.y), add(v.z); }
};

/// Everything mc's queries return on these rays: hit or not, t, primitive, uv, the surface point
/// with its error bound and normal, and each shadow ray's answer.
std::uint64_t resultFingerprint(const Scene& s, const std::vector<Ray>& cam,
                                const std::vector<Ray>& shadow) {
    Fingerprint f;
    for (const Ray& r : cam) {
        Hit hit;
        const char found = s.intersect(r, hit);
        f.add(&found, 1);
        if (!found) continue;
        const Vec2 uv = s.uvAt(hit);
        f.add(hit.t), f.add(uv.x), f.add(uv.y);
        f.add(&hit.primitive, sizeof hit.primitive);
        f.add(hit.surface.p), f.add(hit.surface.pError), f.add(hit.surface.n);
    }
    for (const Ray& r : shadow) {
        const char blocked = s.occluded(r);
        f.add(&blocked, 1);
    }
    return f.h;
}

Figures traceMc(const Scene& s, const std::vector<Ray>& cam, const std::vector<Ray>& shadow,
                int reps) {
    Figures f;
    f.cameraHit.resize(cam.size());
    f.shadowBlocked.resize(shadow.size());
    f.cameraSeconds = bestOf(reps, [&] {
        Hit hit;
        for (std::size_t i = 0; i < cam.size(); ++i)
            f.cameraHit[i] = s.intersect(cam[i], hit);
    });
    f.shadowSeconds = bestOf(reps, [&] {
        for (std::size_t i = 0; i < shadow.size(); ++i)
            f.shadowBlocked[i] = s.occluded(shadow[i]);
    });
    return f;
}

#ifdef MCLAB_HAVE_EMBREE
/// The same geometry in Embree, one geometry per shape kind, in float.
class EmbreeScene {
public:
    explicit EmbreeScene(const Scene& s) {
        device_ = rtcNewDevice("threads=1");
        scene_ = rtcNewScene(device_);
        rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
        auto f3 = [](float* out, const Vec3& v) {
            out[0] = float(v.x), out[1] = float(v.y), out[2] = float(v.z);
        };
        if (!s.triangles.empty()) {
            RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
            auto* v = static_cast<float*>(
                rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                        3 * sizeof(float), 3 * s.triangles.size()));
            auto* idx = static_cast<unsigned*>(
                rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                        3 * sizeof(unsigned), s.triangles.size()));
            for (std::size_t i = 0; i < s.triangles.size(); ++i) {
                f3(v + 9 * i, s.triangles[i].p0);
                f3(v + 9 * i + 3, s.triangles[i].p1);
                f3(v + 9 * i + 6, s.triangles[i].p2);
                for (unsigned k = 0; k < 3; ++k)
                    idx[3 * i + k] = unsigned(3 * i + k);
            }
            attach(g);
        }
        if (!s.quads.empty()) {
            RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_QUAD);
            auto* v = static_cast<float*>(
                rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                        3 * sizeof(float), 4 * s.quads.size()));
            auto* idx = static_cast<unsigned*>(
                rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT4,
                                        4 * sizeof(unsigned), s.quads.size()));
            for (std::size_t i = 0; i < s.quads.size(); ++i) {
                const Quad& q = s.quads[i];
                f3(v + 12 * i, q.corner);
                f3(v + 12 * i + 3, q.corner + q.edge1);
                f3(v + 12 * i + 6, q.corner + q.edge1 + q.edge2);
                f3(v + 12 * i + 9, q.corner + q.edge2);
                for (unsigned k = 0; k < 4; ++k)
                    idx[4 * i + k] = unsigned(4 * i + k);
            }
            attach(g);
        }
        if (!s.spheres.empty()) {
            RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_SPHERE_POINT);
            auto* v = static_cast<float*>(
                rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                                        4 * sizeof(float), s.spheres.size()));
            for (std::size_t i = 0; i < s.spheres.size(); ++i) {
                f3(v + 4 * i, s.spheres[i].center);
                v[4 * i + 3] = float(s.spheres[i].radius);
            }
            attach(g);
        }
        if (!s.discs.empty()) {
            RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_ORIENTED_DISC_POINT);
            auto* v = static_cast<float*>(
                rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                                        4 * sizeof(float), s.discs.size()));
            auto* nrm = static_cast<float*>(
                rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_NORMAL, 0, RTC_FORMAT_FLOAT3,
                                        3 * sizeof(float), s.discs.size()));
            for (std::size_t i = 0; i < s.discs.size(); ++i) {
                f3(v + 4 * i, s.discs[i].center);
                v[4 * i + 3] = float(s.discs[i].radius);
                f3(nrm + 3 * i, s.discs[i].normal);
            }
            attach(g);
        }
        rtcCommitScene(scene_);
    }
    ~EmbreeScene() {
        rtcReleaseScene(scene_);
        rtcReleaseDevice(device_);
    }
    EmbreeScene(const EmbreeScene&) = delete;
    EmbreeScene& operator=(const EmbreeScene&) = delete;

    Figures trace(const std::vector<Ray>& cam, const std::vector<Ray>& shadow, int reps) const {
        Figures f;
        std::vector<RTCRayHit> camRays(cam.size());
        for (std::size_t i = 0; i < cam.size(); ++i) {
            camRays[i].ray = toEmbree(cam[i], 0.0f);
            camRays[i].hit.geomID = RTC_INVALID_GEOMETRY_ID;
        }
        // mc's shadow rays start a rounding-error bound off the surface; in float that offset is
        // lost, so Embree gets the usual relative epsilon at both ends instead.
        std::vector<RTCRay> shadowRays(shadow.size());
        for (std::size_t i = 0; i < shadow.size(); ++i) {
            shadowRays[i] = toEmbree(shadow[i], 1e-4f);
            shadowRays[i].tfar = float(shadow[i].tMax) * (1.0f - 1e-4f);
        }
        f.cameraHit.resize(cam.size());
        f.shadowBlocked.resize(shadow.size());
        f.cameraSeconds = bestOf(reps, [&] {
            RTCIntersectContext context;
            rtcInitIntersectContext(&context);
            for (std::size_t i = 0; i < camRays.size(); ++i) {
                RTCRayHit rh = camRays[i];
                rtcIntersect1(scene_, &context, &rh);
                f.cameraHit[i] = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
            }
        });
        f.shadowSeconds = bestOf(reps, [&] {
            RTCIntersectContext context;
            rtcInitIntersectContext(&context);
            for (std::size_t i = 0; i < shadowRays.size(); ++i) {
                RTCRay r = shadowRays[i];
                rtcOccluded1(scene_, &context, &r);
                f.shadowBlocked[i] = r.tfar < 0.0f; // set to -inf when occluded
            }
        });
        return f;
    }

private:
    void attach(RTCGeometry g) {
        rtcCommitGeometry(g);
        rtcAttachGeometry(scene_, g);
        rtcReleaseGeometry(g);
    }
    static RTCRay toEmbree(const Ray& r, float tnear) {
        RTCRay e{};
        e.org_x = float(r.o.x), e.org_y = float(r.o.y), e.org_z = float(r.o.z);
        e.dir_x = float(r.d.x), e.dir_y = float(r.d.y), e.dir_z = float(r.d.z);
        e.tnear = tnear;
        e.tfar = r.tMax == kInfinity ? std::numeric_limits<float>::infinity() : float(r.tMax);
        e.mask = ~0u;
        return e;
    }

    RTCDevice device_;
    RTCScene scene_;
};

// The share of rays on which mc and Embree agree (hit or not); only the comparison uses it.
double agreement(const std::vector<char>& a, const std::vector<char>& b) {
    if (a.empty()) return 1.0;
    std::size_t same = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
        same += (a[i] != 0) == (b[i] != 0);
    return double(same) / double(a.size());
}
#endif

double fraction(const std::vector<char>& v) {
    return v.empty() ? 0.0 : double(std::count(v.begin(), v.end(), 1)) / double(v.size());
}

void benchScene(const BenchScene& b, int reps) {
    const Scene& s = b.scene;
    std::vector<Ray> cam = cameraRays(s.camera);
    std::vector<Ray> shadow = shadowRays(b, cam);
    std::printf("\n== %s: %zu primitives; BVH layout %s, %s", b.name.c_str(), s.primitives.size(),
                bvhLayoutName(s.bvh().layout()), bvhIsaName(s.bvh().isa()));
    if (s.bvh().nodeCount() > 0)
        std::printf(", %u nodes, depth %d", s.bvh().nodeCount(), s.bvh().depth());
    std::printf(", %.2f MB", double(s.bvh().memoryBytes()) / (1 << 20));
    std::printf("\n");
    Figures mc = traceMc(s, cam, shadow, reps);
    std::printf("  result fingerprint: %016llx\n",
                static_cast<unsigned long long>(resultFingerprint(s, cam, shadow)));
    std::printf("  camera rays: %zu (%.1f%% hit)   shadow rays: %zu (%.1f%% blocked)\n", cam.size(),
                100.0 * fraction(mc.cameraHit), shadow.size(), 100.0 * fraction(mc.shadowBlocked));
    double mcCam = double(cam.size()) / mc.cameraSeconds / 1e6;
    double mcShadow = double(shadow.size()) / mc.shadowSeconds / 1e6;
#ifdef MCLAB_HAVE_EMBREE
    EmbreeScene embree(s);
    Figures em = embree.trace(cam, shadow, reps);
    double emCam = double(cam.size()) / em.cameraSeconds / 1e6;
    double emShadow = double(shadow.size()) / em.shadowSeconds / 1e6;
    std::printf("  %-8s %12s %12s %10s %14s\n", "", "mc Mrays/s", "Embree", "mc/Embree",
                "hit agreement");
    std::printf("  %-8s %12.2f %12.2f %10.2f %13.3f%%\n", "camera", mcCam, emCam, mcCam / emCam,
                100.0 * agreement(mc.cameraHit, em.cameraHit));
    std::printf("  %-8s %12.2f %12.2f %10.2f %13.3f%%\n", "shadow", mcShadow, emShadow,
                mcShadow / emShadow, 100.0 * agreement(mc.shadowBlocked, em.shadowBlocked));
#else
    std::printf("  %-8s %12s\n", "", "mc Mrays/s");
    std::printf("  %-8s %12.2f\n  %-8s %12.2f\n", "camera", mcCam, "shadow", mcShadow);
#endif
}

/// A room like the lab scene's (ground, back wall, the lab's quad light) with n - 3 random
/// spheres, quads, triangles and discs in it, seen by the lab scene's camera at 256 x 256. For
/// n = 2, ground and wall only: shadow rays still aim at the light, which is not in the scene.
BenchScene roomScene(std::uint32_t n) {
    BenchScene b;
    b.name = "room, " + std::to_string(n) + " prims";
    Scene& s = b.scene;
    Rng rng(n);
    s.add(Quad{Vec3(-5, 0, -5), Vec3(0, 0, 10), Vec3(10, 0, 0)}, kNone);
    s.add(Quad{Vec3(-3, 0, -3), Vec3(6, 0, 0), Vec3(0, 3, 0)}, kNone);
    b.light = Quad{Vec3(-0.75, 3.5, -0.75), Vec3(1.5, 0, 0), Vec3(0, 0, 1.5)};
    if (n >= 3) addLight(s, b.light);
    for (std::uint32_t i = 3; i < n; ++i) {
        Vec3 c(5.0 * rng.uniform() - 2.5, 2.5 * rng.uniform(), 5.0 * rng.uniform() - 2.5);
        double r = 0.2 + 0.4 * rng.uniform();
        switch (i % 4) {
        case 0:
            s.add(Sphere{c, r}, kNone);
            break;
        case 1:
            s.add(Quad{c, Vec3(r, 0, 0.3 * r), Vec3(0, r, 0.2 * r)}, kNone);
            break;
        case 2:
            s.add(Triangle{c, c + Vec3(r, 0, 0), c + Vec3(0, r, 0.5 * r)}, kNone);
            break;
        default:
            s.add(Disc{c, glm::normalize(Vec3(0.3, 1, 0.2)), r}, kNone);
            break;
        }
    }
    s.camera = Camera(Vec3(0, 1.8, 6.5), Vec3(0, 0.8, 0), Vec3(0, 1, 0), 45.0, 256, 256);
    s.build();
    return b;
}

/// Camera and shadow rays per second of each BVH layout (the flat layout and the tree with
/// each instruction set) on rooms of n primitives, on the lab scene and on the other bench
/// scenes: where one layout starts to beat another is where Bvh's thresholds belong.
void benchLayoutThresholds(int reps) {
    std::printf("\n== BVH layouts: Mrays/s (camera, shadow) of Scene::intersect / occluded\n");
    const bool avx2 = Bvh::avx2Supported();
    if (!avx2) std::printf("  (no AVX2 on this CPU: its columns are left out)\n");
    struct Column {
        BvhLayout layout;
        BvhIsa isa;
        const char* name;
    };
    const Column columns[] = {{BvhLayout::DirectLoop, BvhIsa::Sse2, "direct loop"},
                              {BvhLayout::Flat, BvhIsa::Sse2, "flat, SSE2"},
                              {BvhLayout::Flat, BvhIsa::Avx2, "flat, AVX2"},
                              {BvhLayout::Tree, BvhIsa::Sse2, "tree, SSE2"},
                              {BvhLayout::Tree, BvhIsa::Avx2, "tree, AVX2"}};
    std::printf("  %-18s", "scene");
    for (const Column& c : columns)
        std::printf(" %15s", c.name);
    std::printf("\n");
    auto row = [&](BenchScene b) {
        const std::vector<Ray> cam = cameraRays(b.scene.camera);
        const std::vector<Ray> shadow = shadowRays(b, cam);
        std::printf("  %-18s", b.name.c_str());
        for (const Column& c : columns) {
            // Testing every item or every box is left out where it would take minutes.
            const bool small = b.scene.primitives.size() <= Bvh::kFlatCapacity;
            if ((!small && c.layout != BvhLayout::Tree) || (c.isa == BvhIsa::Avx2 && !avx2)) {
                std::printf(" %15s", "-");
                continue;
            }
            b.scene.build(c.layout, c.isa);
            const Figures f = traceMc(b.scene, cam, shadow, reps);
            std::printf("    %5.2f  %5.2f", double(cam.size()) / f.cameraSeconds / 1e6,
                        double(shadow.size()) / f.shadowSeconds / 1e6);
        }
        std::printf("\n");
    };
    for (std::uint32_t n : {2u, 3u, 4u, 6u, 8u, 12u, 16u, 24u, 32u, 48u, 64u, 96u, 128u})
        row(roomScene(n));
    BenchScene lab = labScene();
    lab.name = "lab scene (11)";
    row(std::move(lab));
    BenchScene sp = spheresScene();
    sp.name = "spheres (102)";
    row(std::move(sp));
    BenchScene mesh = meshScene();
    mesh.name = "triangles (105802)";
    row(std::move(mesh));
}

} // namespace

int main(int argc, char** argv) {
    int reps = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
    std::string only = argc > 2 ? argv[2] : "";
    std::printf("mclab-bench-rays: single thread, %dx%d camera rays, best of %d\n", kImageSize,
                kImageSize, reps);
#ifndef MCLAB_HAVE_EMBREE
    std::printf("Embree 3 not found at configure time: Embree comparison skipped\n");
#endif
    auto wanted = [&](const char* name) { return only.empty() || only == name; };
    if (wanted("lab")) benchScene(labScene(), reps);
    if (wanted("spheres")) benchScene(spheresScene(), reps);
    if (wanted("mesh")) benchScene(meshScene(), reps);
    if (wanted("threshold")) benchLayoutThresholds(reps);
    return 0;
}
