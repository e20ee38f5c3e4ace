#include <smx/sec/learner.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace smx::sec {

std::string collapsedRow(const std::vector<Relation>& row)
{
    std::string out;
    for (Relation r : row)
        if (out.empty() || out.back() != toChar(r)) out += toChar(r);
    return out;
}

namespace {

size_t findOrAppend(std::vector<std::vector<Relation>>& states, std::vector<Relation> state)
{
    const auto it = std::find(states.begin(), states.end(), state);
    if (it != states.end()) return static_cast<size_t>(it - states.begin());
    states.push_back(std::move(state));
    return states.size() - 1;
}

} // namespace

SecModel SecModel::fromSample(const Sec& sample, uint64_t label, uint64_t sample_id)
{
    sample.check();
    if (sample.rowCount() == 0 || sample.columnCount() == 0)
        throw std::invalid_argument("SEC sample " + std::to_string(sample_id) + " is empty");
    SecModel m;
    m.label_ = label;
    m.samples_ = {sample_id};
    for (size_t i = 0; i < sample.rowCount(); ++i)
        m.rows_.push_back({collapsedRow(sample.rows[i]), sample.pairs[i], 1}); // eq. C.1: w_i = 1
    size_t previous = 0;
    StatePath path;
    m.starts_[0] = 1;
    for (size_t j = 0; j < sample.columnCount(); ++j) {
        std::vector<Relation> column;
        for (const auto& row : sample.rows)
            column.push_back(row[j]);
        const size_t s = findOrAppend(m.states_, std::move(column)); // eq. C.2
        if (j > 0 && s != previous) ++m.transitions_[{previous, s}];
        if (j == 0 || s != previous) path.push_back(s);
        previous = s;
    }
    ++m.ends_[previous];
    m.paths_ = {std::move(path)};
    m.refine();
    return m;
}

SecModel SecModel::fromParts(uint64_t label, std::vector<uint64_t> samples, std::vector<ModelRow> rows,
                             std::vector<std::vector<Relation>> states, TransitionCounts transitions,
                             StateCounts ends, StateCounts starts, std::vector<StatePath> paths)
{
    if (samples.empty()) throw std::invalid_argument("model " + std::to_string(label) + " has no samples");
    if (rows.empty() || states.empty())
        throw std::invalid_argument("model " + std::to_string(label) + " has no rows or no states");
    for (size_t i = 0; i < rows.size(); ++i)
        if (rows[i].weight < 1 || rows[i].weight > samples.size())
            throw std::invalid_argument("model " + std::to_string(label) + " row " + std::to_string(i) + ": weight " +
                                        std::to_string(rows[i].weight) + " is not in 1.." +
                                        std::to_string(samples.size()));
    for (size_t s = 0; s < states.size(); ++s)
        if (states[s].size() != rows.size())
            throw std::invalid_argument("model " + std::to_string(label) + " state " + std::to_string(s) + " has " +
                                        std::to_string(states[s].size()) + " relations for " +
                                        std::to_string(rows.size()) + " rows");
    for (const auto& [from_to, count] : transitions)
        if (from_to.first >= states.size() || from_to.second >= states.size() || count == 0)
            throw std::invalid_argument("model " + std::to_string(label) + " transition " +
                                        std::to_string(from_to.first) + " -> " + std::to_string(from_to.second) +
                                        " names no state or counts 0");
    for (const auto& [which, counts] : {std::make_pair("end", &ends), std::make_pair("start", &starts)})
        for (const auto& [state, count] : *counts)
            if (state >= states.size() || count == 0)
                throw std::invalid_argument("model " + std::to_string(label) + " " + which + " in state " +
                                            std::to_string(state) + " names no state or counts 0");
    if (!paths.empty() && paths.size() != samples.size())
        throw std::invalid_argument("model " + std::to_string(label) + " has " + std::to_string(paths.size()) +
                                    " paths for " + std::to_string(samples.size()) + " samples");
    for (const StatePath& path : paths) {
        if (path.empty()) throw std::invalid_argument("model " + std::to_string(label) + " has an empty path");
        for (size_t s : path)
            if (s >= states.size())
                throw std::invalid_argument("model " + std::to_string(label) + " path names state " +
                                            std::to_string(s) + " of " + std::to_string(states.size()));
    }
    SecModel m;
    m.label_ = label;
    m.samples_ = std::move(samples);
    m.rows_ = std::move(rows);
    m.states_ = std::move(states);
    m.transitions_ = std::move(transitions);
    m.ends_ = std::move(ends);
    m.starts_ = std::move(starts);
    m.paths_ = std::move(paths);
    m.updateCommon(); // a status contradicting the weight is corrected
    m.refine();
    return m;
}

void SecModel::absorb(const SecModel& other)
{
    // Appendix C: each row of xi_n against each row of xi_m for identical matches (collapsed relations),
    // one to one, the first unmatched model row in order; matched weights incremented by the other's
    // weight (1 for a sample), novel rows appended with theirs.
    const size_t old_rows = rows_.size();
    std::vector<bool> taken(old_rows, false);
    std::vector<size_t> row_map(other.rows_.size());
    for (size_t r = 0; r < other.rows_.size(); ++r) {
        size_t found = old_rows;
        for (size_t i = 0; i < old_rows && found == old_rows; ++i)
            if (!taken[i] && rows_[i].relations == other.rows_[r].relations) found = i;
        if (found < old_rows) {
            taken[found] = true;
            rows_[found].weight += other.rows_[r].weight;
            row_map[r] = found;
        } else {
            rows_.push_back(other.rows_[r]);
            rows_.back().common = false; // novel to this model: common only once above half
            row_map[r] = rows_.size() - 1;
        }
    }
    for (auto& s : states_)
        s.resize(rows_.size(), Relation::Absent); // earlier samples did not have the appended rows
    // The other's states re-sorted into this model's row order, compared, novel ones appended (C.2).
    std::vector<size_t> state_map(other.states_.size());
    for (size_t s = 0; s < other.states_.size(); ++s) {
        std::vector<Relation> v(rows_.size(), Relation::Absent);
        for (size_t r = 0; r < other.rows_.size(); ++r)
            v[row_map[r]] = other.states_[s][r];
        state_map[s] = findOrAppend(states_, std::move(v));
    }
    for (const auto& [from_to, count] : other.transitions_) {
        const size_t a = state_map[from_to.first], b = state_map[from_to.second];
        if (a != b) transitions_[{a, b}] += count; // P_ij incremented for consecutive states
    }
    for (const auto& [state, count] : other.ends_)
        ends_[state_map[state]] += count;
    for (const auto& [state, count] : other.starts_)
        starts_[state_map[state]] += count;
    samples_.insert(samples_.end(), other.samples_.begin(), other.samples_.end());
    if (paths_.empty() || other.paths_.empty()) {
        paths_.clear(); // a model loaded without paths: from now on walked
    } else {
        for (const StatePath& path : other.paths_) {
            StatePath mapped;
            for (size_t s : path)
                if (mapped.empty() || mapped.back() != state_map[s]) mapped.push_back(state_map[s]);
            paths_.push_back(std::move(mapped));
        }
    }
    updateCommon();
    refine();
}

std::vector<size_t> SecModel::commonRows() const
{
    std::vector<size_t> common, rest;
    uint64_t total = 0;
    for (size_t i = 0; i < rows_.size(); ++i) {
        (rows_[i].common ? common : rest).push_back(i);
        total += rows_[i].weight;
    }
    // Choice (LEARNING.md, "Rows a model keeps"): at least as many rows as its samples have on average
    // (the weights sum to the samples' row counts), the missing ones by weight, then in model order. Where
    // noise gave every sample another variant of a row, none is common, and without them three noisy
    // cuttings kept ATN ANTNA -- an uncovering -- and three takings the hand row alone, a pushing.
    const uint64_t n = samples_.size();
    const size_t average = static_cast<size_t>(total / n); // rounded down
    std::stable_sort(rest.begin(), rest.end(),
                     [&](size_t a, size_t b) { return rows_[a].weight > rows_[b].weight; });
    for (size_t i = 0; i < rest.size() && common.size() < average; ++i)
        common.push_back(rest[i]);
    std::sort(common.begin(), common.end());
    return common;
}

void SecModel::updateCommon()
{
    const uint64_t n = samples_.size();
    for (auto& r : rows_) {
        // Appendix C: "Common rows are then those with weights higher than |W|/2". Choice (LEARNING.md): a
        // row at exactly half keeps its status, so a model of two samples differing in one row keeps its
        // first sample's rows instead of shrinking to the rows both share.
        if (2 * r.weight > n) r.common = true;
        if (2 * r.weight < n) r.common = false;
    }
}

std::vector<size_t> SecModel::mostFrequentPath(const std::vector<std::vector<Relation>>& groups,
                                                const std::vector<size_t>& group_of, const TransitionCounts& p) const
{
    // The samples' paths on the common rows (states equal there are one group; no group twice in a row).
    std::vector<std::vector<size_t>> projected;
    for (const StatePath& path : paths_) {
        std::vector<size_t> g;
        for (size_t s : path)
            if (g.empty() || g.back() != group_of[s]) g.push_back(group_of[s]);
        projected.push_back(std::move(g));
    }
    // Only a sample that had every common row can give the model its states: a row of the sample's
    // changes along its path (rows without a change are gone, section 3.3), one it lacked stays Absent.
    const auto hasEveryRow = [&](const std::vector<size_t>& g) {
        for (size_t r = 0; r < groups[g[0]].size(); ++r) {
            bool changes = false;
            for (size_t t = 1; t < g.size() && !changes; ++t)
                changes = groups[g[t]][r] != groups[g[0]][r];
            if (!changes) return false;
        }
        return true;
    };
    std::vector<bool> candidate(projected.size());
    for (size_t i = 0; i < projected.size(); ++i)
        candidate[i] = hasEveryRow(projected[i]);
    if (std::find(candidate.begin(), candidate.end(), true) == candidate.end()) candidate.assign(projected.size(), true);
    // The path most samples took; of equal ones the path whose transitions were taken most often on
    // average (eq. C.4's criterion), then the earlier sample's.
    size_t best = 0, best_count = 0;
    double best_mean = -1;
    for (size_t i = 0; i < projected.size(); ++i) {
        if (!candidate[i]) continue;
        const size_t count = static_cast<size_t>(std::count(projected.begin(), projected.end(), projected[i]));
        double mean = 0;
        for (size_t t = 1; t < projected[i].size(); ++t) {
            const auto it = p.find({projected[i][t - 1], projected[i][t]});
            mean += it == p.end() ? 0.0 : static_cast<double>(it->second);
        }
        if (projected[i].size() > 1) mean /= static_cast<double>(projected[i].size() - 1);
        if (count > best_count || (count == best_count && mean > best_mean)) {
            best = i;
            best_count = count;
            best_mean = mean;
        }
    }
    return projected[best];
}

std::vector<size_t> SecModel::walk(size_t group_count, const std::vector<size_t>& group_of, const TransitionCounts& p) const
{
    std::vector<uint64_t> ends(group_count, 0), starts(group_count, 0);
    for (const auto& [state, count] : ends_)
        ends[group_of[state]] += count;
    for (const auto& [state, count] : starts_)
        starts[group_of[state]] += count;
    // Eq. C.3-C.4: from the initial state follow argmax_j P_{alpha_t, j} until P = 0.
    // Each transition may be taken ceil(P_ij / number of samples) times (how often a sample takes it, at
    // least once) so that cycles end; ties go to a state not yet in the sequence, then to the state seen
    // first.
    const uint64_t n = samples_.size();
    std::map<std::pair<size_t, size_t>, uint64_t> used;
    // Choice (LEARNING.md): alpha_0 is the state most samples started in (s_1's on ties), not always s_1,
    // so a model whose first sample was noisy does not start where only that sample did.
    size_t initial = group_of.empty() ? 0 : group_of[0];
    for (size_t g = 0; g < group_count; ++g)
        if (starts[g] > starts[initial]) initial = g;
    std::vector<size_t> sequence{initial};
    for (;;) {
        const size_t at = sequence.back();
        size_t next = group_count;
        uint64_t best = 0;
        const auto visited = [&](size_t g) { return std::count(sequence.begin(), sequence.end(), g) > 0; };
        for (auto it = p.lower_bound({at, 0}); it != p.end() && it->first.first == at; ++it) {
            const uint64_t limit = (it->second + n - 1) / n;
            if (used[it->first] >= limit) continue;
            // Ties: a state not yet in the sequence first (A N T N A returns to N: from there T, not A).
            if (it->second > best ||
                (it->second == best && next != group_count && visited(next) && !visited(it->first.second))) {
                best = it->second;
                next = it->first.second;
            }
        }
        if (next == group_count) break; // termination: no transition left from alpha_t
        // Choice (LEARNING.md): the walk also ends where more samples ended than go on by the most
        // probable transition (not at the start), so a transition one noisy sample took out of the final
        // state does not extend the model.
        // The flow left on that transition: its count less about n per earlier use.
        const uint64_t spent = used[{at, next}] * n, left = best > spent ? best - spent : 0;
        if (sequence.size() > 1 && ends[at] > left) break;
        ++used[{at, next}];
        sequence.push_back(next);
    }
    return sequence;
}

void SecModel::refine()
{
    // States are compared on the common rows only: states equal there form one group, and the
    // transitions between groups are the sums of their states' transitions (self-transitions dropped).
    const std::vector<size_t> common = commonRows();
    std::vector<std::vector<Relation>> groups;
    std::vector<size_t> group_of(states_.size());
    for (size_t s = 0; s < states_.size(); ++s) {
        std::vector<Relation> projected;
        for (size_t r : common)
            projected.push_back(states_[s][r]);
        group_of[s] = findOrAppend(groups, std::move(projected));
    }
    TransitionCounts p;
    for (const auto& [from_to, count] : transitions_) {
        const size_t a = group_of[from_to.first], b = group_of[from_to.second];
        if (a != b) p[{a, b}] += count;
    }
    // Eq. C.3-C.4: the path most samples took; a model without paths (a model file without them) walked.
    const std::vector<size_t> sequence =
        paths_.empty() ? walk(groups.size(), group_of, p) : mostFrequentPath(groups, group_of, p);
    sec_ = Sec{};
    for (size_t i = 0; i < common.size(); ++i) {
        sec_.pairs.push_back(rows_[common[i]].pair);
        std::vector<Relation> row;
        for (size_t g : sequence)
            row.push_back(groups[g][i]);
        sec_.rows.push_back(std::move(row));
    }
    for (size_t j = 0; j < sequence.size(); ++j)
        sec_.key_frames.push_back(j);
}

// ---------------------------------------------------------------------------------------------------------

SecLearner::SecLearner(SimilarityFunction similarity, LearnerParams params)
    : similarity_(std::move(similarity)), params_(params), tau_(params.threshold.initial_tau)
{
    if (!similarity_) throw std::invalid_argument("SecLearner needs a similarity function");
}

double SecLearner::similarity(const Sec& a, const Sec& b) const
{
    const double s = similarity_(a, b);
    if (!(s >= 0 && s <= 100)) throw std::runtime_error("similarity " + std::to_string(s) + " is outside [0, 100]");
    return s;
}

void SecLearner::recomputeRow(size_t i)
{
    // zeta is symmetric (section 3.4.1): phi_ij computed once as similarity(older model, newer model).
    for (size_t j = 0; j < models_.size(); ++j) {
        const double s =
            j < i ? similarity(models_[j].sec(), models_[i].sec()) : similarity(models_[i].sec(), models_[j].sec());
        zeta_[i][j] = zeta_[j][i] = s;
    }
}

namespace {

// Section 3.4: "higher than tau". Choice (LEARNING.md): at tau = 100 (the initial tau, and whenever only
// 100s are right of k*) a similarity of 100 counts as higher: otherwise a sample identical to a model
// would start a second, identical model.
bool aboveTau(double similarity, double tau)
{
    return similarity > tau || (similarity >= 100 && tau >= 100);
}

} // namespace

void SecLearner::mergeAbove(double tau, std::vector<uint64_t>& merged)
{
    // Section 3.4: "we merge already learned SEC models which have higher semantic similarities than
    // tau" -- the most similar pair first, again until no pair is above tau.
    for (;;) {
        size_t bi = 0, bj = 0;
        double best = -1;
        for (size_t i = 0; i < models_.size(); ++i)
            for (size_t j = i + 1; j < models_.size(); ++j)
                if (aboveTau(zeta_[i][j], tau) && zeta_[i][j] > best) {
                    best = zeta_[i][j];
                    bi = i;
                    bj = j;
                }
        if (best < 0) return;
        // Appendix C: "one of the models will be assumed as xi_n": the one with fewer samples (the newer
        // one when equal) is absorbed and its label disappears.
        if (models_[bj].sampleCount() > models_[bi].sampleCount()) std::swap(bi, bj);
        merged.push_back(models_[bj].label());
        models_[bi].absorb(models_[bj]);
        models_.erase(models_.begin() + static_cast<std::ptrdiff_t>(bj));
        zeta_.erase(zeta_.begin() + static_cast<std::ptrdiff_t>(bj));
        for (auto& row : zeta_)
            row.erase(row.begin() + static_cast<std::ptrdiff_t>(bj));
        recomputeRow(bi < bj ? bi : bi - 1);
    }
}

SampleReport SecLearner::learn(const Sec& sample)
{
    SampleReport report;
    report.sample = next_sample_;
    SecModel candidate = SecModel::fromSample(sample, next_label_, next_sample_);
    ++next_sample_;

    // Section 3.4: the similarity matrix of "the known models and the new sample", its histogram and tau.
    const size_t n = models_.size();
    SimilarityMatrix z = zeta_;
    z.push_back(std::vector<double>(n + 1, 0.0));
    for (size_t i = 0; i < n; ++i) {
        z[i].push_back(similarity(models_[i].sec(), sample));
        z[n][i] = z[i][n];
    }
    z[n][n] = similarity(sample, sample);
    const Threshold t = computeThreshold(z, params_.threshold);
    tau_ = report.tau = t.tau;
    report.k_star = t.k_star;

    const size_t before = models_.size();
    mergeAbove(tau_, report.merged_labels);
    std::vector<double> s(models_.size());
    for (size_t i = 0; i < models_.size(); ++i)
        s[i] = models_.size() == before ? z[i][n] : similarity(models_[i].sec(), sample);

    // The best fitting model is refined with the sample when more similar than tau, else a new model.
    const auto best = std::max_element(s.begin(), s.end());
    if (best != s.end() && aboveTau(*best, tau_)) {
        const size_t b = static_cast<size_t>(best - s.begin());
        report.best_similarity = *best;
        models_[b].absorb(candidate);
        report.label = models_[b].label();
        recomputeRow(b);
    } else {
        report.best_similarity = best == s.end() ? 0 : *best;
        report.new_model = true;
        report.label = next_label_++;
        models_.push_back(std::move(candidate));
        for (auto& row : zeta_)
            row.push_back(0);
        zeta_.push_back(std::vector<double>(models_.size(), 0.0));
        recomputeRow(models_.size() - 1);
    }
    report.model_count = models_.size();
    return report;
}

uint64_t SecLearner::labelOfSample(uint64_t sample) const
{
    for (const auto& m : models_)
        if (std::find(m.samples().begin(), m.samples().end(), sample) != m.samples().end()) return m.label();
    throw std::out_of_range("sample " + std::to_string(sample) + " is in no model");
}

// ---------------------------------------------------------------------------------------------------------
// The model file (LEARNING.md, "Model file"): one keyword a line, '#' comments and blank lines ignored.

namespace {

constexpr const char* kMagic = "smx-sec-models";
constexpr int kVersion = 1;

std::string relationsString(const std::vector<Relation>& v)
{
    std::string out;
    for (Relation r : v)
        out += toChar(r);
    return out;
}

class ModelFileReader
{
  public:
    explicit ModelFileReader(const std::string& path) : path_(path), in_(path)
    {
        if (!in_) throw std::runtime_error(path + ": cannot be opened");
    }

    // The next non-blank, non-comment line split into words; false at the end of the file.
    bool next(std::vector<std::string>& words)
    {
        std::string line;
        while (std::getline(in_, line)) {
            ++line_;
            const size_t hash = line.find('#');
            if (hash != std::string::npos) line.erase(hash);
            std::istringstream ss(line);
            words.clear();
            for (std::string w; ss >> w;)
                words.push_back(w);
            if (!words.empty()) return true;
        }
        return false;
    }

    [[noreturn]] void fail(const std::string& what) const
    {
        throw std::runtime_error(path_ + ":" + std::to_string(line_) + ": " + what);
    }

    uint64_t count(const std::string& word) const
    {
        if (word.empty() || word.find_first_not_of("0123456789") != std::string::npos)
            fail("'" + word + "' is not a non-negative integer");
        try {
            return std::stoull(word);
        } catch (const std::exception&) {
            fail("'" + word + "' is out of range");
        }
    }

    double number(const std::string& word) const
    {
        size_t used = 0;
        double x = 0;
        try {
            x = std::stod(word, &used);
        } catch (const std::exception&) {
            fail("'" + word + "' is not a number");
        }
        if (used != word.size()) fail("'" + word + "' is not a number");
        return x;
    }

    void expectWords(const std::vector<std::string>& words, size_t n) const
    {
        if (words.size() != n)
            fail("'" + words[0] + "' takes " + std::to_string(n - 1) + " values, got " +
                 std::to_string(words.size() - 1));
    }

    std::vector<Relation> relations(const std::string& word) const
    {
        std::vector<Relation> out;
        for (char c : word) {
            try {
                out.push_back(relationFromChar(c));
            } catch (const std::invalid_argument& e) {
                fail(e.what());
            }
        }
        return out;
    }

  private:
    std::string path_;
    std::ifstream in_;
    size_t line_ = 0;
};

// After "model <label>": samples, rows, states, transitions up to "end".
SecModel readModel(ModelFileReader& reader, uint64_t label)
{
    std::vector<uint64_t> samples;
    std::vector<ModelRow> rows;
    std::vector<std::vector<Relation>> states;
    TransitionCounts transitions;
    StateCounts ends, starts;
    std::vector<StatePath> paths;
    std::vector<std::string> w;
    while (reader.next(w)) {
        if (w[0] == "samples") {
            for (size_t i = 1; i < w.size(); ++i)
                samples.push_back(reader.count(w[i]));
        } else if (w[0] == "row") {
            if (w.size() != 6) reader.expectWords(w, 5); // the status word may be left out: common
            ModelRow r;
            r.weight = reader.count(w[1]);
            r.pair = {static_cast<uint32_t>(reader.count(w[2])), static_cast<uint32_t>(reader.count(w[3]))};
            r.relations = relationsString(reader.relations(w[4]));
            if (w.size() == 6) {
                if (w[5] != "common" && w[5] != "rare")
                    reader.fail("row status '" + w[5] + "' is neither 'common' nor 'rare'");
                r.common = w[5] == "common";
            }
            rows.push_back(r);
        } else if (w[0] == "state") {
            reader.expectWords(w, 2);
            states.push_back(reader.relations(w[1]));
        } else if (w[0] == "transition") {
            reader.expectWords(w, 4);
            transitions[{reader.count(w[1]), reader.count(w[2])}] += reader.count(w[3]);
        } else if (w[0] == "stop") {
            reader.expectWords(w, 3);
            ends[reader.count(w[1])] += reader.count(w[2]);
        } else if (w[0] == "start") {
            reader.expectWords(w, 3);
            starts[reader.count(w[1])] += reader.count(w[2]);
        } else if (w[0] == "path") {
            if (w.size() < 2) reader.fail("'path' names no state");
            paths.emplace_back();
            for (size_t i = 1; i < w.size(); ++i)
                paths.back().push_back(reader.count(w[i]));
        } else if (w[0] == "end") {
            try {
                return SecModel::fromParts(label, samples, rows, states, transitions, ends, starts, paths);
            } catch (const std::invalid_argument& e) {
                reader.fail(e.what());
            }
        } else {
            reader.fail("unknown keyword '" + w[0] + "' in model " + std::to_string(label));
        }
    }
    reader.fail("model " + std::to_string(label) + " has no 'end'");
}

} // namespace

void SecLearner::save(const std::string& path) const
{
    std::ofstream out(path);
    if (!out) throw std::runtime_error(path + ": cannot be written");
    out.precision(17);
    out << kMagic << " " << kVersion << "\n";
    out << "# model SECs of smx::sec::SecLearner (components/sec/LEARNING.md, \"Model file\")\n";
    out << "next_label " << next_label_ << "\nnext_sample " << next_sample_ << "\ntau " << tau_ << "\n";
    for (const auto& m : models_) {
        out << "model " << m.label() << "\nsamples";
        for (uint64_t s : m.samples())
            out << " " << s;
        out << "\n";
        for (const auto& r : m.rows())
            out << "row " << r.weight << " " << r.pair.first << " " << r.pair.second << " " << r.relations << " "
                << (r.common ? "common" : "rare") << "\n";
        for (const auto& s : m.states())
            out << "state " << relationsString(s) << "\n";
        for (const auto& [from_to, count] : m.transitions())
            out << "transition " << from_to.first << " " << from_to.second << " " << count << "\n";
        for (const auto& [state, count] : m.starts())
            out << "start " << state << " " << count << "\n";
        for (const auto& [state, count] : m.ends())
            out << "stop " << state << " " << count << "\n";
        for (const StatePath& path : m.paths()) {
            out << "path";
            for (size_t s : path)
                out << " " << s;
            out << "\n";
        }
        out << "end\n";
    }
    if (!out) throw std::runtime_error(path + ": writing failed");
}

void SecLearner::load(const std::string& path)
{
    ModelFileReader reader(path);
    std::vector<std::string> w;
    if (!reader.next(w) || w.size() != 2 || w[0] != kMagic || w[1] != std::to_string(kVersion))
        reader.fail(std::string("expected '") + kMagic + " " + std::to_string(kVersion) + "'");
    std::vector<SecModel> models;
    uint64_t next_label = 1, next_sample = 0;
    double tau = params_.threshold.initial_tau;
    while (reader.next(w)) {
        if (w[0] == "next_label" || w[0] == "next_sample" || w[0] == "tau" || w[0] == "model") reader.expectWords(w, 2);
        if (w[0] == "next_label") {
            next_label = reader.count(w[1]);
        } else if (w[0] == "next_sample") {
            next_sample = reader.count(w[1]);
        } else if (w[0] == "tau") {
            tau = reader.number(w[1]);
        } else if (w[0] == "model") {
            const uint64_t label = reader.count(w[1]);
            for (const auto& m : models)
                if (m.label() == label) reader.fail("model " + w[1] + " appears twice");
            if (label >= next_label) reader.fail("model " + w[1] + " is not below next_label");
            models.push_back(readModel(reader, label));
            for (uint64_t s : models.back().samples())
                if (s >= next_sample) reader.fail("sample " + std::to_string(s) + " is not below next_sample");
        } else {
            reader.fail("unknown keyword '" + w[0] + "'");
        }
    }
    models_ = std::move(models);
    next_label_ = next_label;
    next_sample_ = next_sample;
    tau_ = tau;
    zeta_.assign(models_.size(), std::vector<double>(models_.size(), 0.0));
    for (size_t i = 0; i < models_.size(); ++i)
        recomputeRow(i);
}

} // namespace smx::sec
