// Section 3.4.1 (eq. 2-10) on small similarity matrices worked out by hand in the comments.
#include <smx/sec/threshold.h>

#include <catch2/catch.hpp>

using namespace smx::sec;
using Catch::Detail::Approx;

namespace {

// Three models: m1 and m2 are 80 % similar, m3 30 % to both (Fig. 3's purple box: cutting, chopping,
// stirring). The upper triangle with the diagonal: 100, 80, 30, 100, 30, 100; eta = 3 * 4 / 2 = 6.
const SimilarityMatrix kThree = {{100, 80, 30}, {80, 100, 30}, {30, 30, 100}};

} // namespace

TEST_CASE("threshold: bins of size phi = 10 numbered 1..10, 100 in the last")
{
    CHECK(binCount(10) == 10);
    CHECK(binCount(30) == 4);
    CHECK(binOf(0, 10) == 1);
    CHECK(binOf(9.99, 10) == 1);
    CHECK(binOf(30, 10) == 4);
    CHECK(binOf(89.9, 10) == 9);
    CHECK(binOf(90, 10) == 10);
    CHECK(binOf(100, 10) == 10);
}

TEST_CASE("threshold: the normalized histogram of the upper triangle with the diagonal (eq. 2-4)")
{
    // 30 -> bin 4 (twice), 80 -> bin 9, 100 -> bin 10 (three times): h4 = 2/6, h9 = 1/6, h10 = 3/6.
    const std::vector<double> h = similarityHistogram(kThree);
    REQUIRE(h.size() == 10);
    CHECK(h[3] == Approx(2.0 / 6));
    CHECK(h[8] == Approx(1.0 / 6));
    CHECK(h[9] == Approx(3.0 / 6));
    CHECK(h[0] + h[1] + h[2] + h[4] + h[5] + h[6] + h[7] == 0);
    CHECK_THROWS_WITH(similarityHistogram({{100, 80}}), Catch::Contains("row 0 has 2 values, expected 1"));
    CHECK_THROWS_WITH(similarityHistogram({{100, 120}, {120, 100}}), Catch::Contains("(0, 1) = 120"));
}

TEST_CASE("threshold: Otsu's k* and tau worked by hand (eq. 5-10)")
{
    // mu_T = 4 * 2/6 + 9 * 1/6 + 10 * 3/6 = 47/6 (eq. 7).
    // k = 4..8: omega = 1/3, mu = 4/3 = 24/18; mu_T omega - mu = 47/18 - 24/18 = 23/18;
    //   sigma^2 = (23/18)^2 / (1/3 * 2/3) = 529/324 * 9/2 = 529/72 = 7.3472 (eq. 8).
    // k = 9: omega = 1/2, mu = 24/18 + 27/18 = 17/6; 47/12 - 34/12 = 13/12; (13/12)^2 / (1/4) = 169/36 = 4.694.
    // k = 1..3: omega = 0, undefined, skipped. k* = 4, the first of the equal maxima 4..8 (eq. 9).
    const std::vector<double> h = similarityHistogram(kThree);
    CHECK(betweenClassVariance(h, 4) == Approx(529.0 / 72));
    CHECK(betweenClassVariance(h, 8) == Approx(529.0 / 72));
    CHECK(betweenClassVariance(h, 9) == Approx(169.0 / 36));
    CHECK(betweenClassVariance(h, 2) == 0);
    CHECK(otsuThreshold(h) == 4);
    // Eq. 10, the values right of bin k* = 4 (bins 5..10): (80 + 3 * 100) / 4 = 95. (Read from bin k* on,
    // the two 30s would count too: 440 / 6 = 73.3 -- LEARNING.md, "Threshold".)
    CHECK(tauRightOf(kThree, 4) == Approx(95));
    CHECK(tauRightOf(kThree, 3) == Approx(440.0 / 6));
    const Threshold t = computeThreshold(kThree);
    CHECK(t.k_star == 4);
    CHECK(t.tau == Approx(95));
}

TEST_CASE("threshold: only the values right of bin k* count for tau, not those in it")
{
    // Four models, off-diagonal 90 (0,1), 60 (0,2), 20 (0,3), 95 (1,2), 62 (1,3), 64 (2,3).
    // Bins: 20 -> 3; 60, 62, 64 -> 7; 90, 95 and the four 100 -> 10. eta = 10: h3 = .1, h7 = .3, h10 = .6.
    // mu_T = .3 + 2.1 + 6 = 8.4.
    // k = 3..6: omega = .1, mu = .3: (.84 - .3)^2 / (.1 * .9) = .2916 / .09 = 3.24.
    // k = 7..9: omega = .4, mu = 2.4: (3.36 - 2.4)^2 / (.4 * .6) = .9216 / .24 = 3.84  -> k* = 7.
    // tau = the values right of bin 7: (90 + 95 + 4 * 100) / 6 = 585 / 6 = 97.5 (with bin 7 it would be
    // 771 / 9 = 85.7, with the 20 too 79.1).
    const SimilarityMatrix z = {{100, 90, 60, 20}, {90, 100, 95, 62}, {60, 95, 100, 64}, {20, 62, 64, 100}};
    const Threshold t = computeThreshold(z);
    CHECK(betweenClassVariance(t.histogram, 3) == Approx(3.24));
    CHECK(betweenClassVariance(t.histogram, 7) == Approx(3.84));
    CHECK(t.k_star == 7);
    CHECK(t.tau == Approx(97.5));
    CHECK(t.tau != Approx(771.0 / 9));
}

TEST_CASE("threshold: degenerate matrices, one model is 100, two models 80 % alike give 100")
{
    // Empty: the initial tau of Fig. 4 (c).
    CHECK(computeThreshold({}).tau == 100);
    CHECK(computeThreshold({}).k_star == 0);
    // One model: only phi_11 = 100, every value in bin 10, sigma^2 undefined everywhere: k* = 10, tau = 100.
    const Threshold one = computeThreshold({{100}});
    CHECK(one.k_star == 10);
    CHECK(one.tau == 100);
    // Fig. 3's gray box (paper: "80 % ... less than tau estimated as 90 %"): 100, 80, 100 -> h9 = 1/3,
    // h10 = 2/3; only k = 9 is defined, k* = 9, tau = the two 100 right of it = 100: the second sample
    // starts a model, as in the paper.
    const Threshold two = computeThreshold({{100, 80}, {80, 100}});
    CHECK(two.k_star == 9);
    CHECK(two.tau == 100);
    // Every value in bin 10 but not all 100: k* = 10, nothing right of it: the mean of bin 10.
    const Threshold close = computeThreshold({{100, 95}, {95, 100}});
    CHECK(close.k_star == 10);
    CHECK(close.tau == Approx(295.0 / 3));
    CHECK_THROWS(otsuThreshold(std::vector<double>(10, 0.0)));
}
