// Appendix B of Aksoy, Tamosiunaite, Wörgötter: one test per equation (B.1-B.7) on chains worked by
// hand in the comments, then the whole measure (identity, row permutation with ties, size penalty,
// symmetry) and the fast search against a brute force over every tied assignment.
#include <smx/sec/similarity.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <random>

using namespace smx::sec;

namespace {

std::vector<CompressedRow> rowsOf(const std::vector<std::string>& s)
{
    std::vector<CompressedRow> out;
    for (const auto& r : s)
        out.push_back(compressedRowFromString(r));
    return out;
}

} // namespace

TEST_CASE("compressed chain: changes as two-letter pairs, unchanged entries removed")
{
    // A N T T N A: changes A->N, N->T, (T->T removed), T->N, N->A.
    const Sec s = Sec::fromStrings({"ANTTNA", "NNNNNN", "TTAATT"});
    const auto c = compress(s);
    REQUIRE(c.size() == 3);
    CHECK(str(c[0]) == "AN NT TN NA");
    CHECK(c[1].empty()); // no change at all
    CHECK(str(c[2]) == "TA AT");
    CHECK(compressedRowFromString("AN NT") ==
          CompressedRow{{Relation::Absent, Relation::NotTouching}, {Relation::NotTouching, Relation::Touching}});
    CHECK_THROWS_WITH(compressedRowFromString("AN TT"), Catch::Contains("'TT' is not a change"));
    CHECK_THROWS_WITH(compressedRowFromString("ANT"), Catch::Contains("odd number"));
}

TEST_CASE("eq. B.1-B.2: the shorter row shifted gamma_b - gamma_a + 1 times, normalized by gamma_b")
{
    const CompressedRow longer = compressedRowFromString("AN NT TN NA"); // gamma_b = 4
    // a = AN NT (gamma_a = 2), 3 shifts:
    //   t=1: AN=AN, NT=NT -> 2 -> 100*2/4 = 50;  t=2: AN/NT, NT/TN -> 0;  t=3: AN/TN, NT/NA -> 0.
    CHECK(shiftSimilarities(compressedRowFromString("AN NT"), longer) == std::vector<double>{50, 0, 0});
    // a = NT TN matches only at the second shift: t=1: NT/AN, TN/NT -> 0; t=2: NT=NT, TN=TN -> 50; t=3: 0.
    CHECK(shiftSimilarities(compressedRowFromString("NT TN"), longer) == std::vector<double>{0, 50, 0});
    // a = NT TN NT (3) along AN NT TN NA NT (5): t=1: 0; t=2: NT, TN equal, NT/NA not -> 2/5 = 40;
    //   t=3: NT/TN, TN/NA no, NT=NT -> 1/5 = 20.
    const CompressedRow five = compressedRowFromString("AN NT TN NA NT");
    CHECK(shiftSimilarities(compressedRowFromString("NT TN NT"), five) == std::vector<double>{0, 40, 20});
    // "For the case gamma_a > gamma_b, a symmetrical procedure": the same set with the rows swapped.
    CHECK(shiftSimilarities(five, compressedRowFromString("NT TN NT")) == std::vector<double>{0, 40, 20});
    // M_{a,b} = max(F_{a,b}).
    CHECK(rowSimilarity(compressedRowFromString("NT TN NT"), five) == 40);
    CHECK(rowSimilarity(five, compressedRowFromString("NT TN NT")) == 40);
    CHECK(rowSimilarity(longer, longer) == 100);
    // Choice: two rows without a change are equal (100), one empty row matches nothing (0).
    CHECK(rowSimilarity({}, {}) == 100);
    CHECK(rowSimilarity({}, longer) == 0);
}

TEST_CASE("eq. B.3-B.4: spatial similarity from the mutual best row correspondences")
{
    // a: a0 = AN NT TN NA, a1 = NT TN, a2 = NT TN NT TN;  b: b0 = NT TN, b1 = AN NT TN NA, b2 = AN NT.
    // M by eq. B.1-B.2:
    //   a0-b0: NT TN at shift 2 of a0 -> 2/4 = 50;   a0-b1: equal -> 100;   a0-b2: AN NT at shift 1 -> 50
    //   a1-b0: equal -> 100;   a1-b1: 50 (as a0-b0);   a1-b2: NT/AN, TN/NT -> 0
    //   a2-b0: shift 1 -> 2/4 = 50;   a2-b1: no position equal -> 0;   a2-b2: shift 2, NT=NT -> 1/4 = 25
    const Matrix zeta = spatialSimilarityMatrix(rowsOf({"AN NT TN NA", "NT TN", "NT TN NT TN"}),
                                                rowsOf({"NT TN", "AN NT TN NA", "AN NT"}));
    CHECK(zeta == Matrix{{50, 100, 50}, {100, 50, 0}, {50, 0, 25}});
    // Row maxima 100 (b1), 100 (b0), 50 (b0); column maxima 100, 100, 50. a2's best (50 at b0) is not
    // b0's best (100), so eq. B.4 gives a2 no correspondence.
    CHECK(rowCorrespondences(zeta) == std::vector<std::vector<size_t>>{{1}, {0}, {}});
    // Eq. B.3: (100 + 100 + 0) / 3.
    CHECK(spatialSimilarity(zeta) == Approx(200.0 / 3));
    // Ties are all kept: both columns are a0's best and each column's best.
    const Matrix tied = {{100, 100}, {50, 50}};
    CHECK(rowCorrespondences(tied) == std::vector<std::vector<size_t>>{{0, 1}, {}});
    CHECK(spatialSimilarity(tied) == 50); // (100 + 0) / 2
    // Choice: the mean runs over the chain with fewer rows. a has 3 rows, b one: b0's best (100) is
    // mutual -> 100 / 1 = 100 (over a's rows it would be (100 + 100 + 0) / 3, and a sum over a's
    // tied rows divided by b's one row 200).
    CHECK(spatialSimilarity({{100}, {100}, {50}}) == 100);
    CHECK(spatialSimilarity({{100, 100, 50}}) == 100);
}

TEST_CASE("eq. B.5-B.6: temporal similarity, full column equality and the LCS ordering")
{
    // a: a0 = ANTN, a1 = NNTT -> columns (A,N) (N,N) (T,T) (N,T)
    // b: b0 = ANNTN, b1 = NNNTT -> columns (A,N) (N,N) (N,N) (T,T) (N,T)
    const Sec a = Sec::fromStrings({"ANTN", "NNTT"});
    const Sec b = Sec::fromStrings({"ANNTN", "NNNTT"});
    const std::vector<std::pair<size_t, size_t>> pairs = {{0, 0}, {1, 1}};
    const Matrix theta = temporalSimilarityMatrix(a, b, pairs);
    REQUIRE(theta.size() == 4);
    REQUIRE(theta[0].size() == 5);
    CHECK(theta[0][0] == 100); // (A,N) = (A,N)
    CHECK(theta[0][1] == 50);  // (A,N) vs (N,N): the second row agrees
    CHECK(theta[0][3] == 0);   // (A,N) vs (T,T)
    CHECK(theta[3][3] == 50);  // (N,T) vs (T,T)
    CHECK(theta[2][3] == 100); // (T,T)
    // LCS: (A,N)-0, (N,N)-1 or 2, (T,T)-3, (N,T)-4: all 4 columns of a, u = 4 -> 100.
    CHECK(lcsMatching(theta).size() == 4);
    CHECK(temporalSimilarity(theta) == 100);
    // The columns of a reversed: (N,T) (T,T) (N,N) (A,N) match b's columns 4, 3, 1|2, 0, a decreasing
    // order, so the LCS is 1 and psi_temporal = 100 * 1 / 4 = 25 (without the ordering it would be 100).
    const Sec reversed = Sec::fromStrings({"NTNA", "TTNN"});
    CHECK(temporalSimilarity(temporalSimilarityMatrix(reversed, b, pairs)) == 25);
    // Eq. B.6: L_i is 100 only for theta = 100. a: (A,N) (N,N); b: (A,T) (N,N):
    //   theta = [[(A,N)-(A,T) 50, (A,N)-(N,N) 50], [(N,N)-(A,T) 0, (N,N)-(N,N) 100]]
    // -> one column at 100 -> 50, not the (50 + 100) / 2 = 75 that the best theta per column would give.
    const Matrix partial =
        temporalSimilarityMatrix(Sec::fromStrings({"AN", "NN"}), Sec::fromStrings({"AN", "TN"}), pairs);
    CHECK(partial == Matrix{{50, 50}, {0, 100}});
    CHECK(temporalSimilarity(partial) == 50);
}

TEST_CASE("eq. B.7: the size penalty with rho")
{
    // 2x4 against 2x5 at psi_temporal 100, rho = 1 (the paper's): 8*100 / (8 + (10-8)/1) = 80.
    CHECK(sizePenalized(100, 2, 4, 2, 5, 1) == Approx(80));
    CHECK(sizePenalized(100, 2, 5, 2, 4, 1) == Approx(80)); // the smaller chain is r1 c1 either way
    // rho = 2 halves the penalty: 800 / (8 + 1) = 88.89.
    CHECK(sizePenalized(100, 2, 4, 2, 5, 2) == Approx(800.0 / 9));
    CHECK(sizePenalized(70, 3, 6, 3, 6, 1) == 70); // equal sizes: no penalty
    // Choice: r1 c1 is the smaller product even when rows and columns disagree (3x4 = 12 vs 2x5 = 10):
    // 10*60 / (10 + 2) = 50.
    CHECK(sizePenalized(60, 3, 4, 2, 5, 1) == Approx(50));
    CHECK(SimilarityParams{}.penalty_rho == 1);
}

TEST_CASE("similarity: identical chains give 100, and the fast path agrees with the equations")
{
    const Sec a = Sec::fromStrings({"ANTTNA", "NNNTTN", "AANTTN"});
    CHECK(similarity(a, a) == 100);
    const SimilarityDetail d = similarityDetail(a, a);
    CHECK(d.psi_spatial == 100);
    CHECK(d.psi_temporal == 100);
    CHECK(d.row_pairs == std::vector<std::pair<size_t, size_t>>{{0, 0}, {1, 1}, {2, 2}});
    CHECK(d.lcs.size() == 6);
    CHECK(d.search_complete);
    // The learner passes the measure as a std::function.
    const std::function<double(const Sec&, const Sec&)> f = [](const Sec& x, const Sec& y) { return similarity(x, y); };
    CHECK(f(a, a) == 100);
}

TEST_CASE("similarity: a permutation of rows gives 100, through tied correspondences")
{
    // ANTTNA and ANNTNA both compress to AN NT TN NA: zeta is 100 everywhere, each row of a ties with
    // both rows of b. Taking only the first tie (a0-b0, a1-b1) gives columns
    //   a: (A,A) (N,N) (T,N) (T,T) (N,N) (A,A)   b: (A,A) (N,N) (N,T) (T,T) (N,N) (A,A)
    // with LCS 5 -> 83.3; the right permutation (a0-b1, a1-b0) gives 100.
    const Sec a = Sec::fromStrings({"ANTTNA", "ANNTNA"});
    const Sec b = Sec::fromStrings({"ANNTNA", "ANTTNA"});
    const SimilarityDetail d = similarityDetail(a, b);
    CHECK(d.correspondences == std::vector<std::vector<size_t>>{{0, 1}, {0, 1}});
    CHECK(temporalSimilarity(temporalSimilarityMatrix(a, b, {{0, 0}, {1, 1}})) == Approx(500.0 / 6));
    CHECK(d.row_pairs == std::vector<std::pair<size_t, size_t>>{{0, 1}, {1, 0}});
    CHECK(similarity(a, b) == 100);
    CHECK(d.search_complete);
    // The cap on the search (not in the paper) is reported: one node is only the root.
    SimilarityParams capped;
    capped.max_search_nodes = 1;
    CHECK_FALSE(similarityDetail(a, b, capped).search_complete);
    // Five rows in reverse order, three of them tied.
    const Sec c = Sec::fromStrings({"ANTTNA", "ANNTNA", "ANTNNA", "NNTTTN", "TTTNNN"});
    Sec r = c;
    std::reverse(r.rows.begin(), r.rows.end());
    std::reverse(r.pairs.begin(), r.pairs.end());
    CHECK(similarity(c, r) == 100);
}

TEST_CASE("similarity: chains of different sizes get the penalty of eq. B.7")
{
    // b = a plus a row NNNTTN (NT TN), whose best M (50 against a's rows) is no mutual best: the two
    // rows of a match theirs, psi_temporal = 100, and eq. B.7: 12*100 / (12 + (18-12)/1) = 66.67.
    const Sec a = Sec::fromStrings({"ANTTNA", "NNTTTN"});
    const Sec b = Sec::fromStrings({"ANTTNA", "NNTTTN", "NNNTTN"});
    CHECK(similarity(a, b) == Approx(1200.0 / 18));
    CHECK(similarity(b, a) == Approx(1200.0 / 18));
    CHECK(similarity(a, b, SimilarityParams{2.0}) == Approx(1200.0 / 15)); // 12*100 / (12 + 6/2)
    // A column more (a key frame repeated) costs the same way: 2x6 vs 2x7, LCS 6 of u = 6 -> 100,
    // 12*100 / (12 + 2) = 85.71.
    const Sec longer = Sec::fromStrings({"ANTTTNA", "NNTTTTN"});
    CHECK(similarity(a, longer) == Approx(1200.0 / 14));
}

TEST_CASE("similarity: rows without a correspondence still count in the columns (putting vs taking)")
{
    // Putting and taking: the hand row ANTTNA in both; the object-support row NNNTTT (compressed NT)
    // against TTTNNN (TN). M(NT, TN) = 0 and M(NT, AN NT TN NA) = 25 < 100: the second rows have no
    // mutual best. Paired anyway (the only rows left), the columns of a are (A,N) (N,N) (T,N) (T,T)
    // (N,T) (A,T) and b's the same in reverse order: column i of a equals column 5 - i of b only, so
    // the LCS is 1 and psi = 100/6. Leaving the second rows out compared the hand rows alone: 100.
    const Sec putting = Sec::fromStrings({"ANTTNA", "NNNTTT"});
    const Sec taking = Sec::fromStrings({"ANTTNA", "TTTNNN"});
    const SimilarityDetail d = similarityDetail(putting, taking);
    CHECK(d.correspondences == std::vector<std::vector<size_t>>{{0}, {}});
    CHECK(d.row_pairs == std::vector<std::pair<size_t, size_t>>{{0, 0}, {1, 1}});
    CHECK(similarity(putting, taking) == Approx(100.0 / 6));
    CHECK(similarity(taking, putting) == Approx(100.0 / 6));
    CHECK(temporalSimilarity(temporalSimilarityMatrix(putting, taking, {{0, 0}})) == 100);
}

TEST_CASE("similarity: a row whose mutual best is taken by a tied row is paired with another row, not left out")
{
    // a: NNTN and NTTN both compress to NT TN; b: NNTN (NT TN) and AATN (AT TN). M = 100 for both rows of a
    // against b0, 50 against b1; b1's best is 50 < 100, so it is nobody's mutual best: both rows of a
    // have the one correspondence b0, a maximum assignment holds one of them, the other is paired with b1.
    //   a0-b0, a1-b1: columns of a (N,N) (N,T) (T,T) (N,N), of b (N,A) (N,A) (T,T) (N,N):
    //     a2 = b2, a0 = b3, a3 = b3, a1 matches nothing: LCS 2 ((2,2), (3,3)).
    //   a1-b0, a0-b1: columns of a (N,N) (T,N) (T,T) (N,N) against the same b: LCS 2 as well.
    // psi = 100 * 2 / 4 = 50, sizes equal. Leaving the second row of a out compared a0 with its copy b0:
    // 100, two different chains as equal.
    const Sec a = Sec::fromStrings({"NNTN", "NTTN"});
    const Sec b = Sec::fromStrings({"NNTN", "AATN"});
    const SimilarityDetail d = similarityDetail(a, b);
    CHECK(d.correspondences == std::vector<std::vector<size_t>>{{0}, {0}});
    CHECK(d.row_pairs.size() == 2);
    CHECK(d.psi_temporal == Approx(50));
    CHECK(similarity(a, b) == Approx(50));
    CHECK(similarity(b, a) == Approx(50));
    CHECK(temporalSimilarity(temporalSimilarityMatrix(a, b, {{0, 0}})) == 100);
}

TEST_CASE("similarity: empty chains")
{
    const Sec empty;
    const Sec a = Sec::fromStrings({"ANTNA"});
    CHECK(similarity(empty, empty) == 100);
    CHECK(similarity(a, empty) == 0);
    CHECK(similarity(empty, a) == 0);
}

namespace {

// The reference, through the public functions, penalized by eq. B.7.
double bruteForceFrom(const Sec& a, const Sec& b);

// The rows of the chain with fewer rows are paired (a when both have as many).
double bruteForce(const Sec& a0, const Sec& b0)
{
    return a0.rowCount() <= b0.rowCount() ? bruteForceFrom(a0, b0) : bruteForceFrom(b0, a0);
}

// Every injective pairing of a's rows with b's rows; among those with the most eq. B.4 correspondences
// (mutual best pairs), the longest LCS (README, Choices: no row of the smaller chain is left out).
double bruteForceFrom(const Sec& a, const Sec& b)
{
    const Matrix zeta = spatialSimilarityMatrix(compress(a), compress(b));
    const auto corr = rowCorrespondences(zeta);
    const auto mutual = [&](size_t i, size_t j) { return std::count(corr[i].begin(), corr[i].end(), j) > 0; };
    std::vector<char> used(b.rowCount(), 0);
    std::vector<std::pair<size_t, size_t>> cur;
    size_t most = 0;
    double best = 0;
    std::function<void(size_t, size_t)> go = [&](size_t i, size_t m) {
        if (i == a.rowCount()) {
            const double t = temporalSimilarity(temporalSimilarityMatrix(a, b, cur));
            if (m > most) most = m, best = t;
            else if (m == most) best = std::max(best, t);
            return;
        }
        for (size_t j = 0; j < b.rowCount(); ++j)
            if (!used[j]) {
                used[j] = 1;
                cur.emplace_back(i, j);
                go(i + 1, m + (mutual(i, j) ? 1 : 0));
                cur.pop_back();
                used[j] = 0;
            }
    };
    go(0, 0);
    return sizePenalized(best, a.rowCount(), a.columnCount(), b.rowCount(), b.columnCount(), 1);
}

Sec randomSec(std::mt19937& rng, size_t rows, size_t columns)
{
    std::vector<std::string> s(rows, std::string(columns, 'N'));
    const char rel[] = {'A', 'N', 'T'};
    for (auto& row : s) {
        // Piecewise constant rows so that compressed rows tie often.
        char cur = rel[rng() % 3];
        for (auto& c : row) {
            if (rng() % 3 == 0) cur = rel[rng() % 3];
            c = cur;
        }
    }
    return Sec::fromStrings(s);
}

} // namespace

TEST_CASE("similarity: the branch and bound equals the brute force over all tied assignments, and is symmetric")
{
    std::mt19937 rng(6);
    for (int n = 0; n < 400; ++n) {
        const bool wide = n % 10 == 0; // more than 64 columns: several words per column mask
        const Sec a = randomSec(rng, 1 + rng() % 5, wide ? 60 + rng() % 20 : 2 + rng() % 8);
        const Sec b = randomSec(rng, 1 + rng() % 5, wide ? 60 + rng() % 20 : 2 + rng() % 8);
        INFO("a:\n" << a.str() << "b:\n" << b.str());
        const double s = similarity(a, b);
        CHECK(s == Approx(bruteForce(a, b)));
        CHECK(similarity(b, a) == Approx(s));
        const SimilarityDetail d = similarityDetail(a, b);
        CHECK(d.psi_final == s);
        CHECK(temporalSimilarity(d.zeta_temporal) == Approx(d.psi_temporal));
    }
}

// The 10 x 20 speed target is checked by tools/bench/sec_bench.cpp (smx_bench_sec), not here.
