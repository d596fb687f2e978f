// Lab 6's exact answers (lobe_math.h) against independent computations: closed forms, and a
// brute-force grid over the upper hemisphere in the normal's own coordinates.
#include "labs/06_glossy/lobe_math.h"
#include "mclab_catch.h"

using namespace mc;
using namespace mc::grade::lab6;

namespace {

// ∫ f cos⁺θᵢ dω over the upper hemisphere on a midpoint grid in (cos θᵢ, φ): another
// parametrization than the lobe's, so it shares no code with phongAlbedo.
double bruteAlbedo(double thetaR, double m, int cells) {
    const Vec3 n(0, 0, 1), wo(-std::sin(thetaR), 0, std::cos(thetaR));
    double sum = 0.0;
    for (int i = 0; i < cells; ++i)
        for (int j = 0; j < cells; ++j) {
            const double z = (i + 0.5) / cells, phi = kTwoPi * (j + 0.5) / cells;
            sum += phongLobeValue(m, n, wo, directionAt(z, phi)) * z;
        }
    return sum * kTwoPi / (double(cells) * cells);
}

} // namespace

TEST_CASE("the Phong albedo is 1 at normal incidence for every exponent", "[lab6]") {
    for (double m : {0.0, 1.0, 10.0, 100.0, 1e4})
        CHECK(phongAlbedo(0.0, m) == Approx(1.0).epsilon(1e-12));
}

TEST_CASE("the Phong albedo matches a brute-force grid and never exceeds 1", "[lab6]") {
    for (double theta : {0.3, 0.7, 1.3, 1.56})
        for (double m : {0.0, 1.0, 10.0}) {
            const double a = phongAlbedo(theta, m);
            CHECK(a <= 1.0 + 1e-12);
            CHECK(a == Approx(bruteAlbedo(theta, m, 1500)).epsilon(2e-4));
        }
}

TEST_CASE("the energy test's nodes integrate what phongAlbedo integrates", "[lab6]") {
    for (double theta : energyAngles())
        for (double m : energyExponents()) {
            const Vec3 n(0, 0, 1), wo(-std::sin(theta), 0, std::cos(theta));
            double sum = 0.0, total = 0.0;
            forEachLobeNode(theta, m, [&](const Vec3& wi, double w) {
                if (wi.z > 0.0) sum += w * phongLobeValue(m, n, wo, wi) * wi.z;
                total += w;
            });
            CHECK(sum == Approx(phongAlbedo(theta, m)).epsilon(1e-9));
            CHECK(sum <= 1.0 + 1e-9);
            CHECK(total <= kTwoPi + 1e-9); // at most the lobe's hemisphere
        }
}

TEST_CASE("the lobe's mean cosine with the normal is cos θr (n+1)/(n+2)", "[lab6]") {
    for (double theta : {0.0, 0.5, 1.2})
        for (double m : {1.0, 10.0, 1000.0}) {
            const double mean = lobeIntegral(
                theta, m,
                [m](double cosI, double cosA) {
                    return (m + 1.0) * kInv2Pi * std::pow(cosA, m) * cosI;
                },
                false);
            CHECK(mean == Approx(std::cos(theta) * (m + 1.0) / (m + 2.0)).epsilon(1e-9));
        }
}

TEST_CASE("the pdf test's nodes integrate the lobe's pdf to 1", "[lab6]") {
    for (double m : lobeExponents()) {
        double sum = 0.0;
        for (const ZNode& z : pdfNodes())
            if (z.z > 0.0) sum += kTwoPi * z.weight * (m + 1.0) * kInv2Pi * std::pow(z.z, m);
        CHECK(sum == Approx(1.0).epsilon(1e-9));
    }
}
