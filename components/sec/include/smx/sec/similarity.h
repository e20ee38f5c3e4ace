// Semantic similarity of two event chains (Aksoy, Tamosiunaite, Wörgötter, appendix B): the compressed
// chain, row matching by the shifted sub-string search (eq. B.1-B.2), the spatial similarity with the
// mutual-best rule (eq. B.3-B.4), the column (temporal) similarity with the LCS ordering (eq. B.5-B.6)
// and the size penalty (eq. B.7). Every step is a function of its own so tests can check each
// equation; similarity() runs them all without building the intermediate matrices. The choices where
// the paper is ambiguous are listed in components/sec/README.md ("Choices").
#pragma once

#include <smx/sec/sec.h>

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace smx::sec {

struct SimilarityParams
{
    // Appendix B, after eq. B.7: "calculated as 78% ... with rho = 1".
    double penalty_rho = 1.0;
    // Not in the paper: a bound on the search over the tied row correspondences ("all existing
    // permutations need to be considered"); counted in search nodes. The search is a branch and bound
    // that is exact whenever it ends below this bound (SimilarityDetail::search_complete).
    size_t max_search_nodes = 100000;
};

// Appendix B: a relational change r_ij in {AN, AT, NA, NT, TA, TN}.
struct Change
{
    Relation from = Relation::Absent;
    Relation to = Relation::Absent;
    bool operator==(const Change& o) const { return from == o.from && to == o.to; }
    bool operator!=(const Change& o) const { return !(*this == o); }
};
using CompressedRow = std::vector<Change>;
using Matrix = std::vector<std::vector<double>>;

// Appendix B: "substitute changes by combining their values into a two-digit format ... When nothing
// has changed, a double digit like TT is removed." A row without a change compresses to nothing.
CompressedRow compressRow(const std::vector<Relation>& row);
std::vector<CompressedRow> compress(const Sec& s); // xi_c of xi_o
// "AN NT TN NA"; parse throws std::invalid_argument for anything but pairs of A, N, T that change.
std::string str(const CompressedRow& row);
CompressedRow compressedRowFromString(const std::string& s);

// Eq. B.1-B.2: F_{a,b}, the similarity f_t for every shift t of the shorter row along the longer one,
// normalized by the longer row's length. Empty when either row is empty.
std::vector<double> shiftSimilarities(const CompressedRow& a, const CompressedRow& b);
// M_{a,b} = max(F_{a,b}); 100 for two empty rows, 0 for one empty row (README, Choices).
double rowSimilarity(const CompressedRow& a, const CompressedRow& b);
// zeta_spatial: M_{i,j} for every row i of a and row j of b (a.size() x b.size()).
Matrix spatialSimilarityMatrix(const std::vector<CompressedRow>& a, const std::vector<CompressedRow>& b);
// Eq. B.4: for every row i of a, every row j of b with M_{i,j} = max_j M_{i,j} = max_t M_{t,j}
// (all ties kept, ascending).
std::vector<std::vector<size_t>> rowCorrespondences(const Matrix& zeta_spatial);
// Eq. B.3: the mean over the rows of the chain with fewer rows of their best M when that best is
// mutual (B.4); rows without a mutual best count 0.
double spatialSimilarity(const Matrix& zeta_spatial);

// zeta_temporal: theta_{i,j}, the percentage of the corresponding rows (row_pairs: row of a, row of b)
// on which column i of a and column j of b agree (a.columnCount() x b.columnCount()). 0 everywhere
// when row_pairs is empty.
Matrix temporalSimilarityMatrix(const Sec& a, const Sec& b, const std::vector<std::pair<size_t, size_t>>& row_pairs);
// The longest common subsequence of the columns, two columns matching when theta = 100: the matched
// (column of a, column of b) pairs in increasing order.
std::vector<std::pair<size_t, size_t>> lcsMatching(const Matrix& zeta_temporal);
// Eq. B.5-B.6: 100 * |LCS| / u with u the smaller column count (README, Choices).
double temporalSimilarity(const Matrix& zeta_temporal);
// Eq. B.7: psi_final = r1 c1 psi_temporal / (r1 c1 + (r2 c2 - r1 c1) / rho), r1 c1 the smaller size.
double sizePenalized(double psi_temporal, size_t rows_a, size_t columns_a, size_t rows_b, size_t columns_b, double rho);

struct SimilarityDetail
{
    Matrix zeta_spatial; // rows of a x rows of b
    double psi_spatial = 0;
    std::vector<std::vector<size_t>> correspondences; // eq. B.4, per row of a
    std::vector<std::pair<size_t, size_t>> row_pairs; // the best assignment: (row of a, row of b)
    Matrix zeta_temporal;                             // for row_pairs
    std::vector<std::pair<size_t, size_t>> lcs;       // matched columns for row_pairs
    double psi_temporal = 0;
    double psi_final = 0;
    size_t search_nodes = 0;
    bool search_complete = true;
};
SimilarityDetail similarityDetail(const Sec& a, const Sec& b, const SimilarityParams& p = {});
// Percent, 0..100; symmetric in a and b.
double similarity(const Sec& a, const Sec& b, const SimilarityParams& p = {});

} // namespace smx::sec
