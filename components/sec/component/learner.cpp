// SecLearner and SecClassifier: sections 3.4 and 4.3 behind ports (smx_sec's learner.h, classifier.h).
#include "convert.h"

#include <smx/component.h>
#include <smx/pairing.h>
#include <smx/sec/classifier.h>
#include <smx/sec/learner.h>
#include <smx/sec/similarity.h>

#include <fmt/format.h>

#include <filesystem>
#include <map>
#include <optional>

namespace smx::sec {

namespace {

const SimilarityFunction kSimilarity = [](const Sec& a, const Sec& b) { return similarity(a, b); };

// The chain of a SecMatrix, or nothing (with a warning naming the recording and what does not fit).
std::optional<Sec> chainOf(const msg::SecMatrix& c, spdlog::logger& log)
{
    try {
        return fromMsg(c);
    } catch (const std::invalid_argument& e) {
        log.warn("chain of recording {}: {}: dropped", c.recording(), e.what());
        return std::nullopt;
    }
}

// SecLearner's setting: the plugin's own (the learner's parameters are the paper's, learner.h).
struct LearnerSettings
{
    std::string model_file; // empty: none
};

const ParamBindings<LearnerSettings>& learnerBindings()
{
    return bindOnce<LearnerSettings>([](ParamBindings<LearnerSettings>& b) {
        b.bind("model_file", &LearnerSettings::model_file)
            .description("models loaded at start when the file exists and saved after every sample (empty: none)");
    });
}

// SecClassifier's settings: the classifier's parameters (classifier.h, section 4.3's 72) and the plugin's
// wait for the models.
struct ClassifierSettings
{
    ClassifierParams classifier;
    double models_wait_s = 5.0;
};

const ParamBindings<ClassifierSettings>& classifierBindings()
{
    return bindOnce<ClassifierSettings>([](ParamBindings<ClassifierSettings>& b) {
        b.bind<double>("threshold", [](ClassifierSettings& s) -> double& { return s.classifier.static_threshold; })
            .range(0, 100)
            .description("static threshold (section 4.3: 72)");
        b.bind<size_t>("min_samples", [](ClassifierSettings& s) -> size_t& { return s.classifier.min_samples; })
            .range(1, 1e6)
            .description("models with fewer samples are not classes");
        b.bind("models_wait_s", &ClassifierSettings::models_wait_s)
            .unit("s")
            .range(0.01, 600)
            .description("with models wired, a chain waits this long for the models learned up to the chain "
                         "before it (then it takes the newest set there is, logged)");
    });
}

} // namespace

class SecLearnerComponent : public Component
{
  public:
    static void describe(ManifestBuilder& m)
    {
        m.description(
            "Unsupervised incremental learning of manipulation models from event chains (Aksoy, "
            "Tamosiunaite, Woergoetter, section 3.4): tau by Otsu over the model similarities, join, start or "
            "merge, models updated by appendix C");
        m.input<msg::SecMatrix>("chains").qos("smx_reader_deep").description("de-noised event chains, one per sample");
        m.output<msg::SecLabel>("labels").description("per sample: its model, tau, the number of models");
        m.output<msg::SecMatrix>("models").description(
            "after each sample, every model's chain (label and samples set; recording: that sample's)");
        learnerBindings().declare(m);
    }

    void onInit() override
    {
        labels_.emplace(output<msg::SecLabel>("labels"));
        models_.emplace(output<msg::SecMatrix>("models"));
        applyProperties(learnerBindings(), settings_);
        const std::string& file = settings_.model_file;
        if (!file.empty() && std::filesystem::exists(file)) {
            learner_.load(file); // a bad file: "<path>:<line>: ..." and the component fails
            log().info("{} models loaded from {}, tau {:.1f}", learner_.models().size(), file, learner_.tau());
        }
        input<msg::SecMatrix>("chains").onMessage([this](const msg::SecMatrix& c) { onChain(c); });
    }

  private:
    void onChain(const msg::SecMatrix& c)
    {
        const std::optional<Sec> chain = chainOf(c, log());
        if (!chain) return;
        const SampleReport r = learner_.learn(*chain);
        msg::SecLabel l;
        l.recording(c.recording());
        l.label(r.label);
        l.new_model(r.new_model);
        l.unknown(false);
        l.similarity(r.best_similarity);
        l.tau(r.tau);
        l.models(uint32_t(r.model_count));
        labels_->publish(l);
        for (const SecModel& m : learner_.models()) {
            msg::SecMatrix out = toMsg(m.sec(), 0, true);
            out.label(m.label());
            out.samples(uint32_t(m.sampleCount()));
            out.recording(c.recording()); // the sample after which the models are these: one set per sample
            out.models(uint32_t(learner_.models().size()));
            models_->publish(out);
        }
        if (!settings_.model_file.empty()) learner_.save(settings_.model_file);
        setMetric("samples", std::to_string(r.sample + 1));
        setMetric("models", std::to_string(r.model_count));
        setMetric("tau", fmt::format("{:.1f}", r.tau));
        log().info("recording {}: {} model {} (similarity {:.1f}, tau {:.1f}), {} models{}", c.recording(),
                   r.new_model ? "new" : "joined", r.label, r.best_similarity, r.tau, r.model_count,
                   r.merged_labels.empty() ? "" : fmt::format(", merged {}", fmt::join(r.merged_labels, ", ")));
    }

    std::optional<Output<msg::SecLabel>> labels_;
    std::optional<Output<msg::SecMatrix>> models_;
    SecLearner learner_{kSimilarity};
    LearnerSettings settings_;
};

class SecClassifierComponent : public Component
{
  public:
    static void describe(ManifestBuilder& m)
    {
        m.description("Classifies event chains by the learned models (section 4.3): the most similar model above a "
                      "static threshold, else Unknown");
        m.input<msg::SecMatrix>("chains")
            .qos("smx_reader_deep")
            .description(
                "de-noised event chains to classify; each is classified by the models learned up to the chain it "
                "names as its previous_recording");
        m.input<msg::SecMatrix>("models").optional().description(
            "learned models (label, samples), a set per sample (recording, models): the classes");
        m.output<msg::SecLabel>("labels").description("per chain: its class, or unknown");
        classifierBindings().declare(m);
    }

    void onInit() override
    {
        out_.emplace(output<msg::SecLabel>("labels"));
        applyProperties(classifierBindings(), settings_);
        Chains::Options o;
        o.match = Chains::Match::AtOrBefore; // the set named, or when it never comes the newest before it
        o.timeout_s = settings_.models_wait_s;
        o.best_on_timeout = true;
        chains_ = Chains(o);
        chains_.addB(0, {}); // a chain with none before it: no models yet
        input<msg::SecMatrix>("models").onMessage([this](const msg::SecMatrix& m) { onModel(m); });
        input<msg::SecMatrix>("chains").onMessage([this](const msg::SecMatrix& c) {
            chains_.addA(c.previous_recording(), c, steadySeconds());
            drain();
        });
        every(0.1, [this] { drain(); });
    }

  private:
    using Classes = std::map<uint64_t, Sec>; // label -> model chain
    struct Set
    {
        uint32_t expected = 0;
        std::map<uint64_t, std::pair<uint32_t, Sec>> models; // label -> (samples, chain)
    };
    using Chains = Pairing<msg::SecMatrix, Classes, uint64_t>;

    // A set is complete when all `models` of its recording have come; then it is the partner of the chains
    // that name that recording as their previous one.
    void onModel(const msg::SecMatrix& m)
    {
        Set& set = sets_[m.recording()];
        set.expected = m.models();
        try {
            set.models[m.label()] = {m.samples(), fromMsg(m)};
        } catch (const std::invalid_argument& e) {
            log().warn("model {}: {}: ignored", m.label(), e.what());
            set.models[m.label()] = {0, Sec{}};
        }
        if (set.models.size() >= set.expected) {
            Classes classes;
            for (auto& [label, model] : set.models)
                if (model.first >= settings_.classifier.min_samples) classes[label] = std::move(model.second);
            chains_.addB(m.recording(), std::move(classes));
            sets_.erase(m.recording());
            drain();
        }
        while (sets_.size() > 8)
            sets_.erase(sets_.begin());
    }

    void drain()
    {
        const bool wait = input<msg::SecMatrix>("models").publishers() > 0;
        for (Chains::Result& r : chains_.poll(steadySeconds(), wait)) {
            const bool named = r.b && r.partner_key == r.key;
            if (wait && !named && r.key != 0 && !lateLogged_)
                log().warn("recording {}: the models learned up to recording {} have not come on {} ({}); classified "
                           "by the newest set before them (said once)",
                           r.a.recording(), r.key, input<msg::SecMatrix>("models").topic(),
                           r.why == Chains::Why::Paired ? std::string("a later set came") : Chains::explain(r));
            lateLogged_ = lateLogged_ || (wait && !named && r.key != 0);
            onChain(r.a, r.b ? *r.b : Classes{});
        }
    }

    void onChain(const msg::SecMatrix& c, const Classes& models)
    {
        const std::optional<Sec> chain = chainOf(c, log());
        if (!chain) return;
        std::vector<SecClass> classes;
        for (const auto& [label, model] : models)
            classes.push_back({label, model});
        const SecClassifier classifier(std::move(classes), kSimilarity, settings_.classifier);
        const Classification k = classifier.classify(*chain);
        msg::SecLabel l;
        l.recording(c.recording());
        l.label(k.unknown ? 0 : k.label);
        l.unknown(k.unknown);
        l.similarity(k.similarity);
        out_->publish(l);
        log().info("recording {}: {} (similarity {:.1f}, {} classes)", c.recording(),
                   k.unknown ? std::string("unknown") : "class " + std::to_string(k.label), k.similarity,
                   classifier.classes().size());
    }

    std::optional<Output<msg::SecLabel>> out_;
    ClassifierSettings settings_;
    std::map<uint64_t, Set> sets_; // model sets still coming, by the recording they follow
    Chains chains_;                // chains waiting for the models learned up to the chain before them
    bool lateLogged_ = false;
};

} // namespace smx::sec

SMX_REGISTER_COMPONENT(smx::sec::SecLearnerComponent, "SecLearner")
SMX_REGISTER_COMPONENT(smx::sec::SecClassifierComponent, "SecClassifier")
