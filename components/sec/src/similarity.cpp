#include <smx/sec/similarity.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <stdexcept>

namespace smx::sec {

namespace {

int relationIndex(Relation r)
{
    return r == Relation::Absent ? 0 : r == Relation::NotTouching ? 1 : 2;
}

// The number of equal entries at the best shift of the shorter row along the longer one (eq. B.1-B.2
// without the normalization); the caller divides by the longer length.
template <typename T> size_t bestShiftMatches(const T* a, size_t na, const T* b, size_t nb)
{
    if (na > nb) { // "a symmetrical procedure is performed by interchanging all indices"
        std::swap(a, b);
        std::swap(na, nb);
    }
    size_t best = 0;
    for (size_t t = 0; t + na <= nb; ++t) { // t in [1, gamma_b - gamma_a + 1], from 0 here
        size_t matches = 0;
        for (size_t i = 0; i < na; ++i)
            matches += a[i] == b[i + t]; // eq. B.2: delta_i
        best = std::max(best, matches);
    }
    return best;
}

double percentOfLonger(size_t matches, size_t na, size_t nb)
{
    const size_t longer = std::max(na, nb);
    if (longer == 0) return 100; // two rows without a change are the same (README, Choices)
    return 100.0 * double(matches) / double(longer);
}

// Scratch memory reused across calls so similarity() allocates nothing once warm.
struct Workspace
{
    std::vector<uint8_t> codes_a, codes_b; // compressed rows, change = 3 * from + to
    std::vector<uint32_t> offsets_a, offsets_b;
    std::vector<double> zeta, row_max, column_max;
    std::vector<uint32_t> candidates, candidate_offsets; // per row of the chain with fewer rows
    std::vector<uint64_t> masks;                         // per row of b and relation: columns of b holding it
    std::vector<uint64_t> levels;                        // the column-match matrix at every search depth
    std::vector<uint64_t> lcs_v;
    std::vector<uint32_t> representative; // first row of the other chain with the same original row
    std::vector<int> assign, best_assign, match_of_other;
    std::vector<char> used, visited, decided;
    std::vector<std::pair<int, uint32_t>> branch; // per depth: (LCS, candidate) of the row branched on
    std::vector<uint64_t> filtered;               // per depth: the column matches the relation counts allow
    std::vector<int> count_a, count_b;            // per column and relation: rows still to pair
    std::vector<uint64_t> by;                     // countFilter's masks per relation and count
};

void compressInto(const Sec& s, std::vector<uint8_t>& codes, std::vector<uint32_t>& offsets)
{
    codes.clear();
    offsets.clear();
    offsets.push_back(0);
    for (const auto& row : s.rows) {
        for (size_t j = 1; j < row.size(); ++j)
            if (row[j] != row[j - 1]) codes.push_back(uint8_t(3 * relationIndex(row[j - 1]) + relationIndex(row[j])));
        offsets.push_back(uint32_t(codes.size()));
    }
}

// The search over the pairings of the rows of the chain with fewer rows ("X") with rows of the other
// ("Y") that hold the most eq. B.4 correspondences, for the longest LCS of fully equal columns (eq.
// B.5-B.6). Branch and bound: each further pair only removes column matches, and the relation counts of
// the rows still to pair remove more (countFilter), so the LCS at a node bounds every completion; the
// search branches on the row with the fewest free options and tries them best first.
class AssignmentSearch
{
  public:
    AssignmentSearch(const Sec& a, const Sec& b, bool x_is_a, size_t nx, size_t ny, size_t v, size_t k,
                     size_t max_nodes, Workspace& ws)
        : a_(a), b_(b), x_is_a_(x_is_a), nx_(nx), ny_(ny), u_(a.columnCount()), v_(v), w_((v + 63) / 64), k_(k),
          max_nodes_(max_nodes), target_(int(std::min(u_, v_))), ws_(ws)
    {
        ws_.levels.assign((nx_ + 1) * u_ * w_, 0);
        ws_.filtered.assign((nx_ + 1) * u_ * w_, 0);
        ws_.count_a.assign(u_ * 3, 0);
        ws_.count_b.assign(v_ * 3, 0);
        for (const auto& row : a_.rows)
            for (size_t ci = 0; ci < u_; ++ci)
                ++ws_.count_a[ci * 3 + size_t(relationIndex(row[ci]))];
        for (const auto& row : b_.rows)
            for (size_t cj = 0; cj < v_; ++cj)
                ++ws_.count_b[cj * 3 + size_t(relationIndex(row[cj]))];
        for (size_t ci = 0; ci < u_; ++ci)
            for (size_t w = 0; w < w_; ++w)
                ws_.levels[ci * w_ + w] = w + 1 < w_ || v_ % 64 == 0 ? ~uint64_t(0) : (uint64_t(1) << (v_ % 64)) - 1;
        ws_.assign.assign(nx_, -1);
        ws_.best_assign.assign(nx_, -1);
        ws_.decided.assign(nx_, 0);
        ws_.branch.resize((nx_ + 1) * (ny_ + 1));
        for (size_t y = 0; y < ny_ && !duplicates_; ++y)
            duplicates_ = ws_.representative[y] != y;
        ws_.lcs_v.assign(w_, 0);
    }

    void run() { search(0, 0, ws_.levels.data()); }
    int best() const { return best_; }
    size_t nodes() const { return nodes_; }
    bool complete() const { return complete_; }

  private:
    // Hyyro's bit-parallel LCS over an arbitrary match matrix: rows ci of E (w words, bits = columns of
    // b), optionally restricted by the pair (ia, jb); V' = (V + (V & M)) | (V & ~M), the LCS is the
    // number of zero bits of V.
    int lcs(const uint64_t* e, const std::vector<Relation>* row_a = nullptr, size_t jb = 0) const
    {
        uint64_t* vv = ws_.lcs_v.data();
        std::fill(vv, vv + w_, ~uint64_t(0));
        for (size_t ci = 0; ci < u_; ++ci) {
            const uint64_t* m = e + ci * w_;
            const uint64_t* r = row_a ? mask(jb, (*row_a)[ci]) : nullptr;
            uint64_t carry = 0;
            for (size_t w = 0; w < w_; ++w) {
                const uint64_t mw = r ? m[w] & r[w] : m[w];
                const uint64_t x = vv[w], s1 = x + (x & mw), s2 = s1 + carry;
                carry = uint64_t(s1 < x) | uint64_t(s2 < s1);
                vv[w] = s2 | (x & ~mw);
            }
        }
        int zeros = 0;
        for (size_t w = 0; w < w_; ++w) {
            const size_t bits = w + 1 < w_ || v_ % 64 == 0 ? 64 : v_ % 64;
            const uint64_t valid = bits == 64 ? ~uint64_t(0) : (uint64_t(1) << bits) - 1;
            zeros += __builtin_popcountll(~vv[w] & valid);
        }
        return zeros;
    }

    const uint64_t* mask(size_t jb, Relation r) const
    {
        return ws_.masks.data() + (jb * 3 + size_t(relationIndex(r))) * w_;
    }
    const std::vector<Relation>& rowOfA(size_t x, size_t y) const { return a_.rows[x_is_a_ ? x : y]; }
    size_t rowOfB(size_t x, size_t y) const { return x_is_a_ ? y : x; }

    void search(size_t depth, size_t matched, const uint64_t* e)
    {
        // (e is replaced by its count-filtered copy below; every use after that is of the filtered one.)
        if (best_ == target_ || !complete_) return;
        if (++nodes_ > max_nodes_) {
            complete_ = false;
            return;
        }
        const size_t remaining = nx_ - depth;
        if (matched + remaining < k_) return; // only maximum-cardinality assignments (README, Choices)
        if (remaining > 0) e = countFilter(e, depth);
        const int base = lcs(e);
        if (base <= best_) return;
        if (remaining == 0) {
            best_ = base;
            ws_.best_assign = ws_.assign;
            return;
        }
        const bool may_skip = matched + remaining - 1 >= k_;
        // Branch on the undecided row with the fewest free options (its free candidates, and the rows it may
        // be paired with when it may go without one); the count filter keeps `base` tight, so no per-row
        // bounds are computed.
        size_t pick = nx_, fewest = std::numeric_limits<size_t>::max();
        for (size_t x = 0; x < nx_ && fewest > 1; ++x) {
            if (ws_.decided[x]) continue;
            const uint32_t begin = ws_.candidate_offsets[x], end = ws_.candidate_offsets[x + 1];
            size_t options = 0;
            for (uint32_t c = begin; c < end; ++c)
                options += !ws_.used[ws_.candidates[c]];
            // Rows it may be paired with instead: counted as one option (cheap; the branching tries them all).
            if (may_skip || begin == end) ++options;
            if (options == 0) return; // this row cannot be paired any more
            if (options < fewest) fewest = options, pick = x;
        }
        // Branch on `pick`: its free candidates, then (if allowed) the other free rows.
        std::pair<int, uint32_t>* br = ws_.branch.data() + depth * (ny_ + 1);
        size_t n = 0;
        const uint32_t begin = ws_.candidate_offsets[pick], end = ws_.candidate_offsets[pick + 1];
        for (uint32_t c = begin; c < end; ++c) {
            const uint32_t y = ws_.candidates[c];
            if (ws_.used[y] || interchangeable(c, begin)) continue;
            br[n++] = {lcs(e, &rowOfA(pick, y), rowOfB(pick, y)), y};
        }
        uint64_t* next = ws_.levels.data() + (depth + 1) * u_ * w_;
        ws_.decided[pick] = 1;
        branchOn(pick, br, n, depth, matched + 1, e, next);
        if (may_skip || begin == end) {
            // `pick` without a correspondence (none, or none left free in a maximum assignment). Choice
            // (README): it is not omitted -- only the "extra rows" of a size difference are -- but paired with
            // another free row of Y; every such row is tried and the longest LCS kept.
            n = 0;
            for (size_t y = 0; y < ny_; ++y)
                if (pairable(pick, y)) br[n++] = {lcs(e, &rowOfA(pick, y), rowOfB(pick, y)), uint32_t(y)};
            branchOn(pick, br, n, depth, matched, e, next);
        }
        ws_.decided[pick] = 0;
    }

    // `pick` paired with each of the n rows in br, best LCS first, while that can still beat the best;
    // `matched` counts the correspondences after the pair.
    void branchOn(size_t pick, std::pair<int, uint32_t>* br, size_t n, size_t depth, size_t matched, const uint64_t* e,
                  uint64_t* next)
    {
        std::sort(br, br + n, [](const auto& l, const auto& r) { return l.first > r.first; });
        for (size_t t = 0; t < n && br[t].first > best_; ++t) {
            const uint32_t y = br[t].second;
            ws_.used[y] = 1;
            ws_.assign[pick] = int(y);
            countPair(pick, y, 1);
            restrict(e, next, rowOfA(pick, y), rowOfB(pick, y));
            search(depth + 1, matched, next);
            countPair(pick, y, -1);
            ws_.used[y] = 0;
            ws_.assign[pick] = -1;
        }
    }

    // Row x of X paired with row y of Y (or undone): both leave (or rejoin) the rows still to pair.
    void countPair(size_t x, size_t y, int delta)
    {
        const size_t ia = x_is_a_ ? x : y, jb = x_is_a_ ? y : x;
        for (size_t ci = 0; ci < u_; ++ci)
            ws_.count_a[ci * 3 + size_t(relationIndex(a_.rows[ia][ci]))] -= delta;
        for (size_t cj = 0; cj < v_; ++cj)
            ws_.count_b[cj * 3 + size_t(relationIndex(b_.rows[jb][cj]))] -= delta;
    }

    // Every row of X still undecided will be paired with a free row of Y, so columns ci of a and cj of b can
    // only stay matched if, for each relation, the undecided rows of X holding it there are no more than
    // the free rows of Y holding it there (Hall's condition for rows agreeing at (ci, cj)). Exact: it keeps
    // every column match of every completion, and it tightens the bound (the LCS) at this node and below.
    // The counts (count_a per column of a, count_b per column of b) are kept up to date by pair/unpair.
    const uint64_t* countFilter(const uint64_t* e, size_t depth)
    {
        uint64_t* out = ws_.filtered.data() + depth * u_ * w_;
        // by[r][t]: the columns of b whose count of relation r allows t rows of a's side: at least t when
        // the rows to pair are a's (x_is_a), at most t when they are b's. Set at the count, then spread.
        const size_t top = std::max(a_.rowCount(), b_.rowCount());
        ws_.by.assign(3 * (top + 1) * w_, 0);
        for (size_t cj = 0; cj < v_; ++cj)
            for (size_t r = 0; r < 3; ++r)
                ws_.by[(r * (top + 1) + size_t(ws_.count_b[cj * 3 + r])) * w_ + cj / 64] |= uint64_t(1) << (cj % 64);
        for (size_t r = 0; r < 3; ++r) {
            uint64_t* m = ws_.by.data() + r * (top + 1) * w_;
            if (x_is_a_) {
                for (size_t t = top; t-- > 0;)
                    for (size_t w = 0; w < w_; ++w)
                        m[t * w_ + w] |= m[(t + 1) * w_ + w];
            } else {
                for (size_t t = 1; t <= top; ++t)
                    for (size_t w = 0; w < w_; ++w)
                        m[t * w_ + w] |= m[(t - 1) * w_ + w];
            }
        }
        for (size_t ci = 0; ci < u_; ++ci) {
            const int* ca = ws_.count_a.data() + ci * 3;
            const uint64_t* m0 = ws_.by.data() + (0 * (top + 1) + size_t(ca[0])) * w_;
            const uint64_t* m1 = ws_.by.data() + (1 * (top + 1) + size_t(ca[1])) * w_;
            const uint64_t* m2 = ws_.by.data() + (2 * (top + 1) + size_t(ca[2])) * w_;
            for (size_t w = 0; w < w_; ++w)
                out[ci * w_ + w] = e[ci * w_ + w] & m0[w] & m1[w] & m2[w];
        }
        return out;
    }

    // A row y of Y that row x may be paired with outside its correspondences: free, not one of x's
    // candidates (those are branched on as correspondences), and the first free one of rows with the same
    // original row (the others give the same subtree).
    bool pairable(size_t x, size_t y) const
    {
        if (ws_.used[y]) return false;
        for (uint32_t c = ws_.candidate_offsets[x]; c < ws_.candidate_offsets[x + 1]; ++c)
            if (ws_.candidates[c] == y) return false;
        if (duplicates_)
            for (size_t z = 0; z < y; ++z)
                if (!ws_.used[z] && ws_.representative[z] == ws_.representative[y]) return false;
        return true;
    }
    // A free earlier candidate with the same original row gives the same subtree.
    bool interchangeable(uint32_t c, uint32_t begin) const
    {
        if (!duplicates_) return false;
        const uint32_t rep = ws_.representative[ws_.candidates[c]];
        for (uint32_t e = begin; e < c; ++e)
            if (!ws_.used[ws_.candidates[e]] && ws_.representative[ws_.candidates[e]] == rep) return true;
        return false;
    }

    // Columns ci of a and cj of b stay matched only if the row of a and row jb of b agree there.
    void restrict(const uint64_t* src, uint64_t* dst, const std::vector<Relation>& row_a, size_t jb) const
    {
        for (size_t ci = 0; ci < u_; ++ci) {
            const uint64_t* m = mask(jb, row_a[ci]);
            for (size_t w = 0; w < w_; ++w)
                dst[ci * w_ + w] = src[ci * w_ + w] & m[w];
        }
    }

    const Sec& a_;
    const Sec& b_;
    bool x_is_a_;
    size_t nx_, ny_, u_, v_, w_, k_, max_nodes_;
    int target_;
    Workspace& ws_;
    int best_ = -1;
    size_t nodes_ = 0;
    bool complete_ = true;
    bool duplicates_ = false;
};

bool augment(Workspace& ws, size_t x)
{
    for (uint32_t c = ws.candidate_offsets[x]; c < ws.candidate_offsets[x + 1]; ++c) {
        const uint32_t y = ws.candidates[c];
        if (ws.visited[y]) continue;
        ws.visited[y] = 1;
        if (ws.match_of_other[y] < 0 || augment(ws, size_t(ws.match_of_other[y]))) {
            ws.match_of_other[y] = int(x);
            return true;
        }
    }
    return false;
}

struct Outcome
{
    double psi_temporal = 0;
    double psi_final = 0;
    size_t nodes = 0;
    bool complete = true;
    std::vector<std::pair<size_t, size_t>> row_pairs; // filled only when asked
};

// xi_c of both chains and zeta_spatial (eq. B.1-B.2 for every pair of rows) with its row and column
// maxima (eq. B.4).
void spatialStep(const Sec& a, const Sec& b, Workspace& ws)
{
    const size_t ra = a.rowCount(), rb = b.rowCount();
    compressInto(a, ws.codes_a, ws.offsets_a);
    compressInto(b, ws.codes_b, ws.offsets_b);
    ws.zeta.resize(ra * rb);
    ws.row_max.assign(ra, -1);
    ws.column_max.assign(rb, -1);
    for (size_t i = 0; i < ra; ++i)
        for (size_t j = 0; j < rb; ++j) {
            const size_t na = ws.offsets_a[i + 1] - ws.offsets_a[i], nb = ws.offsets_b[j + 1] - ws.offsets_b[j];
            const size_t m =
                bestShiftMatches(ws.codes_a.data() + ws.offsets_a[i], na, ws.codes_b.data() + ws.offsets_b[j], nb);
            const double mij = percentOfLonger(m, na, nb); // M_{i,j} = max(F_{i,j})
            ws.zeta[i * rb + j] = mij;
            ws.row_max[i] = std::max(ws.row_max[i], mij);
            ws.column_max[j] = std::max(ws.column_max[j], mij);
        }
}

// Eq. B.4: the candidates of every row of X (the chain with fewer rows); returns the size of a maximum
// assignment (Kuhn's augmenting paths).
size_t correspondenceStep(Workspace& ws, bool x_is_a, size_t nx, size_t ny, size_t rb)
{
    ws.candidates.clear();
    ws.candidate_offsets.assign(1, 0);
    for (size_t x = 0; x < nx; ++x) {
        for (size_t y = 0; y < ny; ++y) {
            const size_t i = x_is_a ? x : y, j = x_is_a ? y : x;
            const double mij = ws.zeta[i * rb + j];
            if (mij == ws.row_max[i] && mij == ws.column_max[j]) ws.candidates.push_back(uint32_t(y));
        }
        ws.candidate_offsets.push_back(uint32_t(ws.candidates.size()));
    }
    ws.match_of_other.assign(ny, -1);
    size_t k = 0;
    for (size_t x = 0; x < nx; ++x) {
        ws.visited.assign(ny, 0);
        k += augment(ws, x);
    }
    return k;
}

// The interchangeable rows of Y and the column masks of b's rows the search restricts with.
void prepareSearch(const Sec& a, const Sec& b, bool x_is_a, Workspace& ws)
{
    const size_t ny = x_is_a ? b.rowCount() : a.rowCount(), rb = b.rowCount(), v = b.columnCount();
    // Rows of the other chain with the same original row are interchangeable.
    const Sec& other = x_is_a ? b : a;
    ws.representative.resize(ny);
    for (size_t y = 0; y < ny; ++y) {
        ws.representative[y] = uint32_t(y);
        for (size_t z = 0; z < y; ++z)
            if (other.rows[z] == other.rows[y]) {
                ws.representative[y] = uint32_t(z);
                break;
            }
    }
    // Per row of b and relation, the columns of b holding that relation.
    const size_t w = (v + 63) / 64;
    ws.masks.assign(rb * 3 * w, 0);
    for (size_t j = 0; j < rb; ++j)
        for (size_t cj = 0; cj < v; ++cj)
            ws.masks[(j * 3 + size_t(relationIndex(b.rows[j][cj]))) * w + cj / 64] |= uint64_t(1) << (cj % 64);
    ws.used.assign(ny, 0);
}

void compute(const Sec& a, const Sec& b, const SimilarityParams& p, Outcome& out, bool want_pairs)
{
    a.check();
    b.check();
    const size_t ra = a.rowCount(), rb = b.rowCount(), u = a.columnCount(), v = b.columnCount();
    if (ra == 0 || rb == 0) { // nothing to correspond (README, Choices)
        out.psi_temporal = out.psi_final = ra == rb ? 100 : 0;
        return;
    }
    static thread_local Workspace ws;
    spatialStep(a, b, ws);
    const size_t shorter = std::min(u, v);
    // Eq. B.4: the mutual best correspondences, from the rows of the chain with fewer rows (with as many
    // rows in both, every row of either is paired, so the direction does not matter).
    const bool x_is_a = ra <= rb;
    const size_t nx = x_is_a ? ra : rb, ny = x_is_a ? rb : ra;
    const size_t k = correspondenceStep(ws, x_is_a, nx, ny, rb);
    prepareSearch(a, b, x_is_a, ws);
    AssignmentSearch search(a, b, x_is_a, nx, ny, v, k, p.max_search_nodes, ws);
    search.run();
    // Eq. B.5-B.6: psi_temporal = (1/u) sum L_i, L_i = 100 for each LCS match of fully equal columns.
    out.psi_temporal = shorter == 0 ? (u == v ? 100 : 0) : 100.0 * double(std::max(search.best(), 0)) / double(shorter);
    out.nodes += search.nodes();
    out.complete = out.complete && search.complete();
    if (want_pairs) {
        out.row_pairs.clear();
        for (size_t x = 0; x < nx; ++x)
            if (ws.best_assign[x] >= 0)
                out.row_pairs.emplace_back(x_is_a ? x : size_t(ws.best_assign[x]), x_is_a ? size_t(ws.best_assign[x]) : x);
        std::sort(out.row_pairs.begin(), out.row_pairs.end());
    }
    out.psi_final = sizePenalized(out.psi_temporal, ra, u, rb, v, p.penalty_rho); // eq. B.7
}

} // namespace

CompressedRow compressRow(const std::vector<Relation>& row)
{
    CompressedRow out;
    for (size_t j = 1; j < row.size(); ++j)
        if (row[j] != row[j - 1]) out.push_back({row[j - 1], row[j]});
    return out;
}

std::vector<CompressedRow> compress(const Sec& s)
{
    std::vector<CompressedRow> out;
    out.reserve(s.rows.size());
    for (const auto& row : s.rows)
        out.push_back(compressRow(row));
    return out;
}

std::string str(const CompressedRow& row)
{
    std::string out;
    for (const Change& c : row) {
        if (!out.empty()) out += ' ';
        out += toChar(c.from);
        out += toChar(c.to);
    }
    return out;
}

CompressedRow compressedRowFromString(const std::string& s)
{
    CompressedRow out;
    size_t i = 0;
    while (i < s.size()) {
        if (s[i] == ' ') {
            ++i;
            continue;
        }
        if (i + 1 >= s.size()) throw std::invalid_argument("compressed row '" + s + "': odd number of relations");
        const Change c{relationFromChar(s[i]), relationFromChar(s[i + 1])};
        if (c.from == c.to)
            throw std::invalid_argument("compressed row '" + s + "': '" + s.substr(i, 2) + "' is not a change");
        out.push_back(c);
        i += 2;
    }
    return out;
}

std::vector<double> shiftSimilarities(const CompressedRow& a, const CompressedRow& b)
{
    std::vector<double> f;
    const CompressedRow& shorter = a.size() <= b.size() ? a : b;
    const CompressedRow& longer = a.size() <= b.size() ? b : a;
    if (shorter.empty()) return f;
    for (size_t t = 0; t + shorter.size() <= longer.size(); ++t) {
        size_t matches = 0;
        for (size_t i = 0; i < shorter.size(); ++i)
            matches += shorter[i] == longer[i + t];                   // eq. B.2
        f.push_back(100.0 * double(matches) / double(longer.size())); // eq. B.1
    }
    return f;
}

double rowSimilarity(const CompressedRow& a, const CompressedRow& b)
{
    return percentOfLonger(bestShiftMatches(a.data(), a.size(), b.data(), b.size()), a.size(), b.size());
}

Matrix spatialSimilarityMatrix(const std::vector<CompressedRow>& a, const std::vector<CompressedRow>& b)
{
    Matrix zeta(a.size(), std::vector<double>(b.size()));
    for (size_t i = 0; i < a.size(); ++i)
        for (size_t j = 0; j < b.size(); ++j)
            zeta[i][j] = rowSimilarity(a[i], b[j]); // M_{i,j}
    return zeta;
}

std::vector<std::vector<size_t>> rowCorrespondences(const Matrix& zeta)
{
    const size_t m = zeta.size(), k = m == 0 ? 0 : zeta.front().size();
    std::vector<double> column_max(k, -1);
    for (const auto& row : zeta)
        for (size_t j = 0; j < k; ++j)
            column_max[j] = std::max(column_max[j], row[j]);
    std::vector<std::vector<size_t>> out(m);
    for (size_t i = 0; i < m; ++i) {
        const double row_max = k == 0 ? 0 : *std::max_element(zeta[i].begin(), zeta[i].end());
        for (size_t j = 0; j < k; ++j)
            if (zeta[i][j] == row_max && zeta[i][j] == column_max[j]) out[i].push_back(j); // eq. B.4
    }
    return out;
}

double spatialSimilarity(const Matrix& zeta)
{
    const size_t m = zeta.size(), k = m == 0 ? 0 : zeta.front().size();
    if (m == 0 || k == 0) return 0;
    const auto corr = rowCorrespondences(zeta);
    double sum = 0;
    if (m <= k) {
        for (size_t i = 0; i < m; ++i)
            if (!corr[i].empty()) sum += zeta[i][corr[i].front()];
        return sum / double(m); // eq. B.3 over the rows
    }
    std::vector<char> has(k, 0);
    for (size_t i = 0; i < m; ++i)
        for (size_t j : corr[i])
            has[j] = 1;
    for (size_t j = 0; j < k; ++j)
        if (has[j]) {
            double best = 0;
            for (size_t i = 0; i < m; ++i)
                best = std::max(best, zeta[i][j]);
            sum += best;
        }
    return sum / double(k); // eq. B.3 with the indices interchanged (b has fewer rows)
}

Matrix temporalSimilarityMatrix(const Sec& a, const Sec& b, const std::vector<std::pair<size_t, size_t>>& row_pairs)
{
    a.check();
    b.check();
    Matrix theta(a.columnCount(), std::vector<double>(b.columnCount(), 0));
    if (row_pairs.empty()) return theta;
    for (size_t ci = 0; ci < a.columnCount(); ++ci)
        for (size_t cj = 0; cj < b.columnCount(); ++cj) {
            size_t equal = 0;
            for (const auto& [i, j] : row_pairs)
                equal += a.rows.at(i)[ci] == b.rows.at(j)[cj];
            theta[ci][cj] = 100.0 * double(equal) / double(row_pairs.size()); // theta_{ci,cj}
        }
    return theta;
}

std::vector<std::pair<size_t, size_t>> lcsMatching(const Matrix& theta)
{
    const size_t u = theta.size(), v = u == 0 ? 0 : theta.front().size();
    std::vector<std::vector<size_t>> len(u + 1, std::vector<size_t>(v + 1, 0));
    for (size_t i = 1; i <= u; ++i)
        for (size_t j = 1; j <= v; ++j)
            len[i][j] = theta[i - 1][j - 1] >= 100 ? len[i - 1][j - 1] + 1 : std::max(len[i - 1][j], len[i][j - 1]);
    std::vector<std::pair<size_t, size_t>> out;
    for (size_t i = u, j = v; i > 0 && j > 0;) {
        if (theta[i - 1][j - 1] >= 100 && len[i][j] == len[i - 1][j - 1] + 1) {
            out.emplace_back(i - 1, j - 1);
            --i;
            --j;
        } else if (len[i - 1][j] >= len[i][j - 1]) {
            --i;
        } else {
            --j;
        }
    }
    std::reverse(out.begin(), out.end());
    return out;
}

double temporalSimilarity(const Matrix& theta)
{
    const size_t u = theta.size(), v = u == 0 ? 0 : theta.front().size();
    const size_t shorter = std::min(u, v);
    if (shorter == 0) return u == v ? 100 : 0;
    return 100.0 * double(lcsMatching(theta).size()) / double(shorter); // eq. B.5-B.6
}

double sizePenalized(double psi_temporal, size_t rows_a, size_t columns_a, size_t rows_b, size_t columns_b, double rho)
{
    const double sa = double(rows_a * columns_a), sb = double(rows_b * columns_b);
    const double s1 = std::min(sa, sb), s2 = std::max(sa, sb);
    if (s2 == 0) return psi_temporal;
    return s1 * psi_temporal / (s1 + (s2 - s1) / rho); // eq. B.7
}

SimilarityDetail similarityDetail(const Sec& a, const Sec& b, const SimilarityParams& p)
{
    SimilarityDetail d;
    Outcome out;
    compute(a, b, p, out, true);
    d.zeta_spatial = spatialSimilarityMatrix(compress(a), compress(b));
    d.psi_spatial = spatialSimilarity(d.zeta_spatial);
    d.correspondences = rowCorrespondences(d.zeta_spatial);
    d.row_pairs = out.row_pairs;
    d.zeta_temporal = temporalSimilarityMatrix(a, b, d.row_pairs);
    d.lcs = lcsMatching(d.zeta_temporal);
    d.psi_temporal = out.psi_temporal;
    d.psi_final = out.psi_final;
    d.search_nodes = out.nodes;
    d.search_complete = out.complete;
    return d;
}

double similarity(const Sec& a, const Sec& b, const SimilarityParams& p)
{
    Outcome out;
    compute(a, b, p, out, false);
    return out.psi_final;
}

} // namespace smx::sec
