// The hemisphere direction samplers and their pdfs (mc/hemisphere.h).
//
// Statistical tests use fixed seeds, so a run is reproducible; each states the probability that
// a correct sampler fails it for a seed chosen at random.
#include "mc/hemisphere.h"
#include "mc/rng.h"
#include "mclab_catch.h"

#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <functional>
#include <vector>

namespace {

using Warp = std::function<mc::Vec3(mc::Vec2)>;
using Pdf = std::function<double(const mc::Vec3&)>;

mc::Vec3 directionAt(double z, double phi) {
    double r = std::sqrt(std::fmax(0.0, 1.0 - z * z));
    return {r * std::cos(phi), r * std::sin(phi), z};
}

// Probability of the cell [z0, z1] × [φ0, φ1] under `pdf`: solid angle is dω = dz dφ, so the
// integral is over a rectangle; 5-point Gauss-Legendre per axis is exact for these pdfs.
double cellProbability(const Pdf& pdf, double z0, double z1, double phi0, double phi1) {
    static const double node[5] = {-0.9061798459386640, -0.5384693101056831, 0.0,
                                   0.5384693101056831, 0.9061798459386640};
    static const double weight[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                                     0.4786286704993665, 0.2369268850561891};
    double sum = 0.0;
    for (int i = 0; i < 5; ++i) {
        double z = 0.5 * (z0 + z1) + 0.5 * (z1 - z0) * node[i];
        for (int j = 0; j < 5; ++j) {
            double phi = 0.5 * (phi0 + phi1) + 0.5 * (phi1 - phi0) * node[j];
            sum += weight[i] * weight[j] * pdf(directionAt(z, phi));
        }
    }
    return sum * 0.25 * (z1 - z0) * (phi1 - phi0);
}

// Pearson's chi-square test of `warp`'s samples against the counts `pdf` predicts, on a grid of
// equal cells in (z = cos θ, φ). Returns the p-value.
double chiSquarePValue(const Warp& warp, const Pdf& pdf, std::uint64_t seed) {
    const int nz = 10, nphi = 16, cells = nz * nphi;
    const int samples = 1000 * cells;
    std::vector<double> observed(cells, 0.0);
    mc::Rng rng(seed, 5);
    for (int s = 0; s < samples; ++s) {
        mc::Vec3 w = warp({rng.uniform(), rng.uniform()});
        double phi = std::atan2(w.y, w.x);
        if (phi < 0.0) phi += mc::kTwoPi;
        int iz = std::min(nz - 1, std::max(0, int(w.z * nz)));
        int iphi = std::min(nphi - 1, std::max(0, int(phi / mc::kTwoPi * nphi)));
        observed[iz * nphi + iphi] += 1.0;
    }
    double statistic = 0.0, total = 0.0;
    for (int iz = 0; iz < nz; ++iz) {
        for (int ip = 0; ip < nphi; ++ip) {
            double p = cellProbability(pdf, double(iz) / nz, double(iz + 1) / nz,
                                       mc::kTwoPi * ip / nphi, mc::kTwoPi * (ip + 1) / nphi);
            total += p;
            double expected = p * samples;
            REQUIRE(expected >= 5.0); // no pooling needed on this grid for either pdf
            statistic += mc::sqr(observed[iz * nphi + ip] - expected) / expected;
        }
    }
    CHECK(total == Approx(1.0).epsilon(1e-9)); // the pdf integrates to 1 over the hemisphere
    boost::math::chi_squared dist(cells - 1);
    return boost::math::cdf(boost::math::complement(dist, statistic));
}

const Warp uniformWarp = [](mc::Vec2 u) { return mc::squareToUniformHemisphere(u); };
const Warp cosineWarp = [](mc::Vec2 u) { return mc::squareToCosineHemisphere(u); };
const Pdf uniformPdf = [](const mc::Vec3& w) { return mc::uniformHemispherePdf(w); };
const Pdf cosinePdf = [](const mc::Vec3& w) { return mc::cosineHemispherePdf(w); };

// The u's a warp must accept: 0, the middle, and the largest values below 1 that mc::Rng
// (1 − 2⁻³²) and the double type (kOneMinusEpsilon) can give.
const double kEdgeValues[] = {0.0, 0x1p-32, 0.5, 1.0 - 0x1p-32, mc::kOneMinusEpsilon};

} // namespace

TEST_CASE("Hemisphere samplers match their pdfs (chi-square)", "[hemisphere]") {
    // False-failure probability 1e-4 per sampler for a random seed (p-value threshold).
    const double alpha = 1e-4;
    CHECK(chiSquarePValue(uniformWarp, uniformPdf, 11) > alpha);
    CHECK(chiSquarePValue(cosineWarp, cosinePdf, 12) > alpha);
}

TEST_CASE("The chi-square test tells the two samplers apart", "[hemisphere]") {
    // A wrong pairing must fail: the test above can fail. (p is astronomically small here.)
    CHECK(chiSquarePValue(cosineWarp, uniformPdf, 13) < 1e-10);
    CHECK(chiSquarePValue(uniformWarp, cosinePdf, 14) < 1e-10);
}

TEST_CASE("Hemisphere samplers have the right moments", "[hemisphere]") {
    // Means of x, y, z and z² against their exact values, each within 4.9 standard errors:
    // two-sided false-failure probability 1e-6 each, 8 checks, under 1e-5 for the test case.
    struct Case {
        Warp warp;
        double meanZ, meanZ2, meanX2;
    };
    // Uniform: z uniform on [0, 1]. Cosine: density 2z for z. E[x²] = E[y²] = (1 − E[z²]) / 2.
    const Case cases[] = {{uniformWarp, 0.5, 1.0 / 3.0, 1.0 / 3.0},
                          {cosineWarp, 2.0 / 3.0, 0.5, 0.25}};
    const int n = 400000;
    std::uint64_t seed = 21;
    for (const Case& c : cases) {
        mc::Rng rng(seed++, 9);
        double sx = 0, sy = 0, sz = 0, sz2 = 0, sz4 = 0;
        for (int i = 0; i < n; ++i) {
            mc::Vec3 w = c.warp({rng.uniform(), rng.uniform()});
            sx += w.x;
            sy += w.y;
            sz += w.z;
            sz2 += w.z * w.z;
            sz4 += w.z * w.z * w.z * w.z;
        }
        const double k = 4.9;
        double seX = std::sqrt(c.meanX2 / n);
        double seZ = std::sqrt((c.meanZ2 - c.meanZ * c.meanZ) / n);
        double seZ2 = std::sqrt((sz4 / n - c.meanZ2 * c.meanZ2) / n);
        CHECK(std::fabs(sx / n) < k * seX);
        CHECK(std::fabs(sy / n) < k * seX);
        CHECK(std::fabs(sz / n - c.meanZ) < k * seZ);
        CHECK(std::fabs(sz2 / n - c.meanZ2) < k * seZ2);
    }
}

TEST_CASE("Hemisphere samplers at u = 0 and u -> 1", "[hemisphere]") {
    for (double a : kEdgeValues) {
        for (double b : kEdgeValues) {
            const mc::Vec2 u(a, b);
            for (int kind = 0; kind < 2; ++kind) {
                mc::Vec3 w =
                    kind == 0 ? mc::squareToUniformHemisphere(u) : mc::squareToCosineHemisphere(u);
                double pdf = kind == 0 ? mc::uniformHemispherePdf(w) : mc::cosineHemispherePdf(w);
                INFO("kind " << kind << " u = (" << a << ", " << b << ") w = (" << w.x << ", "
                             << w.y << ", " << w.z << ")");
                REQUIRE(mc::isFinite(w));
                CHECK(glm::length(w) == Approx(1.0).epsilon(1e-15));
                CHECK(w.z > 0.0); // strictly above the horizon, even for u.x just below 1
                CHECK(std::isfinite(pdf));
                CHECK(pdf > 0.0);
            }
        }
        // u.x = 0 is the normal itself, whatever u.y.
        CHECK(mc::squareToUniformHemisphere({0.0, a}).z == 1.0);
        CHECK(mc::squareToCosineHemisphere({0.0, a}).z == 1.0);
    }
}

TEST_CASE("Hemisphere pdfs: values, and zero below the horizon", "[hemisphere]") {
    CHECK(mc::uniformHemispherePdf({0, 0, 1}) == Approx(1.0 / (2.0 * mc::kPi)));
    CHECK(mc::uniformHemispherePdf({1, 0, 0}) == Approx(1.0 / (2.0 * mc::kPi)));
    CHECK(mc::uniformHemispherePdf({0, 0, -1}) == 0.0);
    CHECK(mc::uniformHemispherePdf({0.6, 0, -0.8}) == 0.0);
    CHECK(mc::cosineHemispherePdf({0, 0, 1}) == Approx(mc::kInvPi));
    CHECK(mc::cosineHemispherePdf({0.8, 0, 0.6}) == Approx(0.6 * mc::kInvPi));
    CHECK(mc::cosineHemispherePdf({1, 0, 0}) == 0.0);
    CHECK(mc::cosineHemispherePdf({0, 0, -1}) == 0.0);
}

TEST_CASE("Cosine sampling integrates cos(theta) with zero variance", "[hemisphere]") {
    // ∫ cos θ dω = π over the hemisphere; cos θ / pdf is π for every cosine sample, and the
    // uniform sampler's estimate 2π·z averages to π.
    mc::Rng rng(31, 3);
    double sumUniform = 0.0;
    const int n = 100000;
    for (int i = 0; i < n; ++i) {
        mc::Vec2 u(rng.uniform(), rng.uniform());
        mc::Vec3 wc = mc::squareToCosineHemisphere(u);
        REQUIRE(wc.z / mc::cosineHemispherePdf(wc) == Approx(mc::kPi).epsilon(1e-12));
        mc::Vec3 wu = mc::squareToUniformHemisphere(u);
        sumUniform += wu.z / mc::uniformHemispherePdf(wu);
    }
    // Standard error of 2π·z (z uniform): 2π/√(12 n); within 4.9 of them, false-failure 1e-6.
    CHECK(std::fabs(sumUniform / n - mc::kPi) < 4.9 * mc::kTwoPi / std::sqrt(12.0 * n));
}
