// SEC similarity benchmark (issue 6): appendix B's measure of two manipulation-like chains, the
// branch and bound of smx_sec against the exhaustive search the paper describes ("all existing
// permutations need to be considered"), side by side on 6 x 20 chains, and the 10 x 20 target
// (under 50 us a pair). Prints the figures; the exit status is 0 unless the target is missed.
#include <smx/sec/similarity.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <random>
#include <string>
#include <vector>

using namespace smx::sec;

namespace {

// Rows A..N..T..N..A with random change times (most compress alike, so correspondences tie a lot),
// and a copy with rows shuffled and two relations flipped.
std::pair<Sec, Sec> chainPair(std::mt19937& rng, int rows)
{
    std::vector<std::string> r;
    for (int i = 0; i < rows; ++i) {
        const int c0 = 1 + int(rng() % 4), c1 = 5 + int(rng() % 4), c2 = 10 + int(rng() % 4), c3 = 15 + int(rng() % 4);
        std::string s;
        for (int c = 0; c < 20; ++c)
            s += c < c0 ? 'A' : c < c1 ? 'N' : c < c2 ? 'T' : c < c3 ? 'N' : 'A';
        r.push_back(s);
    }
    std::vector<std::string> o = r;
    std::shuffle(o.begin(), o.end(), rng);
    o[1][9] = o[1][9] == 'T' ? 'N' : 'T';
    o[size_t(rows - 1)][12] = o[size_t(rows - 1)][12] == 'T' ? 'N' : 'T';
    return {Sec::fromStrings(r), Sec::fromStrings(o)};
}

// The exhaustive search: every pairing of the rows (equal row counts here), of those with the most eq. B.4
// correspondences the longest LCS (eq. B.5-B.6), as components/sec/README.md ("Choices") defines it.
double exhaustive(const Sec& a, const Sec& b)
{
    const auto corr = rowCorrespondences(spatialSimilarityMatrix(compress(a), compress(b)));
    std::vector<char> used(b.rowCount(), 0);
    std::vector<std::pair<size_t, size_t>> cur;
    double best = 0;
    size_t most = 0;
    std::function<void(size_t, size_t)> go = [&](size_t i, size_t mutual) {
        if (i == a.rowCount()) {
            const double t = temporalSimilarity(temporalSimilarityMatrix(a, b, cur));
            if (mutual > most) most = mutual, best = t;
            else if (mutual == most) best = std::max(best, t);
            return;
        }
        for (size_t j = 0; j < b.rowCount(); ++j)
            if (!used[j]) {
                const bool m = std::find(corr[i].begin(), corr[i].end(), j) != corr[i].end();
                used[j] = 1, cur.emplace_back(i, j);
                go(i + 1, mutual + (m ? 1 : 0));
                used[j] = 0, cur.pop_back();
            }
    };
    go(0, 0);
    return sizePenalized(best, a.rowCount(), a.columnCount(), b.rowCount(), b.columnCount(), 1);
}

template <typename F> double microsPerPair(const std::vector<std::pair<Sec, Sec>>& pairs, int repeat, F f, double& sum)
{
    sum = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < repeat; ++k)
        for (const auto& [a, b] : pairs)
            sum += f(a, b);
    return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() /
           double(repeat * pairs.size());
}

} // namespace

int main(int argc, char** argv)
{
    CLI::App app{"SEC similarity (appendix B): branch and bound vs exhaustive search, and the 10 x 20 target"};
    int pairs = 100, repeat = 100;
    app.add_option("--pairs", pairs, "chain pairs")->check(CLI::Range(1, 100000))->capture_default_str();
    app.add_option("--repeat", repeat, "passes over them")->check(CLI::Range(1, 100000))->capture_default_str();
    CLI11_PARSE(app, argc, argv);

    std::mt19937 rng(1);
    std::vector<std::pair<Sec, Sec>> small, target;
    for (int i = 0; i < pairs; ++i) {
        small.push_back(chainPair(rng, 6));
        target.push_back(chainPair(rng, 10));
    }
    double sumFast = 0, sumSlow = 0, sumTarget = 0;
    const auto fast = [](const Sec& a, const Sec& b) { return similarity(a, b); };
    const double fastUs = microsPerPair(small, repeat, fast, sumFast);
    const double slowUs = microsPerPair(small, std::max(1, repeat / 20), exhaustive, sumSlow);
    const double targetUs = microsPerPair(target, repeat, fast, sumTarget);
    fmt::print("6 x 20 chains, {} pairs: branch and bound {:.2f} us, exhaustive {:.2f} us a pair ({:.1f}x); mean "
               "similarity {:.2f} vs {:.2f}\n",
               pairs, fastUs, slowUs, slowUs / fastUs, sumFast / (repeat * pairs), sumSlow / (std::max(1, repeat / 20) * pairs));
    const bool ok = targetUs < 50;
    fmt::print("10 x 20 chains, {} pairs x {}: {:.2f} us a pair (target < 50 us) {}\n", pairs, repeat, targetUs,
               ok ? "PASS" : "MISS");
    return ok ? 0 : 1;
}
