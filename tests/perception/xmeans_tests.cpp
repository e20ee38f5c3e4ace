// x-means on changed points (section III-C: 2-5 clusters chosen by BIC).
#include <smx/perception/xmeans.h>

#include <catch2/catch.hpp>

#include <random>

using namespace smx::perception;

namespace {

std::vector<Eigen::Vector3f> blobs(const std::vector<Eigen::Vector3f>& centres, int each, float sigma)
{
    std::mt19937 rng(7);
    std::normal_distribution<float> n(0, sigma);
    std::vector<Eigen::Vector3f> pts;
    for (const auto& c : centres)
        for (int i = 0; i < each; ++i) pts.push_back(c + Eigen::Vector3f(n(rng), n(rng), n(rng)));
    return pts;
}

}  // namespace

TEST_CASE("x-means finds the number of well separated clusters between 2 and 5")
{
    for (int k = 2; k <= 5; ++k) {
        std::vector<Eigen::Vector3f> centres;
        for (int j = 0; j < k; ++j) centres.push_back(Eigen::Vector3f(0.2f * j, 0.1f * (j % 2), 0.8f));
        const auto pts = blobs(centres, 150, 0.01f);
        const Clustering c = xmeans(pts);
        INFO("k = " << k);
        CHECK(c.k == k);
        // Every blob in one cluster.
        for (int j = 0; j < k; ++j)
            for (int i = 1; i < 150; ++i) CHECK(c.assignment[j * 150 + i] == c.assignment[j * 150]);
    }
}

TEST_CASE("x-means is deterministic and handles too few points")
{
    const auto pts = blobs({{0, 0, 1}, {0.3f, 0, 1}, {0, 0.3f, 1}}, 50, 0.02f);
    CHECK(xmeans(pts).assignment == xmeans(pts).assignment);
    CHECK(xmeans({Eigen::Vector3f(0, 0, 1)}).k == 0);
    CHECK(xmeans({}).k == 0);
    CHECK(xmeans({Eigen::Vector3f(0, 0, 1), Eigen::Vector3f(0, 0, 1)}).k <= 2);
}
