// Section 4.3, "Validation and Testing": the learned model SECs as classes. A chain is assigned to the
// class of its most similar model when that similarity is higher than a static threshold (72, the value
// tau converges to during learning, Fig. 4 c), else to the Unknown class.
#pragma once

#include <smx/sec/learner.h>
#include <smx/sec/sec.h>

#include <cstdint>
#include <vector>

namespace smx::sec {

struct ClassifierParams
{
    // Section 4.3: "a static threshold chosen as 72 which is the converging value (tau)".
    double static_threshold = 72;
    // fromModels keeps the models with at least this many samples (section 4.3 classifies with the 7
    // models holding more than 10 samples; 1 keeps every model).
    size_t min_samples = 1;
};

struct SecClass
{
    uint64_t label = 0; // the model's cluster label
    Sec model;
};

struct Classification
{
    bool unknown = true;
    uint64_t label = 0;    // the class, when not unknown
    double similarity = 0; // to the most similar model (also when unknown); 0 without classes
};

class SecClassifier
{
  public:
    SecClassifier(std::vector<SecClass> classes, SimilarityFunction similarity, ClassifierParams params = {});
    static SecClassifier fromModels(const std::vector<SecModel>& models, SimilarityFunction similarity,
                                    ClassifierParams params = {});

    // The most similar class (the first of equal ones) when higher than the static threshold, else Unknown.
    Classification classify(const Sec& chain) const;
    const std::vector<SecClass>& classes() const { return classes_; }
    const ClassifierParams& params() const { return params_; }

  private:
    std::vector<SecClass> classes_;
    SimilarityFunction similarity_;
    ClassifierParams params_;
};

} // namespace smx::sec
