#include <smx/sec/classifier.h>

#include <stdexcept>

namespace smx::sec {

SecClassifier::SecClassifier(std::vector<SecClass> classes, SimilarityFunction similarity, ClassifierParams params)
    : classes_(std::move(classes)), similarity_(std::move(similarity)), params_(params)
{
    if (!similarity_) throw std::invalid_argument("SecClassifier needs a similarity function");
}

SecClassifier SecClassifier::fromModels(const std::vector<SecModel>& models, SimilarityFunction similarity,
                                        ClassifierParams params)
{
    std::vector<SecClass> classes;
    for (const auto& m : models)
        if (m.sampleCount() >= params.min_samples) classes.push_back({m.label(), m.sec()});
    return SecClassifier(std::move(classes), std::move(similarity), params);
}

Classification SecClassifier::classify(const Sec& chain) const
{
    Classification c;
    bool any = false;
    for (const auto& k : classes_) {
        const double s = similarity_(k.model, chain);
        if (!any || s > c.similarity) {
            c.similarity = s;
            c.label = k.label;
            any = true;
        }
    }
    // Section 4.3: "Once the highest semantic similarity ... is higher than this threshold, the sample is
    // assigned to that class"; otherwise the class Unknown.
    c.unknown = !any || !(c.similarity > params_.static_threshold);
    if (c.unknown) c.label = 0;
    return c;
}

} // namespace smx::sec
