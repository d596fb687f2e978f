#include "image/image_compare.h"
#include "image/image_figures.h"
#include "mclab_catch.h"
#include "stats/stats.h"
#include "synthetic_images.h"

#include <cmath>
#include <cstdio>

using namespace mc::grade;
using namespace mc::grade::test;

namespace {

constexpr int W = 64, H = 48;

const ImageCheck& check(const ImageComparison& c, const std::string& name) {
    for (const ImageCheck& k : c.checks)
        if (k.name == name) return k;
    FAIL("no check " << name);
    return c.checks.front();
}

// A grading run of 10 images: 30 checks sharing the family's 1e-4.
const double kRunAlpha = sidakPerTestAlpha(1e-4, 30);

} // namespace

TEST_CASE("independent renders of one estimator pass at the stated rate", "[image][calibration]") {
    const auto model = sceneModel(W, H);
    std::mt19937_64 rng(12345);
    const int pairs = 2000;
    const double alphas[] = {0.05, 0.01, 1e-3, kRunAlpha};
    const char* names[] = {"bias", "blocks", "spread"};
    int fails[3][4] = {}, anyFail[4] = {};
    for (int t = 0; t < pairs; ++t) {
        const ImageEstimate ref = sampleImage(model, W, H, 8192, rng);
        const ImageEstimate stu = sampleImage(model, W, H, 64, rng);
        const ImageComparison c = compareImages(stu, ref, 0.01);
        REQUIRE(check(c, "finite").pass);
        REQUIRE(check(c, "zero variance").pass);
        for (int a = 0; a < 4; ++a) {
            bool any = false;
            for (int k = 0; k < 3; ++k)
                if (check(c, names[k]).p < alphas[a]) ++fails[k][a], any = true;
            anyFail[a] += any;
        }
    }
    for (int a = 0; a < 4; ++a) {
        std::printf("alpha %.3g: bias %d, blocks %d, spread %d, any %d of %d pairs\n", alphas[a],
                    fails[0][a], fails[1][a], fails[2][a], anyFail[a], pairs);
        // Each check at most α plus 4 binomial standard deviations (and at most 2 at tiny α).
        const double bound =
            pairs * alphas[a] + 4.0 * std::sqrt(pairs * alphas[a] * (1 - alphas[a])) + 2.0;
        for (int k = 0; k < 3; ++k)
            CHECK(fails[k][a] <= bound);
    }
}

TEST_CASE("the same estimator at 256 spp on a 16x12 image passes", "[image][calibration]") {
    const auto model = sceneModel(16, 12);
    std::mt19937_64 rng(777);
    int fails = 0;
    for (int t = 0; t < 500; ++t) {
        const ImageEstimate ref = sampleImage(model, 16, 12, 8192, rng);
        const ImageEstimate stu = sampleImage(model, 16, 12, 256, rng);
        ImageCompareOptions o;
        o.blockSize = 4;
        fails += !compareImages(stu, ref, 1e-3, o).passed;
    }
    CHECK(fails <= 3 * 0.5 + 8); // 3 checks at 1e-3 over 500 pairs: 1.5 expected
}

namespace {

// How often an image scaled by `scale`, or with a 6×6 region at (x0, 30) times `blob`, fails.
double detectionRate(int spp, double scale, int x0, double blob, int trials, std::uint64_t seed) {
    const auto model = sceneModel(W, H);
    std::mt19937_64 rng(seed);
    int detected = 0;
    for (int t = 0; t < trials; ++t) {
        const ImageEstimate ref = sampleImage(model, W, H, 8192, rng);
        ImageEstimate stu = sampleImage(model, W, H, spp, rng);
        for (std::size_t j = 0; j < stu.mean.size(); ++j) {
            const int x = int(j / 3 % W), y = int(j / 3 / W);
            // Keep the sky exact: there the zero-variance check would catch any change at once.
            if (ref.variance[j] == 0.0 && stu.variance[j] == 0.0) continue;
            stu.mean[j] *= scale;
            if (x >= x0 && x < x0 + 6 && y >= 30 && y < 36) stu.mean[j] *= blob;
        }
        const ImageComparison c = compareImages(stu, ref, kRunAlpha);
        detected += !c.passed;
        if (t == 0)
            std::printf("%d spp, x%.2f, 6x6 x%.2f at x = %d: %s\n", spp, scale, blob, x0,
                        c.summary.c_str());
    }
    return double(detected) / trials;
}

} // namespace

TEST_CASE("an image scaled by 0.97 fails the bias check", "[image][power]") {
    // The firefly region makes the 64-spp figure noisy (measured 0.97 of 200).
    const double at64 = detectionRate(64, 0.97, 0, 1.0, 200, 99);
    std::printf("0.97x detected: %.3f at 64 spp\n", at64);
    CHECK(at64 >= 0.9);
    CHECK(detectionRate(256, 0.97, 0, 1.0, 20, 98) == 1.0);
}

TEST_CASE("a 6x6 region 30% too bright fails the block check", "[image][power]") {
    // The bright end of the penumbra and the smooth region; in the dim penumbra (x = 15, mean
    // ~0.05) a 30% error is below what 64 spp can see (block z ≈ 3).
    for (int x0 : {25, 55}) {
        INFO("region at x = " << x0);
        CHECK(detectionRate(64, 1.0, x0, 1.3, 20, 7 + std::uint64_t(x0)) == 1.0);
    }
    CHECK(detectionRate(1024, 1.0, 15, 1.3, 10, 8) == 1.0);
}

TEST_CASE("a shifted image fails the spread check", "[image][power]") {
    const auto model = sceneModel(W, H);
    std::mt19937_64 rng(3);
    const ImageEstimate ref = sampleImage(model, W, H, 8192, rng);
    ImageEstimate stu = sampleImage(model, W, H, 64, rng);
    // Off by one pixel down: the sky edge and every smooth row are wrong, little else.
    for (int y = H - 1; y > 0; --y)
        for (std::size_t j = 0; j < std::size_t(W) * 3; ++j) {
            stu.mean[std::size_t(y) * W * 3 + j] = stu.mean[std::size_t(y - 1) * W * 3 + j];
            stu.variance[std::size_t(y) * W * 3 + j] = stu.variance[std::size_t(y - 1) * W * 3 + j];
        }
    const ImageComparison c = compareImages(stu, ref, kRunAlpha);
    CHECK(!c.passed);
}

TEST_CASE("NaN and Inf pixels fail, naming them", "[image]") {
    const auto model = sceneModel(W, H);
    std::mt19937_64 rng(5);
    const ImageEstimate ref = sampleImage(model, W, H, 8192, rng);
    ImageEstimate stu = sampleImage(model, W, H, 64, rng);
    stu.mean[(7 * W + 10) * 3 + 1] = std::nan("");
    stu.variance[(20 * W + 3) * 3] = INFINITY;
    const ImageComparison c = compareImages(stu, ref, kRunAlpha);
    CHECK(!c.passed);
    CHECK(c.nonFinite == 2);
    CHECK_THAT(c.summary, Catch::Contains("2 pixels") && Catch::Contains("(10, 7)") &&
                              Catch::Contains("(3, 20)"));
    CHECK(std::isnan(c.zMap[7 * W + 10]));
    // The other checks still judge the rest of the image.
    CHECK(check(c, "bias").pass);
    // The pictures still write: magenta where the NaN is.
    const mc::Image picture = meanPicture(stu);
    CHECK(picture.at(10, 7).x == 1.0);
    CHECK(picture.at(10, 7).y == 0.0);
    CHECK(zHeatMap(c).at(10, 7).y == 0.0);
}

TEST_CASE("wrong sizes fail with a message, never a throw", "[image]") {
    const auto model = sceneModel(W, H);
    std::mt19937_64 rng(5);
    const ImageEstimate ref = sampleImage(model, W, H, 1024, rng);
    const ImageEstimate small = sampleImage(sceneModel(32, 24), 32, 24, 64, rng);
    ImageComparison c = compareImages(small, ref, 0.01);
    CHECK(!c.passed);
    CHECK_THAT(c.summary, Catch::Contains("32×24") && Catch::Contains("64×48"));
    ImageEstimate truncated = sampleImage(model, W, H, 64, rng);
    truncated.mean.pop_back();
    c = compareImages(truncated, ref, 0.01);
    CHECK(!c.passed);
    CHECK_THAT(c.summary, Catch::Contains("9215 mean"));
    ImageEstimate noSamples = truncated;
    noSamples.mean.push_back(0.0);
    noSamples.spp = 0;
    CHECK(!compareImages(noSamples, ref, 0.01).passed);
    CHECK_THROWS_AS(compareImages(ref, ref, 0.0), std::invalid_argument);
}

TEST_CASE("zero-variance pixels must agree exactly", "[image]") {
    ImageEstimate ref{2, 1, 4096, {0.25, 0.3, 0.5, 0.0, 0.0, 0.0}, {0, 0, 0, 0, 0, 0}};
    ImageEstimate stu = ref;
    stu.spp = 64;
    CHECK(compareImages(stu, ref, 0.01).passed);
    // A float ulp apart (a different summation order) still agrees.
    stu.mean[0] = std::nextafter(float(0.25), 1.0f);
    CHECK(compareImages(stu, ref, 0.01).passed);
    stu.mean[0] = 0.25 * (1 + 1e-4);
    ImageComparison c = compareImages(stu, ref, 0.01);
    CHECK(!c.passed);
    CHECK(c.zeroVarianceMismatches == 1);
    CHECK_THAT(c.summary, Catch::Contains("(0, 0)") && Catch::Contains("zero variance"));
    CHECK(c.zMap[0] > 0.0);
    // Light leaking into the umbra in every sample (zero variance, wrong value) fails ...
    stu = ref;
    stu.mean[3] = 0.1;
    CHECK(!compareImages(stu, ref, 0.01).passed);
}

TEST_CASE("one rare hit in a pixel the reference saw as constant passes", "[image]") {
    // The reference's 4096 samples missed a rare light; the student's 64 caught it once.
    ImageEstimate ref{1, 1, 4096, {0.0, 0.0, 0.0}, {0, 0, 0}};
    ImageEstimate stu{1, 1, 64, {1.0 / 64, 1.0 / 64, 1.0 / 64}, {1.0 / 64, 1.0 / 64, 1.0 / 64}};
    const ImageComparison c = compareImages(stu, ref, 1e-6);
    CHECK(c.passed);
    CHECK(std::fabs(c.zMap[0]) < 1.5);
}

TEST_CASE("relMSE follows tev's convention", "[image]") {
    CHECK(relativeMse({1.0, 0.0}, {1.0, 0.0}) == 0.0);
    // ((1.1 - 1)^2 / 1.01 + (0.1 - 0)^2 / 0.01) / 2
    CHECK(relativeMse({1.1, 0.1}, {1.0, 0.0}) ==
          Approx((0.01 / 1.01 + 0.01 / 0.01) / 2).epsilon(1e-12));
    CHECK(relativeMse({NAN, 0.1}, {1.0, 0.0}) == Approx(1.0));
}

TEST_CASE("the heat map is blue below and red above", "[image]") {
    ImageComparison c;
    c.width = 3;
    c.height = 1;
    c.zMap = {-10.0, 0.0, 10.0};
    const mc::Image m = zHeatMap(c);
    CHECK(m.at(0, 0).z == 1.0);
    CHECK(m.at(0, 0).x == 0.0);
    CHECK(m.at(1, 0).x == 1.0);
    CHECK(m.at(1, 0).y == 1.0);
    CHECK(m.at(2, 0).x == 1.0);
    CHECK(m.at(2, 0).z == 0.0);
    ImageEstimate ref{1, 1, 16, {0.5, 0.25, 0.0}, {0, 0, 0}};
    CHECK(pictureExposure(ref) == Approx(1.0)); // 0.5 at the 99th percentile shows as 1
}
