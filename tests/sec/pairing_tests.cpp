// The SecClassifier plugin in an in-process host classifies each chain by the models learned up to the
// chain before it (the chain's previous_recording, the models' recording and set size), whichever comes
// first and however late (issue 26): models in order, first, and a second late give the same classes.
#include "../support/plugin_run.h"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

namespace {

// Two chains of one and two segment pairs that do not resemble each other.
smx::msg::SecMatrix chainX()
{
    smx::msg::SecMatrix m;
    m.rows(1), m.cols(2), m.segment_a({1}), m.segment_b({2}), m.key_frames({0, 10}), m.relations({'N', 'T'});
    m.denoised(true);
    return m;
}

smx::msg::SecMatrix chainY()
{
    smx::msg::SecMatrix m;
    m.rows(2), m.cols(3), m.segment_a({1, 2}), m.segment_b({3, 3}), m.key_frames({0, 5, 9});
    m.relations({'T', 'N', 'N', 'A', 'N', 'T'});
    m.denoised(true);
    return m;
}

smx::msg::SecMatrix chain(smx::msg::SecMatrix m, uint64_t recording, uint64_t previous)
{
    m.recording(recording);
    m.previous_recording(previous);
    return m;
}

smx::msg::SecMatrix model(smx::msg::SecMatrix m, uint64_t label, uint64_t after, uint32_t setSize)
{
    m.label(label);
    m.samples(1);
    m.recording(after);
    m.models(setSize);
    return m;
}

using smx::test::Order;

// Chains X, X, Y (recordings 1, 2, 3); after 1 the model {1: X}, after 2 {1: X, 2: Y}: "recording:label".
std::vector<std::string> classes(Order order)
{
    smx::test::PluginRun run(SMX_SEC_PLUGIN, "sec_classifier_pairing",
                             smx::test::componentEntry("classifier", "SecClassifier", "models_wait_s: 60",
                                                       "chains: /scp/chains, models: /scp/models",
                                                       "labels: /scp/classes"));
    auto* chains = run.writer<smx::msg::SecMatrix>("/scp/chains");
    auto* models = run.writer<smx::msg::SecMatrix>("/scp/models");
    auto* out = run.reader<smx::msg::SecLabel>("/scp/classes");
    run.connect("classifier");
    const std::vector<smx::msg::SecMatrix> cs = {chain(chainX(), 1, 0), chain(chainX(), 2, 1), chain(chainY(), 3, 2)};
    const std::vector<std::vector<smx::msg::SecMatrix>> sets = {{model(chainX(), 1, 1, 1)},
                                                                {model(chainX(), 1, 2, 2), model(chainY(), 2, 2, 2)}};
    // The chain of recording k, and the models learned from it (none from the last).
    smx::test::feed(
        order, 3, [&](int k) { smx::test::write(chains, cs[size_t(k - 1)]); },
        [&](int k) {
            if (size_t(k) <= sets.size())
                for (const auto& m : sets[size_t(k - 1)])
                    smx::test::write(models, m);
        });
    const std::vector<std::string> got =
        smx::test::takeDescribed<smx::msg::SecLabel>(out, 3, [](const smx::msg::SecLabel& l) {
            return std::to_string(l.recording()) + ":" + (l.unknown() ? "unknown" : std::to_string(l.label()));
        });
    CHECK(run.state("classifier") == smx::State::Connected);
    return got;
}

} // namespace

TEST_CASE("plugin: each chain is classified by the models learned up to the chain before it, in order, models first or "
          "a second late")
{
    CHECK(smx::test::sameInEveryOrder(classes) == std::vector<std::string>{"1:unknown", "2:1", "3:2"});
}
