// Section III-H: the forest grows exactly 100 trees, predicts the object with most votes and its vote
// ratio, ranks the others, saves and loads; bad training input is named.
#include <smx/multiview/forest.h>

#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <random>

using namespace smx::multiview;

namespace {

// Three objects, each a bump at its own place in 20 features, with noise.
std::vector<float> sample(int object, std::mt19937& rng)
{
    std::normal_distribution<float> g(0, 0.05f);
    std::vector<float> f(20);
    for (size_t i = 0; i < f.size(); ++i)
        f[i] = std::max(0.0f, g(rng) + (static_cast<int>(i) / 6 == object ? 1.0f : 0.0f));
    return f;
}

} // namespace

TEST_CASE("forest: 100 trees, the most voted object and its ratio, saved and loaded")
{
    std::mt19937 rng(3);
    std::vector<std::vector<float>> x;
    std::vector<int> y;
    for (int k = 0; k < 10; ++k)
        for (int object : {0, 1, 2}) {
            x.push_back(sample(object, rng));
            y.push_back(10 + object); // labels need not start at 0
        }
    ObjectForest f;
    f.train(x, y);
    CHECK(f.treeCount() == 100);
    CHECK(f.featureCount() == 20);
    int right = 0;
    for (int k = 0; k < 30; ++k) {
        const int object = k % 3;
        const Prediction p = f.predict(sample(object, rng));
        right += p.label == 10 + object ? 1 : 0;
        CHECK(p.confidence > 0);
        CHECK(p.confidence <= 1);
        float total = 0;
        for (const auto& [label, ratio] : p.ranked)
            total += ratio;
        CHECK(total == Approx(1).margin(1e-4)); // every tree votes once
        CHECK(p.ranked.front().first == p.label);
    }
    CHECK(right >= 28);
    const std::string file = (std::filesystem::temp_directory_path() / "smx_multiview_forest_test.yml").string();
    f.save(file);
    ObjectForest g;
    g.load(file);
    const auto probe = sample(1, rng);
    CHECK(g.predict(probe).label == f.predict(probe).label);
    CHECK(g.predict(probe).confidence == f.predict(probe).confidence);
    std::remove(file.c_str());
    CHECK_THROWS_WITH(g.predict(std::vector<float>(3, 0)), Catch::Contains("3 features, trained on 20"));
}

TEST_CASE("forest: bad training input and files are named")
{
    ObjectForest f;
    CHECK_THROWS_AS(f.predict({1, 2}), std::logic_error);
    CHECK_THROWS_WITH(f.train({{1, 2}, {3, 4}}, {1, 1}), Catch::Contains("two objects"));
    CHECK_THROWS_WITH(f.train({{1, 2}, {3}}, {1, 2}), Catch::Contains("row 1 has 1 features"));
    CHECK_THROWS_WITH(f.train({{1, 2}, {3, 4}}, {1, -2}), Catch::Contains("negative"));
    CHECK_THROWS_WITH(f.load("/nonexistent/forest.yml"), Catch::Contains("/nonexistent/forest.yml"));
}
