#include "mc/rng.h"
#include "mclab_catch.h"

#include <cmath>
#include <set>

using mc::Rng;

TEST_CASE("PCG32 reproduces the reference implementation's published sequence", "[rng]") {
    // pcg32-demo.c of pcg-c-basic, seeded pcg32_srandom_r(42, 54).
    Rng rng(42u, 54u);
    const std::uint32_t expected[] = {0xa15c02b7, 0x7b47f409, 0xba1d3330,
                                      0x83d2f293, 0xbfa4784b, 0xcbed606e};
    for (std::uint32_t e : expected)
        CHECK(rng.nextUInt32() == e);
}

TEST_CASE("uniform() lies in the unit interval, 1 excluded, and has the right mean", "[rng]") {
    Rng rng(7, 3);
    const int n = 1000000;
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
        double u = rng.uniform();
        REQUIRE(u >= 0.0);
        REQUIRE(u < 1.0);
        sum += u;
    }
    // Mean of n uniforms has sd sqrt(1/12/n) = 2.9e-4; 6 sd: false-failure probability 2e-9.
    CHECK(std::fabs(sum / n - 0.5) < 6.0 * std::sqrt(1.0 / 12.0 / n));
}

TEST_CASE("uniformInt stays below its bound and hits every value", "[rng]") {
    Rng rng(1, 1);
    int counts[7] = {};
    for (int i = 0; i < 70000; ++i) {
        std::uint32_t v = rng.uniformInt(7);
        REQUIRE(v < 7u);
        ++counts[v];
    }
    // Each count is Binomial(70000, 1/7): mean 10000, sd 92.6; 6 sd per value, 7 values:
    // false-failure probability below 1.4e-8.
    for (int c : counts)
        CHECK(std::abs(c - 10000) < 6 * 93);
}

TEST_CASE("distinct streams and distinct pixel samples give distinct sequences", "[rng]") {
    std::set<std::uint32_t> firsts;
    for (std::uint64_t pixel = 0; pixel < 64; ++pixel)
        for (std::uint64_t sample = 0; sample < 64; ++sample)
            firsts.insert(Rng::forPixelSample(1, pixel, sample).nextUInt32());
    // 4096 draws of 32-bit values: a collision has probability 4096²/2^33 = 0.002, so allow a few.
    CHECK(firsts.size() >= 4090);

    Rng a = Rng::forPixelSample(5, 10, 3), b = Rng::forPixelSample(5, 10, 3);
    for (int i = 0; i < 100; ++i)
        REQUIRE(a.nextUInt32() == b.nextUInt32());
    Rng c = Rng::forPixelSample(6, 10, 3);
    Rng d = Rng::forPixelSample(5, 10, 3);
    int same = 0;
    for (int i = 0; i < 100; ++i)
        same += c.nextUInt32() == d.nextUInt32();
    CHECK(same < 3);
}

TEST_CASE("consecutive samples of neighbouring pixels are uncorrelated", "[rng]") {
    // Correlation between the first uniform of pixel i and of pixel i+1, over 100000 pixels:
    // sd of the sample correlation is 1/sqrt(n) = 0.0032; 6 sd: false-failure probability 2e-9.
    const int n = 100000;
    double sx = 0, sy = 0, sxy = 0, sxx = 0, syy = 0;
    for (int i = 0; i < n; ++i) {
        double x = Rng::forPixelSample(9, std::uint64_t(i), 0).uniform();
        double y = Rng::forPixelSample(9, std::uint64_t(i) + 1, 0).uniform();
        sx += x, sy += y, sxy += x * y, sxx += x * x, syy += y * y;
    }
    double cov = sxy / n - sx / n * sy / n;
    double corr = cov / std::sqrt((sxx / n - sx * sx / n / n) * (syy / n - sy * sy / n / n));
    CHECK(std::fabs(corr) < 6.0 / std::sqrt(double(n)));
}

TEST_CASE("Generators compare equal exactly when they will produce the same numbers", "[rng]") {
    Rng a(7, 3), b(7, 3), otherStream(7, 4);
    CHECK(a == b);
    CHECK(a != otherStream);
    a.uniform();
    CHECK(a != b);
    b.uniform();
    CHECK(a == b);
}
