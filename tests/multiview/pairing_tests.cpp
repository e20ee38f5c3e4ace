// The ObjectRecognizer plugin in an in-process host pairs each shot with the truth of its stamp,
// whichever comes first and however late (issue 26): in order, truth first, and truth a second late,
// every result names its own shot's true object. Views without points give "no object" (no model work).
#include "../support/plugin_run.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

namespace {

int64_t stampOf(int k)
{
    return 1000000000 + int64_t(k) * 500000000;
}

smx::msg::CameraView view(int k)
{
    smx::msg::CameraView v;
    v.header().stamp_ns(stampOf(k));
    v.header().frame_id("camera0");
    v.camera("camera0");
    v.shot(uint64_t(k));
    v.camera_pose().orientation().w(1.0);
    v.width(4);
    v.height(3);
    v.xyz(std::vector<float>(36, std::nanf("")));
    v.rgb(std::vector<uint8_t>(36, 0));
    v.calibration("calibrated");
    return v;
}

smx::msg::ObjectPose truth(int k)
{
    smx::msg::ObjectPose t;
    t.header().stamp_ns(stampOf(k));
    t.header().frame_id("world");
    t.object_id(uint32_t(10 + k));
    t.placement().orientation().w(1.0);
    return t;
}

using smx::test::Order;

// Three shots of one view: "shot:truth_id" per result.
std::vector<std::string> results(Order order)
{
    smx::test::PluginRun run(SMX_MULTIVIEW_PLUGIN, "recognizer_pairing",
                             smx::test::componentEntry("recognizer", "ObjectRecognizer", "views: 1, truth_wait_s: 60",
                                                       "view0: /orp/view0, truth: /orp/truth",
                                                       "recognition: /orp/recognition"));
    auto* views = run.writer<smx::msg::CameraView>("/orp/view0");
    auto* truths = run.writer<smx::msg::ObjectPose>("/orp/truth");
    auto* out = run.reader<smx::msg::ObjectRecognition>("/orp/recognition");
    run.connect("recognizer");
    smx::test::feed(
        order, 3, [&](int k) { smx::test::write(views, view(k)); }, [&](int k) { smx::test::write(truths, truth(k)); });
    const std::vector<std::string> got =
        smx::test::takeDescribed<smx::msg::ObjectRecognition>(out, 3, [](const smx::msg::ObjectRecognition& r) {
            return std::to_string(r.shot()) + ":" + std::to_string(r.truth_id()) + ":" + r.state();
        });
    CHECK(run.state("recognizer") == smx::State::Connected);
    return got;
}

} // namespace

TEST_CASE("plugin: each shot is judged against the truth of its stamp, in order, truth first or a second late")
{
    CHECK(smx::test::sameInEveryOrder(results) ==
          std::vector<std::string>{"1:11:no object", "2:12:no object", "3:13:no object"});
}
