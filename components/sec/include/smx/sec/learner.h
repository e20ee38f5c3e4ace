// Section 3.4, "Learning of Model SECs", and Appendix C, "Model Updating": the on-line unsupervised
// learner of model SECs. Plain data; the DDS component wraps it. The similarity of two chains
// (Appendix B) is passed in, so the learner is tested with hand-made similarities. The choices where the
// paper leaves room are written next to the code and in components/sec/LEARNING.md.
#pragma once

#include <smx/sec/sec.h>
#include <smx/sec/threshold.h>

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace smx::sec {

// Semantic similarity in percent, 0..100 (Appendix B).
using SimilarityFunction = std::function<double(const Sec&, const Sec&)>;

// Appendix C compares rows by "only equal relational changes rather than temporal lengths" (the
// compression of Appendix B): the row with its runs collapsed, "AANNTTNA" -> "ANTNA".
std::string collapsedRow(const std::vector<Relation>& row);

// One row of a model: its identity (the collapsed relations), the segment pair of the first sample
// that had it, and its weight w_i of eq. C.1 (in how many of the model's samples it was observed).
struct ModelRow
{
    std::string relations;
    std::pair<uint32_t, uint32_t> pair{0, 0};
    uint64_t weight = 1;
    // Whether the row is one of the model's common rows: w_i > |W| / 2 makes it common, w_i < |W| / 2
    // not; at exactly half it keeps what it was (LEARNING.md, "Common rows").
    bool common = true;
};

// Transition counts P_ij between states (Appendix C), keyed by (from, to) state index.
using TransitionCounts = std::map<std::pair<size_t, size_t>, uint64_t>;
// How many samples started / ended in each state (by state index): the walk of eq. C.3-C.4 (for a model
// without paths) starts in the state most samples started in and ends in a state where more samples
// ended than go on by its most probable transition (LEARNING.md).
using StateCounts = std::map<size_t, uint64_t>;
// A sample's columns as the states it went through, in order (state indices, no state twice in a row).
using StatePath = std::vector<size_t>;

// A model SEC with everything Appendix C keeps: rows with weights (C.1), the states S_m (C.2) as
// columns over all of the model's rows (Absent where a sample lacked the row), the transition counts,
// the samples it was learned from with their paths through the states, and the refined chain (C.3-C.4)
// that is compared with new samples: the common rows along the path most samples took (LEARNING.md).
class SecModel
{
  public:
    // A new model from one sample: every row weight 1, every distinct column a state, the transitions of
    // its consecutive columns. Throws std::invalid_argument for an inconsistent or empty chain.
    static SecModel fromSample(const Sec& sample, uint64_t label, uint64_t sample_id);
    // From saved parts; throws std::invalid_argument naming what is inconsistent.
    static SecModel fromParts(uint64_t label, std::vector<uint64_t> samples, std::vector<ModelRow> rows,
                              std::vector<std::vector<Relation>> states, TransitionCounts transitions,
                              StateCounts ends = {}, StateCounts starts = {},
                              std::vector<StatePath> paths = {});

    // Appendix C: update this model with `other` (a new sample's model, or a whole model being merged):
    // rows matched one to one by equal collapsed relations add their weights, the others are appended;
    // other's states re-sorted into this model's rows, equal states merged, novel ones appended;
    // transition counts and paths added; then the refined chain recomputed.
    void absorb(const SecModel& other);

    uint64_t label() const { return label_; }
    const std::vector<uint64_t>& samples() const { return samples_; }
    size_t sampleCount() const { return samples_.size(); }
    const std::vector<ModelRow>& rows() const { return rows_; }
    const std::vector<std::vector<Relation>>& states() const { return states_; }
    const TransitionCounts& transitions() const { return transitions_; }
    const StateCounts& ends() const { return ends_; }
    const StateCounts& starts() const { return starts_; }
    // Each sample's path through the states, in the order of samples() (LEARNING.md, "Most probable
    // sequence"); empty for a model loaded without them, which is walked by eq. C.3-C.4 alone.
    const std::vector<StatePath>& paths() const { return paths_; }

    // The rows the model keeps, indices into rows(): Appendix C's common rows ("weights higher than
    // |W|/2", |W| read as the number of samples; a row at exactly half keeps its status), and, when they
    // are fewer than the rows its samples have on average, the most frequent others (LEARNING.md).
    std::vector<size_t> commonRows() const;
    // The refined model: the common rows, the columns the states of eq. C.3-C.4.
    const Sec& sec() const { return sec_; }

  private:
    void updateCommon();
    void refine();
    // The sequence of state groups (states equal on the common rows; p their transition counts): the
    // samples' most frequent path, or for a model without paths the walk of eq. C.3-C.4.
    std::vector<size_t> mostFrequentPath(const std::vector<std::vector<Relation>>& groups,
                                         const std::vector<size_t>& group_of, const TransitionCounts& p) const;
    std::vector<size_t> walk(size_t group_count, const std::vector<size_t>& group_of, const TransitionCounts& p) const;

    uint64_t label_ = 0;
    std::vector<uint64_t> samples_;
    std::vector<ModelRow> rows_;
    std::vector<std::vector<Relation>> states_;
    TransitionCounts transitions_;
    StateCounts ends_;
    StateCounts starts_;
    std::vector<StatePath> paths_;
    Sec sec_;
};

struct LearnerParams
{
    ThresholdParams threshold; // phi = 10, tau initiated with 100 (section 3.4.1, Fig. 4 c)
};

// What happened to one sample (section 3.4).
struct SampleReport
{
    uint64_t sample = 0; // the sample's id, counted from 0 across runs
    uint64_t label = 0;  // the cluster label: the label of the model it joined or started
    bool new_model = false;
    double best_similarity = 0; // to the most similar model after the merges; 0 without models
    double tau = 100;           // the threshold this sample was judged with
    size_t k_star = 0;
    size_t model_count = 0;              // after the sample
    std::vector<uint64_t> merged_labels; // models merged into others in this step
};

class SecLearner
{
  public:
    explicit SecLearner(SimilarityFunction similarity, LearnerParams params = {});

    // Section 3.4: tau from the similarities of the models and the sample; models more similar than tau
    // merged; the sample joins its most similar model when more similar than tau, else starts a model.
    SampleReport learn(const Sec& sample);

    const std::vector<SecModel>& models() const { return models_; }
    // zeta_semantic of section 3.4.1 between the current models (same order as models()).
    const SimilarityMatrix& modelSimilarities() const { return zeta_; }
    double tau() const { return tau_; }
    // The current cluster label of a sample learned so far (labels change when models merge, Fig. 6).
    // Throws std::out_of_range for an unknown sample id.
    uint64_t labelOfSample(uint64_t sample) const;

    // The model file of LEARNING.md ("Model file"). save throws std::runtime_error when the file cannot be
    // written; load replaces the models and throws std::runtime_error "<path>:<line>: <what>".
    void save(const std::string& path) const;
    void load(const std::string& path);

  private:
    double similarity(const Sec& a, const Sec& b) const;
    void recomputeRow(size_t i);
    void mergeAbove(double tau, std::vector<uint64_t>& merged);

    SimilarityFunction similarity_;
    LearnerParams params_;
    std::vector<SecModel> models_;
    SimilarityMatrix zeta_;
    double tau_;
    uint64_t next_label_ = 1;
    uint64_t next_sample_ = 0;
};

} // namespace smx::sec
