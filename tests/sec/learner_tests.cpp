// Section 3.4 and Appendix C: the learner with hand-made similarities (a lookup keyed by the collapsed
// first row of a chain), model updating on hand-worked chains, the model file, and the classifier of
// section 4.3. Every expected value is worked out in the comments.
#include <smx/sec/classifier.h>
#include <smx/sec/learner.h>

#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include <unistd.h>

using namespace smx::sec;
using Catch::Detail::Approx;

namespace {

// Similarity by the collapsed first row: 100 for equal keys, the table otherwise (symmetric), 10 for
// pairs not in the table.
double lookupSimilarity(const Sec& a, const Sec& b)
{
    static const std::map<std::pair<std::string, std::string>, double> table = {
        {{"NTN", "ATA"}, 80}, {{"NTN", "ANA"}, 30},  {{"ATA", "ANA"}, 30},
        {{"NTN", "TNT"}, 20}, {{"NTNA", "NTN"}, 95}, {{"NTNA", "TNT"}, 85}, {{"ATN", "NTN"}, 60},
        {{"ATN", "ATA"}, 60}, {{"ATN", "ANA"}, 60},  {{"TNA", "NTN"}, 60},  {{"TNA", "ATA"}, 60},
        {{"TNA", "ANA"}, 60}, {{"TAT", "ATN"}, 85},  {{"TAT", "TNA"}, 90},
    };
    const std::string ka = collapsedRow(a.rows.at(0)), kb = collapsedRow(b.rows.at(0));
    if (ka == kb) return 100;
    for (const auto& key : {std::make_pair(ka, kb), std::make_pair(kb, ka)}) {
        const auto it = table.find(key);
        if (it != table.end()) return it->second;
    }
    return 10;
}

Sec chain(const std::vector<std::string>& rows)
{
    return Sec::fromStrings(rows);
}

// A model learned from the chains of `samples` in turn (label 1, samples numbered from 0).
SecModel learnedFrom(const std::vector<std::vector<std::string>>& samples)
{
    SecModel m = SecModel::fromSample(chain(samples[0]), 1, 0);
    for (size_t k = 1; k < samples.size(); ++k)
        m.absorb(SecModel::fromSample(chain(samples[k]), 1, k));
    return m;
}

std::vector<std::string> stateStrings(const SecModel& m)
{
    std::vector<std::string> out;
    for (const auto& s : m.states()) {
        std::string x;
        for (Relation r : s)
            x += toChar(r);
        out.push_back(x);
    }
    return out;
}

std::string tempPath(const std::string& name)
{
    return (std::filesystem::temp_directory_path() / ("smx_sec_" + name + "_" + std::to_string(::getpid()))).string();
}

void writeFile(const std::string& path, const std::string& text)
{
    std::ofstream(path) << text;
}

} // namespace

TEST_CASE("learner: rows compared by their collapsed relations (Appendix B's compression)")
{
    CHECK(collapsedRow(chain({"AANNTTNA"}).rows[0]) == "ANTNA");
    CHECK(collapsedRow(chain({"NNNN"}).rows[0]) == "N");
    CHECK(collapsedRow(chain({"ANTN"}).rows[0]) != collapsedRow(chain({"ANTA"}).rows[0]));
}

TEST_CASE("appendix C: a new model is its sample -- weights 1, distinct columns as states")
{
    // Sample A, rows hand-knife "ANTN" and knife-cucumber "NNTN"; columns (A,N) (N,N) (T,T) (N,N): the
    // fourth equals the second, so three states s0 = AN, s1 = NN, s2 = TT and the transitions
    // s0 -> s1, s1 -> s2, s2 -> s1, once each.
    const SecModel m = SecModel::fromSample(Sec::fromStrings({"ANTN", "NNTN"}, {{1, 2}, {2, 3}}), 7, 0);
    CHECK(m.label() == 7);
    CHECK(m.samples() == std::vector<uint64_t>{0});
    REQUIRE(m.rows().size() == 2);
    CHECK(m.rows()[0].relations == "ANTN");
    CHECK(m.rows()[1].relations == "NTN");
    CHECK(m.rows()[0].weight == 1);
    CHECK(m.rows()[1].pair == std::make_pair(2u, 3u));
    CHECK(stateStrings(m) == std::vector<std::string>{"AN", "NN", "TT"});
    CHECK(m.transitions() == TransitionCounts{{{0, 1}, 1}, {{1, 2}, 1}, {{2, 1}, 1}});
    // C.3-C.4 with one sample gives the sample back: s0 s1 s2 s1.
    CHECK(m.sec().toStrings() == std::vector<std::string>{"ANTN", "NNTN"});
    CHECK(m.sec().pairs == std::vector<std::pair<uint32_t, uint32_t>>{{1, 2}, {2, 3}});
    CHECK_THROWS_WITH(SecModel::fromSample(Sec{}, 1, 3), Catch::Contains("sample 3 is empty"));
}

TEST_CASE("appendix C: a new model gives its sample back where the sample returns to a state")
{
    // Rows "ANTTTNTNA" and "ANNTNNNNA": states s0 = AA, s1 = NN, s2 = TN, s3 = TT, the sample's path
    // s0 s1 s2 s3 s2 s1 s2 s1 s0. Counts: s1 -> s2 2, s2 -> s1 2, s2 -> s3 1, the others 1. The walk of
    // C.3-C.4 goes from s2 to s1 (2 > 1) and never sees s3: s0 s1 s2 s1 s2 s1 s0. Appendix C: a new
    // model's states are "directly equal to the states of xi_n".
    const Sec sample = Sec::fromStrings({"ANTTTNTNA", "ANNTNNNNA"}, {{1, 2}, {1, 3}});
    const SecModel m = SecModel::fromSample(sample, 1, 0);
    CHECK(m.paths() == std::vector<StatePath>{{0, 1, 2, 3, 2, 1, 2, 1, 0}});
    CHECK(m.sec().toStrings() == std::vector<std::string>{"ANTTTNTNA", "ANNTNNNNA"});
    // The same parts without the path: the walk.
    const SecModel walked =
        SecModel::fromParts(1, m.samples(), m.rows(), m.states(), m.transitions(), m.ends(), m.starts());
    CHECK(walked.sec().toStrings() == std::vector<std::string>{"ANTNTNA", "ANNNNNA"});
    // A second, equal sample: both paths are kept and the model is still the sample.
    SecModel two = m;
    two.absorb(SecModel::fromSample(sample, 2, 1));
    CHECK(two.paths().size() == 2);
    CHECK(two.sec().toStrings() == std::vector<std::string>{"ANTTTNTNA", "ANNTNNNNA"});
}

TEST_CASE("appendix C: weights, re-sorted rows, states and the refined model, worked by hand")
{
    SecModel m = SecModel::fromSample(Sec::fromStrings({"ANTN", "NNTN"}, {{1, 2}, {2, 3}}), 1, 0);
    // Sample B has the rows shuffled and a noise row: "NNTTN" (collapsed NTN), "ANTTN" (ANTN), "AAANN" (AN).
    // Rows: B0 matches model row 1 (weight 2), B1 model row 0 (weight 2), B2 is novel: row 2, weight 1.
    // The model's states get A for row 2: AN -> ANA, NN -> NNA, TT -> TTA.
    // B's columns re-sorted into the model's rows (ANTN, NTN, AN): ANA (= s0), NNA (= s1), TTA (= s2),
    // TTN (new s3), NNN (new s4). Transitions: s0->s1 2, s1->s2 2, s2->s1 1, s2->s3 1, s3->s4 1.
    m.absorb(SecModel::fromSample(Sec::fromStrings({"NNTTN", "ANTTN", "AAANN"}, {{5, 6}, {4, 5}, {4, 8}}), 9, 1));
    REQUIRE(m.rows().size() == 3);
    CHECK(m.rows()[0].weight == 2);
    CHECK(m.rows()[1].weight == 2);
    CHECK(m.rows()[2].weight == 1);
    CHECK(m.rows()[2].relations == "AN");
    CHECK(m.rows()[0].pair == std::make_pair(1u, 2u)); // the first sample's pair stays
    CHECK(m.samples() == std::vector<uint64_t>{0, 1});
    CHECK(stateStrings(m) == std::vector<std::string>{"ANA", "NNA", "TTA", "TTN", "NNN"});
    CHECK(m.transitions() == TransitionCounts{{{0, 1}, 2}, {{1, 2}, 2}, {{2, 1}, 1}, {{2, 3}, 1}, {{3, 4}, 1}});
    // Common rows: weight > |W|/2 = 2/2 = 1: rows 0 and 1; the noise row 2 is not.
    CHECK(m.commonRows() == std::vector<size_t>{0, 1});
    // On the common rows s3 = TT = s2 and s4 = NN = s1: groups AN, NN, TT with AN->NN 2, NN->TT 2,
    // TT->NN 1 + 1 = 2 (the TT->TT of s2->s3 is dropped); each may be taken ceil(2/2) = 1 time.
    // From AN: NN, TT, NN, then NN->TT is used up: AN NN TT NN.
    CHECK(m.sec().toStrings() == std::vector<std::string>{"ANTN", "NNTN"});
}

TEST_CASE("appendix C: common rows are those in more than half of the samples")
{
    // Three samples; row "ANTA" in all, "NTN" in two, "TNT" in one: 3 > 1.5, 2 > 1.5, 1 < 1.5.
    SecModel m = SecModel::fromSample(chain({"ANTA", "NTNN"}), 1, 0);
    m.absorb(SecModel::fromSample(chain({"ANTA", "NTNN"}), 2, 1));
    m.absorb(SecModel::fromSample(chain({"ANTA", "TNTT"}), 3, 2));
    CHECK(m.rows().size() == 3);
    CHECK(m.commonRows() == std::vector<size_t>{0, 1});
    CHECK(m.sec().rowCount() == 2);
    // Two samples with disjoint rows: both weights are exactly 2/2 = 1, so each row keeps its status: the
    // model's own NTN stays common, the newcomer ATA (not common before) does not.
    SecModel d = SecModel::fromSample(chain({"NTN"}), 1, 0);
    d.absorb(SecModel::fromSample(chain({"ATA"}), 2, 1));
    CHECK(d.commonRows() == std::vector<size_t>{0});
    CHECK(d.rows()[1].common == false);
    CHECK(d.sec().toStrings() == std::vector<std::string>{"NTN"});
}

TEST_CASE("appendix C: a model keeps as many rows as its samples have on average")
{
    // Three takings, the object row each time another variant: TN, TNTN (a flicker), TNAN (an occlusion).
    // Weights: ANTNA 3, TN 1, TNTN 1, TNAN 1 -- only ANTNA is above 3/2 (TN lost its status at the third
    // sample, 1 < 3/2). The samples have 6 / 3 = 2 rows on average: one more, the first of weight 1, TN.
    // Common rows alone would leave the hand row, a pushing.
    SecModel m = learnedFrom({{"ANTNA", "TTTNN"}, {"ANTNA", "TNTNN"}, {"ANTNA", "TNANN"}});
    REQUIRE(m.rows().size() == 4);
    CHECK(m.rows()[0].common);
    CHECK_FALSE(m.rows()[1].common);
    CHECK(m.commonRows() == std::vector<size_t>{0, 1});
    CHECK(m.sec().rowCount() == 2);
    // A fourth taking with TN: TN's weight 2 of 4 -- exactly half, not common (it was not), still kept as
    // the most frequent of the rest; 8 / 4 = 2 rows.
    m.absorb(SecModel::fromSample(chain({"ANTNA", "TTNNN"}), 1, 3));
    CHECK(m.commonRows() == std::vector<size_t>{0, 1});
}

TEST_CASE("appendix C: a row at exactly half of the samples keeps its status")
{
    // Rows ANTNA (all), NTA (the first two samples), NANTA (the last two): the model of a hiding whose
    // covered object was occluded twice. Weights after each sample and |W|/2:
    //   1: ANTNA 1, NTA 1           > 0.5: both common
    //   2: ANTNA 2, NTA 2           > 1
    //   3: NANTA 1 (novel)          1 < 1.5: not common
    //   4: NTA 2, NANTA 2 = 4/2     ties: NTA stays common, NANTA stays not common
    SecModel m = learnedFrom({{"ANTNA", "NNTTA"}, {"ANTNA", "NNTTA"}, {"ANTNA", "NANTA"}});
    CHECK(m.commonRows() == std::vector<size_t>{0, 1});
    m.absorb(SecModel::fromSample(chain({"ANTNA", "NANTA"}), 1, 3));
    REQUIRE(m.rows().size() == 3);
    CHECK(m.rows()[1].weight == 2);
    CHECK(m.rows()[2].weight == 2);
    CHECK(m.commonRows() == std::vector<size_t>{0, 1});
    // A fifth sample with NANTA: 3 > 2.5 makes it common, NTA's 2 < 2.5 not.
    m.absorb(SecModel::fromSample(chain({"ANTNA", "NANTA"}), 1, 4));
    CHECK(m.commonRows() == std::vector<size_t>{0, 2});
    // With "higher than |W|/2" alone, sample 2 would have left only ANTNA, a pushing.
}

TEST_CASE("appendix C: the walk ends where more samples ended than go on")
{
    // Two hidings hand-cover ANTNA, cover-object NNTTA (collapsed NTA) and a third whose object was
    // occluded before it was covered: NANTA, a novel row (weight 1 < 3/2, not common). On the common rows
    // (ANTNA, NTA) the first two run AN NN TT NT AA; the third lacks NTA (A): AA NA TA NA AA -- it starts
    // in the others' final state AA, so AA -> NA counts 1, and 3 samples ended in AA.
    SecModel m = learnedFrom({{"ANTNA", "NNTTA"}, {"ANTNA", "NNTTA"}, {"ANTNA", "NANTA"}});
    CHECK(m.commonRows() == std::vector<size_t>{0, 1});
    CHECK(m.ends() == StateCounts{{4, 3}}); // states AN NN TT NT AA ...: AA is state 4
    // The model takes the path two of the three samples took.
    CHECK(m.sec().toStrings() == std::vector<std::string>{"ANTNA", "NNTTA"});
    // Walked (a model file without paths): at AA, 3 ended against 1 going on: the walk ends there too.
    const SecModel walked =
        SecModel::fromParts(1, m.samples(), m.rows(), m.states(), m.transitions(), m.ends(), m.starts());
    CHECK(walked.sec().toStrings() == std::vector<std::string>{"ANTNA", "NNTTA"});
    // Without the end counts (a model file without "stop" lines) the walk follows the third sample on.
    const SecModel without = SecModel::fromParts(1, m.samples(), m.rows(), m.states(), m.transitions());
    CHECK(without.sec().toStrings() == std::vector<std::string>{"ANTNANTNA", "NNTTAAAAA"});
    const SecModel loaded = SecModel::fromParts(1, m.samples(), m.rows(), m.states(), m.transitions(), m.ends());
    CHECK(loaded.sec().str() == m.sec().str());
}

TEST_CASE("appendix C: the walk starts where most samples started")
{
    // The first sample's object was occluded before it was covered (NANTA, soon not common); the next two
    // are clean (NTA). On the common rows (ANTNA, NTA) the first sample starts in AA, the others in AN.
    SecModel m = learnedFrom({{"ANTNA", "NANTA"}, {"ANTNA", "NNTTA"}, {"ANTNA", "NNTTA"}});
    CHECK(m.commonRows() == std::vector<size_t>{0, 2});
    CHECK(m.starts().size() == 2);
    CHECK(m.sec().toStrings() == std::vector<std::string>{"ANTNA", "NNTTA"}); // the path of samples 1 and 2
    const SecModel walked =
        SecModel::fromParts(1, m.samples(), m.rows(), m.states(), m.transitions(), m.ends(), m.starts());
    CHECK(walked.sec().toStrings() == std::vector<std::string>{"ANTNA", "NNTTA"}); // from AN, where 2 started
    // From s_1, the first sample's first state, the walk would follow that sample: the object row all A.
    const SecModel from_s1 = SecModel::fromParts(1, m.samples(), m.rows(), m.states(), m.transitions(), m.ends());
    CHECK(from_s1.sec().toStrings() == std::vector<std::string>{"ANTNA", "AAAAA"});
}

TEST_CASE("appendix C: the most probable state sequence -- the samples' most frequent path, else the walk of C.3-C.4")
{
    // Rows hand "A T .. N" and tool-object "A N T .. N"; P withdraws the hand last, Q first:
    //   P: r0 ATTTN, r1 ANTNN -> columns a=AA b=TN c=TT b=TN d=NN
    //   Q: r0 ATTNN, r1 ANTTN -> columns a=AA b=TN c=TT e=NT d=NN
    // (rows collapse to ATN and ANTN in both). States in order of appearance: a b c d (P), then e (Q).
    const Sec p = chain({"ATTTN", "ANTNN"});
    const Sec q = chain({"ATTNN", "ANTTN"});
    // walk(m): the same model without paths, walked by eq. C.3-C.4.
    const auto walk = [](const SecModel& m) {
        return SecModel::fromParts(1, m.samples(), m.rows(), m.states(), m.transitions(), m.ends(), m.starts())
            .sec()
            .toStrings();
    };
    SECTION("P Q Q: Q's path twice; the walk: c->e counts 2, c->b 1, a b c e d, Q's columns too")
    {
        SecModel m = SecModel::fromSample(p, 1, 0);
        m.absorb(SecModel::fromSample(q, 1, 1));
        m.absorb(SecModel::fromSample(q, 1, 2));
        CHECK(stateStrings(m) == std::vector<std::string>{"AA", "TN", "TT", "NN", "NT"});
        // a->b 3, b->c 3, c->b 1, b->d 1, c->e 2, e->d 2
        CHECK(m.transitions() ==
              TransitionCounts{{{0, 1}, 3}, {{1, 2}, 3}, {{2, 1}, 1}, {{1, 3}, 1}, {{2, 4}, 2}, {{4, 3}, 2}});
        CHECK(m.sec().toStrings() == std::vector<std::string>{"ATTNN", "ANTTN"});
        CHECK(walk(m) == std::vector<std::string>{"ATTNN", "ANTTN"});
    }
    SECTION("Q P P: P's path twice; the walk: c->b counts 2, a b c b d, P's columns too")
    {
        SecModel m = SecModel::fromSample(q, 1, 0);
        m.absorb(SecModel::fromSample(p, 1, 1));
        m.absorb(SecModel::fromSample(p, 1, 2));
        CHECK(m.sec().toStrings() == std::vector<std::string>{"ATTTN", "ANTNN"});
        CHECK(walk(m) == std::vector<std::string>{"ATTTN", "ANTNN"});
    }
    SECTION("P Q: one path each, and their transitions count 1.5 on average each: the first sample's, P")
    {
        // P: a->b 2, b->c 2, c->b 1, b->d 1; Q: a->b 2, b->c 2, c->e 1, e->d 1.
        SecModel m = SecModel::fromSample(p, 1, 0);
        m.absorb(SecModel::fromSample(q, 1, 1));
        CHECK(m.sec().toStrings() == std::vector<std::string>{"ATTTN", "ANTNN"});
        // The walk: c->b and c->e count 1 each; the tie goes to the state not yet in the sequence, e.
        CHECK(walk(m) == std::vector<std::string>{"ATTNN", "ANTTN"});
    }
    SECTION("P Q Y: one path each; the path whose transitions are taken most often on average")
    {
        // Y: r0 ATNN, r1 ANTN (the same rows collapsed) -> a b e d. Counts: a->b 3, b->c 2, c->b 1, b->d 1,
        // c->e 1, e->d 2, b->e 1. Means: P (a b c b d) 7/4 = 1.75, Q (a b c e d) 8/4 = 2.0, Y (a b e d)
        // 6/3 = 2.0: Q, the earlier of the two -- not the first sample's P.
        SecModel m = SecModel::fromSample(p, 1, 0);
        m.absorb(SecModel::fromSample(q, 1, 1));
        m.absorb(SecModel::fromSample(chain({"ATNN", "ANTN"}), 1, 2));
        CHECK(m.sec().toStrings() == std::vector<std::string>{"ATTNN", "ANTTN"});
    }
    SECTION("a sample that lacked a common row does not give the model its states")
    {
        // R = the hand row alone (ATTNN), then P, P, R: the tool row ANTN has weight 2 of 4 and stays
        // common (exactly half, it became common with the second P). R's path twice, P's twice, equal
        // mean counts (2); R's path leaves the tool row Absent throughout, so P's is taken, not the first
        // sample's.
        const Sec r = chain({"ATTNN"});
        SecModel m = SecModel::fromSample(r, 1, 0);
        for (const Sec* x : {&p, &p, &r})
            m.absorb(SecModel::fromSample(*x, 1, 1));
        REQUIRE(m.commonRows().size() == 2);
        CHECK(m.sec().toStrings() == std::vector<std::string>{"ATTTN", "ANTNN"});
    }
    SECTION("one row A N T N A, walked: from the second N both T and A count 1; T, not yet visited")
    {
        const SecModel m = SecModel::fromSample(chain({"ANTNA"}), 1, 0);
        CHECK(m.sec().toStrings() == std::vector<std::string>{"ANTNA"});
        CHECK(walk(m) == std::vector<std::string>{"ANTNA"});
    }
}

TEST_CASE("appendix C: merging a model into another adds its weights, transitions and samples")
{
    SecModel a = SecModel::fromSample(chain({"ATTTN", "ANTNN"}), 1, 0);
    SecModel b = SecModel::fromSample(chain({"ANTTN", "ATTNN"}), 2, 1); // rows shuffled w.r.t. a
    b.absorb(SecModel::fromSample(chain({"ANTTN", "ATTNN"}), 2, 2));
    a.absorb(b);
    CHECK(a.samples() == std::vector<uint64_t>{0, 1, 2});
    REQUIRE(a.rows().size() == 2);
    CHECK(a.rows()[0].weight == 3); // ATN: 1 + 2
    CHECK(a.rows()[1].weight == 3); // ANTN: 1 + 2
    // b's columns in a's row order: AA TN TT NT NN; its transitions count 2 each. a's c->b 1 < c->e 2.
    CHECK(a.transitions().at({2, 4}) == 2);
    CHECK(a.sec().toStrings() == std::vector<std::string>{"ATTNN", "ANTTN"});
}

// Fig. 3's first three samples and two more that bring tau below the 80 % of the first two.
SecLearner figureThreeLearner()
{
    SecLearner learner(lookupSimilarity);
    for (const char* key : {"NTN", "ATA", "ANA", "ATN", "TNA"})
        learner.learn(chain({key}));
    return learner;
}

TEST_CASE("learner: Fig. 3 -- new models, tau, a merge when tau drops")
{
    SecLearner learner(lookupSimilarity);
    CHECK(learner.tau() == 100);
    // 1: no model; zeta = [100]: tau = 100, new model 1.
    SampleReport r = learner.learn(chain({"NTN"}));
    CHECK(r.sample == 0);
    CHECK(r.new_model);
    CHECK(r.label == 1);
    CHECK(r.tau == 100);
    CHECK(r.model_count == 1);
    // 2: 80 % to model 1 (the gray box); zeta over model and sample: 100, 80, 100 -> k* = 9, tau = 100
    // (the two 100 right of it; the paper: 90) > 80: new model 2.
    r = learner.learn(chain({"ATA"}));
    CHECK(r.new_model);
    CHECK(r.label == 2);
    CHECK(r.best_similarity == 80);
    CHECK(r.tau == 100);
    CHECK(r.model_count == 2);
    // 3: 30 % to both; zeta = {{100, 80, 30}, {80, 100, 30}, {30, 30, 100}}: k* = 4, tau = 95 (the
    // threshold test): no merge yet, new model 3.
    r = learner.learn(chain({"ANA"}));
    CHECK(r.tau == Approx(95));
    CHECK(r.k_star == 4);
    CHECK(r.merged_labels.empty());
    CHECK(r.new_model);
    CHECK(r.label == 3);
    // 4: ATN, 60 % to all three. Ten values: 100 (x4), 80, 30 (x2), 60 (x3): h4 = .2, h7 = .3, h9 = .1,
    // h10 = .4, mu_T = 7.8. k = 4..6: (1.56 - .8)^2 / .16 = 3.61; k = 7, 8: (3.9 - 2.9)^2 / .25 = 4.0;
    // k = 9: (4.68 - 3.8)^2 / .24 = 3.23 -> k* = 7, tau = (80 + 400) / 5 = 96: new model 4.
    r = learner.learn(chain({"ATN"}));
    CHECK(r.k_star == 7);
    CHECK(r.tau == Approx(96));
    CHECK(r.new_model);
    CHECK(r.label == 4);
    // 5: TNA, 60 % to the first three, 10 % to ATN. Fifteen values: 100 (x5), 80, 60 (x6), 30 (x2), 10:
    // h2 = 1, h4 = 2, h7 = 6, h9 = 1, h10 = 5 (/15), mu_T = 111/15 = 7.4. k = 2, 3: 2.08; k = 4..6:
    // omega = .2, mu = 10/15: (1.48 - .667)^2 / .16 = 4.13; k = 7, 8: omega = .6, mu = 52/15:
    // (4.44 - 3.467)^2 / .24 = 3.95; k = 9: 3.38 -> k* = 4, tau = (6 * 60 + 80 + 5 * 100) / 12 = 78.3.
    // Tau has dropped below 80 (the purple box): models 1 and 2 merge, 2 into 1 (equal sample counts, the
    // newer goes); the sample is 60 % to the merged model: new model 5.
    r = learner.learn(chain({"TNA"}));
    CHECK(r.k_star == 4);
    CHECK(r.tau == Approx(940.0 / 12));
    CHECK(r.merged_labels == std::vector<uint64_t>{2});
    CHECK(r.new_model);
    CHECK(r.label == 5);
    CHECK(r.model_count == 4);
    CHECK(learner.labelOfSample(1) == 1); // sample 1 switched from cluster 2 to 1 (Fig. 6)
    REQUIRE(learner.models().size() == 4);
    CHECK(learner.models()[0].samples() == std::vector<uint64_t>{0, 1});
    // Disjoint rows, both exactly 2/2: the kept model's NTN stays common, ATA (new to it) does not.
    CHECK(learner.models()[0].sec().toStrings() == std::vector<std::string>{"NTN"});
    CHECK(learner.modelSimilarities() ==
          SimilarityMatrix{{100, 30, 60, 60}, {30, 100, 60, 60}, {60, 60, 100, 10}, {60, 60, 10, 100}});
    CHECK_THROWS_AS(learner.labelOfSample(9), std::out_of_range);
}

TEST_CASE("learner: a sample above tau for two models joins the most similar one")
{
    SecLearner learner = figureThreeLearner();
    // TAT: 85 % to ATN (model 4), 90 % to TNA (model 5), 10 % to models 1 and 3. Fifteen values: 100 (x5),
    // 90, 85, 60 (x4), 30, 10 (x3): h2 = 3, h4 = 1, h7 = 4, h9 = 1, h10 = 6 (/15), mu_T = 107/15.
    // k = 2, 3: omega = .2, mu = .4: (1.427 - .4)^2 / .16 = 6.59; k = 4..6: omega = 4/15, mu = 10/15:
    // (1.902 - .667)^2 / .196 = 7.81; k = 7, 8: omega = 8/15, mu = 38/15: (3.804 - 2.533)^2 / .249 =
    // 6.49; k = 9: 5.48 -> k* = 4, tau = (4 * 60 + 85 + 90 + 5 * 100) / 11 = 915 / 11 = 83.2. Both 90 and
    // 85 are above: the sample joins model 5, the most similar.
    const SampleReport r = learner.learn(chain({"TAT"}));
    CHECK(r.k_star == 4);
    CHECK(r.tau == Approx(915.0 / 11));
    CHECK(r.label == 5);
    CHECK(r.best_similarity == 90);
    CHECK(r.merged_labels.empty());
    CHECK(learner.models()[3].sampleCount() == 2);
    CHECK(learner.models()[2].sampleCount() == 1);
}

TEST_CASE("learner: models saved and loaded, learning continues as without the round trip")
{
    SecLearner a(lookupSimilarity);
    for (const char* key : {"NTN", "ATA", "ANA", "NTN"})
        a.learn(Sec::fromStrings({key}, {{3, 4}}));
    const std::string path = tempPath("models");
    a.save(path);
    SecLearner b(lookupSimilarity);
    b.load(path);
    REQUIRE(b.models().size() == a.models().size());
    for (size_t i = 0; i < a.models().size(); ++i) {
        const SecModel &x = a.models()[i], &y = b.models()[i];
        CHECK(x.label() == y.label());
        CHECK(x.samples() == y.samples());
        REQUIRE(x.rows().size() == y.rows().size());
        for (size_t r = 0; r < x.rows().size(); ++r) {
            CHECK(x.rows()[r].relations == y.rows()[r].relations);
            CHECK(x.rows()[r].weight == y.rows()[r].weight);
            CHECK(x.rows()[r].pair == y.rows()[r].pair);
            CHECK(x.rows()[r].common == y.rows()[r].common);
        }
        CHECK(x.states() == y.states());
        CHECK(x.transitions() == y.transitions());
        CHECK(x.ends() == y.ends());
        CHECK(x.starts() == y.starts());
        CHECK(x.paths() == y.paths());
        CHECK(x.sec().str() == y.sec().str());
    }
    CHECK(a.modelSimilarities() == b.modelSimilarities());
    CHECK(a.tau() == b.tau());
    const SampleReport ra = a.learn(chain({"TNT"})), rb = b.learn(chain({"TNT"}));
    CHECK(rb.sample == 4);
    CHECK(rb.label == ra.label);
    // Models NTN (2 samples), ATA, ANA. TNT is 20 % to NTN, 10 % to the others; values 100 (x4), 80,
    // 30 (x2), 20, 10 (x2): k* = 4 (sigma^2 = 11.56 against 8.64 at k = 9 and 7.09 at k = 3), tau =
    // (80 + 400) / 5 = 96: a new model, label 4 -- labels continue after 3.
    CHECK(rb.tau == Approx(96));
    CHECK(rb.label == 4);
    CHECK(rb.tau == ra.tau);
    CHECK(rb.model_count == ra.model_count);
    std::remove(path.c_str());
}

TEST_CASE("learner: a bad model file is refused naming the file and the line")
{
    const std::string path = tempPath("bad");
    SecLearner learner(lookupSimilarity);
    const std::string head = "smx-sec-models 1\nnext_label 3\nnext_sample 2\n";
    // A file of `text` is refused with `error` in the message.
    const auto checkRefused = [&](const std::string& text, const std::string& error) {
        writeFile(path, text);
        CHECK_THROWS_WITH(learner.load(path), Catch::Contains(error));
    };
    checkRefused(head + "model 1\nsamples 0 1\nrow 2 1 2 NTN\nstate X\nend\n", path + ":7: relation 'X'");
    checkRefused(head + "model 1\nsamples 0 1\nrow 3 1 2 NTN\nstate N\nend\n",
                 path + ":8: model 1 row 0: weight 3 is not in 1..2");
    checkRefused(head + "model 1\nsamples 0\nrow 1 1 2 NTN\nstate NT\nend\n",
                 ":8: model 1 state 0 has 2 relations for 1 rows");
    checkRefused(head + "# comment\n\nmodel 1\nsamples 0\nrow 1 1 two NTN\n",
                 path + ":8: 'two' is not a non-negative integer");
    checkRefused(head + "model 1\nsamples 0\nrow 1 1 2 NTN\nstate N\n", ":7: model 1 has no 'end'");
    checkRefused(head + "models 1\n", path + ":4: unknown keyword 'models'");
    checkRefused("smx-sec-models 2\n", path + ":1: expected 'smx-sec-models 1'");
    checkRefused(head + "model 1\nsamples 0\nrow 1 1 2 NTN often\nstate N\nend\n",
                 path + ":6: row status 'often' is neither 'common' nor 'rare'");
    checkRefused(head + "model 1\nsamples 0\nrow 1 1 2 NTN common\nstate N\nstop 3 1\nend\n",
                 ":9: model 1 end in state 3 names no state or counts 0");
    checkRefused(head + "model 1\nsamples 0 1\nrow 2 1 2 NTN\nstate N\nstate T\npath 0 1 0\nend\n",
                 ":10: model 1 has 1 paths for 2 samples");
    checkRefused(head + "model 1\nsamples 0\nrow 1 1 2 NTN\nstate N\npath 0 4\nend\n",
                 ":9: model 1 path names state 4 of 1");
    checkRefused(head + "model 1\nsamples 5\nrow 1 1 2 NTN\nstate N\nend\n", ":8: sample 5 is not below next_sample");
    std::remove(path.c_str());
    CHECK_THROWS_WITH(learner.load(path), Catch::Contains(path + ": cannot be opened"));
    CHECK(learner.models().empty()); // nothing half-loaded
}

TEST_CASE("classifier: the most similar model above the static threshold 72, else Unknown")
{
    SecLearner learner(lookupSimilarity);
    for (const char* key : {"NTN", "ANA", "NTN"})
        learner.learn(chain({key}));
    // The second NTN: values 100, 30, 100, 100, 30, 100 -> k* = 4, tau = 100 (only 100s right of it). A
    // similarity of 100 counts as above a tau of 100 (LEARNING.md): it joins instead of starting a twin.
    REQUIRE(learner.models().size() == 2); // NTN with 2 samples, ANA with 1
    const SecClassifier all = SecClassifier::fromModels(learner.models(), lookupSimilarity);
    CHECK(all.classes().size() == 2);
    CHECK(ClassifierParams{}.static_threshold == 72);
    Classification c = all.classify(chain({"NTNA"})); // 95 % to NTN
    CHECK_FALSE(c.unknown);
    CHECK(c.label == 1);
    CHECK(c.similarity == 95);
    c = all.classify(chain({"ANA"}));
    CHECK(c.label == 2);
    c = all.classify(chain({"TNT"})); // 20 % to NTN, 10 % to ANA
    CHECK(c.unknown);
    CHECK(c.similarity == 20);
    // Exactly at the threshold is not "higher than" it: Unknown.
    const auto at72 = [](const Sec&, const Sec&) { return 72.0; };
    CHECK(SecClassifier::fromModels(learner.models(), at72).classify(chain({"NTN"})).unknown);
    const auto at73 = [](const Sec&, const Sec&) { return 73.0; };
    CHECK_FALSE(SecClassifier::fromModels(learner.models(), at73).classify(chain({"NTN"})).unknown);
    // Only models with at least min_samples samples are classes: ANA is then Unknown.
    ClassifierParams params;
    params.min_samples = 2;
    const SecClassifier big = SecClassifier::fromModels(learner.models(), lookupSimilarity, params);
    CHECK(big.classes().size() == 1);
    CHECK(big.classify(chain({"ANA"})).unknown);
    // No classes at all: everything Unknown.
    CHECK(SecClassifier({}, lookupSimilarity).classify(chain({"NTN"})).unknown);
}
