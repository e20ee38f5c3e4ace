// smx_msg_yaml: every smx type against Fast DDS's own serialization (decode, byte-exact encode,
// fromYaml, select), and on plain data: the IDL parser, the errors and their messages, matches().
#include <smx/idl_text.h>
#include <smx/msg_yaml.h>
#include <smx/msg/types.h>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <map>

using namespace smx;
using msgyaml::CodecError;
using msgyaml::Schema;

namespace {

const Schema& schema()
{
    static const Schema s = Schema::parse(msg::kIdlText);
    return s;
}

// The message of the CodecError that f throws.
template <class F> std::string errorOf(F&& f)
{
    try {
        f();
    } catch (const CodecError& e) {
        return e.what();
    }
    return "(no error)";
}

std::string flow(const YAML::Node& n)
{
    YAML::Emitter e;
    e << YAML::Flow << n;
    return e.c_str();
}

// The value at "a.b[2].c" in a decoded YAML tree, walked here independently of Schema::select.
YAML::Node at(YAML::Node n, const std::string& path)
{
    size_t i = 0;
    while (i < path.size()) {
        size_t j = path.find_first_of(".[", i);
        if (j == std::string::npos) j = path.size();
        const std::string name = path.substr(i, j - i);
        if (name == "size" && n.IsSequence())
            n.reset(YAML::Node(std::to_string(n.size())));
        else if (name == "size" && n.IsScalar())
            n.reset(YAML::Node(std::to_string(n.Scalar().size())));
        else if (j > i)
            n.reset(n[name]);
        while (j < path.size() && path[j] == '[') {
            const size_t close = path.find(']', j);
            n.reset(n[std::stoul(path.substr(j + 1, close - j - 1))]);
            j = close + 1;
        }
        i = j + (j < path.size() && path[j] == '.');
    }
    return n;
}

// Every leaf differs from the default (0, false, empty), every sequence has elements.
void requireNoDefaults(const YAML::Node& n, const std::string& path)
{
    INFO(path);
    if (n.IsMap()) {
        for (const auto& kv : n)
            requireNoDefaults(kv.second, path + "." + kv.first.Scalar());
    } else if (n.IsSequence()) {
        REQUIRE(n.size() > 0);
        for (size_t i = 0; i < n.size(); ++i)
            requireNoDefaults(n[i], path + "[" + std::to_string(i) + "]");
    } else {
        REQUIRE(n.IsScalar());
        const std::string& s = n.Scalar();
        REQUIRE(s != "");
        REQUIRE(s != "0");
        REQUIRE(s != "false");
    }
}

msg::Header header(uint64_t seq)
{
    msg::Header h;
    h.source("simulator");
    h.seq(seq);
    h.stamp_ns(-1700000000123456789LL);
    h.frame_id("camera");
    return h;
}

msg::Vector3 vec(double x, double y, double z)
{
    msg::Vector3 v;
    v.x(x), v.y(y), v.z(z);
    return v;
}

msg::Pose pose(double base)
{
    msg::Pose p;
    p.position(vec(base, base + 1, base + 2));
    p.orientation().x(0.5), p.orientation().y(-0.5), p.orientation().z(0.25), p.orientation().w(0.625);
    return p;
}

msg::KeyValue kv(const std::string& k, const std::string& v)
{
    msg::KeyValue x;
    x.key(k), x.value(v);
    return x;
}

using Expected = std::vector<std::pair<std::string, std::string>>;

// A typed sample serialized by Fast DDS: decoded (through toYaml), the fields have the values, select
// finds the same values in the bytes, and encode of the decoded YAML gives Fast DDS's bytes exactly.
template <class T> YAML::Node checkViaFastDds(const T& sample, const Expected& expected)
{
    const msg::MessageType& type = msg::typeOf<T>();
    INFO(type.name);
    const std::vector<uint8_t> cdr = msgyaml::serialize(type, &sample);
    REQUIRE(cdr.size() > 4);
    REQUIRE(cdr[0] == 0x00);
    REQUIRE(cdr[1] == 0x01); // little endian CDR, as Fast DDS writes on this host
    const YAML::Node y = msgyaml::toYaml(schema(), type, &sample);
    REQUIRE(flow(y) == flow(schema().decode(type.name, cdr.data(), cdr.size())));
    for (const auto& [path, value] : expected) {
        INFO(path);
        REQUIRE(at(y, path).IsScalar());
        REQUIRE(at(y, path).Scalar() == value);
        REQUIRE(schema().select(type.name, cdr.data(), cdr.size(), path).Scalar() == value);
    }
    REQUIRE(schema().encode(type.name, y) == cdr);
    return y;
}

const Expected kHeader = {{"header.source", "simulator"},
                          {"header.seq", "7"},
                          {"header.stamp_ns", "-1700000000123456789"},
                          {"header.frame_id", "camera"}};

Expected withHeader(Expected e)
{
    e.insert(e.begin(), kHeader.begin(), kHeader.end());
    return e;
}

// A hand-written sample of T with header(7): `fill` sets its other fields, `expected` (after the
// header's) is what decode and select find in it (checkViaFastDds).
template <class T> std::function<void()> headerSample(std::function<void(T&)> fill, Expected expected)
{
    return [fill = std::move(fill), expected = withHeader(std::move(expected))] {
        T sample;
        sample.header(header(7));
        fill(sample);
        checkViaFastDds(sample, expected);
    };
}

// One hand-written sample per message type, with values other than the defaults.
const std::map<std::string, std::function<void()>>& handWritten()
{
    static const std::map<std::string, std::function<void()>> samples = {
        {"smx::msg::Payload",
         headerSample<msg::Payload>(
             [](msg::Payload& p) {
                 p.data({0, 1, 254, 255});
             },
             {{"data[0]", "0"}, {"data[3]", "255"}, {"data.size", "4"}})},
        {"smx::msg::ComponentStatus",
         headerSample<msg::ComponentStatus>(
             [](msg::ComponentStatus& s) {
                 s.component_name("segmenter"), s.component_type("LccpSegmenter"), s.scenario("lccp");
                 s.process("perception"), s.hostname("lab-3"), s.pid(4242), s.state("connected");
                 s.last_error("none yet"), s.build_id("liblccp.so@9f86d081");
                 s.properties({kv("voxel_resolution", "0.008"), kv("seed_resolution", "0.02")});
                 s.metrics({kv("clouds", "12")});
                 msg::PortStatus in;
                 in.name("cloud"), in.topic("/sim/cloud"), in.type_name("smx::msg::PointCloud");
                 in.is_input(true), in.required(true), in.matched(-2), in.count(123456789012ULL);
                 in.rate_hz(29.97), in.latency_ms(1.5), in.drops(3);
                 msg::PortStatus out = in;
                 out.name("segments"), out.is_input(false), out.required(false), out.matched(1), out.rate_hz(0.125);
                 s.ports({in, out});
                 s.cpu_percent(87.5), s.rss_bytes(18446744073709551615ULL);
             },
             {{"component_name", "segmenter"},
              {"pid", "4242"},
              {"properties[1].key", "seed_resolution"},
              {"metrics[0].value", "12"},
              {"ports.size", "2"},
              {"ports[0].is_input", "true"},
              {"ports[0].matched", "-2"},
              {"ports[0].count", "123456789012"},
              {"ports[0].rate_hz", "29.97"},
              {"ports[1].name", "segments"},
              {"ports[1].is_input", "false"},
              {"ports[1].rate_hz", "0.125"},
              {"cpu_percent", "87.5"},
              {"rss_bytes", "18446744073709551615"}})},
        {"smx::msg::LogRecord",
         headerSample<msg::LogRecord>(
             [](msg::LogRecord& r) {
                 r.component_name("verifier"), r.process("p1"), r.level(5), r.message("push 'failed':\n  contact lost");
             },
             {{"level", "5"}, {"message", "push 'failed':\n  contact lost"}})},
        {"smx::msg::Control",
         headerSample<msg::Control>(
             [](msg::Control& c) {
                 c.target("segmenter"), c.command("set"), c.args({kv("concavity_tolerance_deg", "12.5"), kv("a", "")});
             },
             {{"command", "set"}, {"args[0].value", "12.5"}, {"args[1].value", ""}})},
        {"smx::msg::ControlReply",
         headerSample<msg::ControlReply>(
             [](msg::ControlReply& r) {
                 r.request_source("smx-cli"), r.request_seq(99), r.target("segmenter"), r.ok(true), r.message("set 1");
             },
             {{"request_seq", "99"}, {"ok", "true"}, {"message", "set 1"}})},
        {"smx::msg::PointCloud",
         headerSample<msg::PointCloud>(
             [](msg::PointCloud& c) {
                 c.width(2), c.height(1);
                 c.xyz({0.5f, -1.25f, std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                        0.1f, -3.0e38f});
                 c.rgb({1, 2, 3, 250, 251, 252});
             },
             {{"width", "2"},
              {"height", "1"},
              {"xyz[1]", "-1.25"},
              {"xyz[2]", ".nan"},
              {"xyz[3]", ".inf"},
              {"xyz[4]", "0.1"},
              {"xyz[5]", "-3e+38"},
              {"rgb[5]", "252"},
              {"xyz.size", "6"}})},
        {"smx::msg::LabeledPointCloud",
         headerSample<msg::LabeledPointCloud>(
             [](msg::LabeledPointCloud& c) {
                 c.width(1), c.height(2), c.xyz({1, 2, 3, 4, 5, 6}), c.rgb({9, 8, 7, 6, 5, 4});
                 c.labels({0, 4000000000u});
             },
             {{"height", "2"}, {"xyz[5]", "6"}, {"rgb[0]", "9"}, {"labels[1]", "4000000000"}})},
        {"smx::msg::PushCommand",
         headerSample<msg::PushCommand>(
             [](msg::PushCommand& p) {
                 p.target_id(3), p.contact_point(vec(0.1, -0.2, 0.9)), p.direction(vec(0, 1, 0));
                 p.distance(0.15), p.speed(0.05);
             },
             {{"target_id", "3"},
              {"contact_point.y", "-0.2"},
              {"direction.y", "1"},
              {"distance", "0.15"},
              {"speed", "0.05"}})},
        {"smx::msg::PushResult",
         headerSample<msg::PushResult>(
             [](msg::PushResult& r) {
                 r.command_seq(41), r.success(true), r.message("pushed"), r.distance_moved(0.149);
             },
             {{"command_seq", "41"}, {"success", "true"}, {"distance_moved", "0.149"}})},
        {"smx::msg::HandPose",
         headerSample<msg::HandPose>(
             [](msg::HandPose& h) {
                 h.palm(pose(1));
                 for (int i = 0; i < 5; ++i)
                     h.fingertips().push_back(vec(i, i * 0.5, -i));
             },
             {{"palm.position.z", "3"},
              {"palm.orientation.w", "0.625"},
              {"fingertips.size", "5"},
              {"fingertips[3].y", "1.5"},
              {"fingertips[4].z", "-4"}})},
        {"smx::msg::GraspCommand",
         headerSample<msg::GraspCommand>(
             [](msg::GraspCommand& g) {
                 g.pregrasp(pose(10)), g.grasp(pose(20)), g.speed(0.3);
             },
             {{"pregrasp.position.x", "10"},
              {"grasp.position.y", "21"},
              {"grasp.orientation.z", "0.25"},
              {"speed", "0.3"}})},
        {"smx::msg::CollisionEvent",
         headerSample<msg::CollisionEvent>(
             [](msg::CollisionEvent& e) {
                 e.collision(true), e.region_x(300), e.region_y(-20), e.region_width(64), e.region_height(48);
                 e.clusters(3), e.cluster(2), e.cluster_pixels(900), e.region_pixels(612), e.fingertip(4);
                 e.contact_point(vec(0.1, -0.2, 0.75)), e.step_ms(21.5);
             },
             {{"collision", "true"},
              {"region_y", "-20"},
              {"region_pixels", "612"},
              {"cluster", "2"},
              {"contact_point.z", "0.75"},
              {"step_ms", "21.5"}})},
        {"smx::msg::GraspCorrection",
         headerSample<msg::GraspCorrection>(
             [](msg::GraspCorrection& c) {
                 c.command_seq(12), c.attempt(2), c.strategy("rotation"), c.fingertip(-1);
                 c.translation(vec(0, 0.025, 0)), c.rotation(vec(0, 0, 0.436)), c.grasp(pose(5));
             },
             {{"command_seq", "12"},
              {"strategy", "rotation"},
              {"fingertip", "-1"},
              {"rotation.z", "0.436"},
              {"grasp.position.x", "5"}})},
        {"smx::msg::GraspOutcome",
         headerSample<msg::GraspOutcome>(
             [](msg::GraspOutcome& o) {
                 o.command_seq(12), o.success(false), o.collisions(3), o.corrections(2), o.message("gave up");
             },
             {{"success", "false"}, {"collisions", "3"}, {"message", "gave up"}})},
        {"smx::msg::ObjectMotionCommand",
         headerSample<msg::ObjectMotionCommand>(
             [](msg::ObjectMotionCommand& m) {
                 m.object_id(3), m.displacement(vec(0.005, 0, 0)), m.duration(0.5);
             },
             {{"object_id", "3"}, {"displacement.x", "0.005"}, {"duration", "0.5"}})},
        {"smx::msg::ObjectPose",
         headerSample<msg::ObjectPose>(
             [](msg::ObjectPose& m) {
                 m.object_id(1), m.centre(vec(0.02, -0.01, 0.75)), m.extent(vec(0.06, 0.06, 0.1));
                 m.inlier_fraction(0.25), m.seconds(0.125);
             },
             {{"object_id", "1"},
              {"centre.z", "0.75"},
              {"extent.z", "0.1"},
              {"inlier_fraction", "0.25"},
              {"seconds", "0.125"}})},
        {"smx::msg::EdgeCloud",
         headerSample<msg::EdgeCloud>(
             [](msg::EdgeCloud& m) {
                 m.cloud_seq(12), m.xyz({0.1f, 0.2f, 0.75f}), m.directions({1, 0, 0}), m.confidences({27});
                 m.sampled_points(900), m.confidence("forest"), m.suppressed(true), m.seconds(0.5);
             },
             {{"cloud_seq", "12"},
              {"xyz[2]", "0.75"},
              {"confidences[0]", "27"},
              {"confidence", "forest"},
              {"suppressed", "true"}})},
        {"smx::msg::CameraView",
         headerSample<msg::CameraView>(
             [](msg::CameraView& m) {
                 m.camera("camera1"), m.shot(3), m.width(2), m.height(1);
                 m.xyz({0.1f, 0.2f, 0.75f, 0, 0, 1}), m.rgb({1, 2, 3, 4, 5, 6});
                 m.camera_pose().position(vec(0.1, 0.6, 0.55));
                 m.calibration("calibrated"), m.calibration_residual(4.5f);
             },
             {{"camera", "camera1"},
              {"shot", "3"},
              {"camera_pose.position.y", "0.6"},
              {"xyz[2]", "0.75"},
              {"rgb[5]", "6"},
              {"calibration", "calibrated"},
              {"calibration_residual", "4.5"}})},
        {"smx::msg::ObjectRecognition",
         headerSample<msg::ObjectRecognition>(
             [](msg::ObjectRecognition& m) {
                 m.shot(3), m.state("recognized"), m.object_id(12), m.object_name("can red"), m.confidence(0.5);
                 m.ranked_ids({12, 13}), m.ranked_votes({0.5, 0.25}), m.view_states({"ok", "missing", "no checker"});
                 m.view_messages({"", "no view from camera1 within 1 s", "no checker"}), m.textlets(140), m.posed(true);
                 m.object_pose().position(vec(0.01, -0.02, 0)), m.pose_inliers(0.75);
                 m.recognition_seconds(0.05), m.pose_seconds(0.08);
                 m.truth_id(12), m.correct(true), m.pose_error(0.004);
             },
             {{"state", "recognized"},
              {"object_id", "12"},
              {"object_name", "can red"},
              {"ranked_ids[1]", "13"},
              {"ranked_votes[1]", "0.25"},
              {"view_states[1]", "missing"},
              {"view_messages[1]", "no view from camera1 within 1 s"},
              {"textlets", "140"},
              {"posed", "true"},
              {"object_pose.position.y", "-0.02"},
              {"pose_seconds", "0.08"},
              {"truth_id", "12"},
              {"correct", "true"},
              {"pose_error", "0.004"}})},
        {"smx::msg::SecMatrix",
         headerSample<msg::SecMatrix>(
             [](msg::SecMatrix& m) {
                 m.rows(2), m.cols(3), m.segment_a({1, 2}), m.segment_b({3, 4}), m.key_frames({0, 10, 20});
                 m.relations({'N', 'N', 'T', 'T', 'A', 'N'}), m.denoised(true);
             },
             {{"cols", "3"},
              {"segment_b[1]", "4"},
              {"key_frames[2]", "20"},
              {"relations[2]", "84"},
              {"denoised", "true"}})},
        {"smx::msg::SceneGraph",
         headerSample<msg::SceneGraph>(
             [](msg::SceneGraph& g) {
                 g.recording(3), g.frame(41), g.segments({2, 5, 9}), g.touch_a({2}), g.touch_b({9}), g.last(true);
             },
             {{"frame", "41"}, {"segments[2]", "9"}, {"touch_b[0]", "9"}, {"last", "true"}})},
        {"smx::msg::SecLabel",
         headerSample<msg::SecLabel>(
             [](msg::SecLabel& l) {
                 l.recording(3), l.label(2), l.new_model(false), l.unknown(false);
                 l.similarity(87.5), l.tau(72.1), l.models(5);
             },
             {{"label", "2"}, {"similarity", "87.5"}, {"tau", "72.1"}, {"models", "5"}})},
        {"smx::msg::ObjectHypotheses",
         headerSample<msg::ObjectHypotheses>(
             [](msg::ObjectHypotheses& o) {
                 o.cloud_seq(77);
                 for (uint32_t i = 1; i <= 2; ++i) {
                     msg::ObjectHypothesis h;
                     h.id(i), h.segment_labels({i, i + 10}), h.point_indices({100 * i, 100 * i + 1, 100 * i + 2});
                     h.centroid(vec(i, 0.25, 1)), h.extent(vec(0.1, 0.2, 0.3)), h.confidence(0.75f);
                     o.hypotheses().push_back(h);
                 }
             },
             {{"cloud_seq", "77"},
              {"hypotheses[1].id", "2"},
              {"hypotheses[1].segment_labels[1]", "12"},
              {"hypotheses[1].point_indices[2]", "202"},
              {"hypotheses[0].centroid.y", "0.25"},
              {"hypotheses[1].extent.z", "0.3"},
              {"hypotheses[1].confidence", "0.75"}})},
        {"smx::msg::VerifiedObject",
         headerSample<msg::VerifiedObject>(
             [](msg::VerifiedObject& v) {
                 v.object_id(5), v.hypothesis_id(2), v.verified(true), v.pushes(3), v.point_indices({4, 5, 6});
                 v.centroid(vec(0.5, 0.5, 1.25)), v.motion(pose(-1)), v.confidence(0.5f);
             },
             {{"object_id", "5"},
              {"verified", "true"},
              {"point_indices[2]", "6"},
              {"centroid.z", "1.25"},
              {"motion.position.x", "-1"},
              {"confidence", "0.5"}})},
        {"smx::msg::SegmentGraph",
         headerSample<msg::SegmentGraph>(
             [](msg::SegmentGraph& g) {
                 g.cloud_seq(11);
                 for (uint32_t i = 1; i <= 3; ++i) {
                     msg::Segment s;
                     s.label(i), s.points(1000 * i), s.supervoxels(i + 4);
                     s.centroid(vec(i, 12345.5 * i, -0.5)), s.bbox_min(vec(-1, -2, -3)), s.bbox_max(vec(1, 2, 3 * i));
                     g.segments().push_back(s);
                 }
                 g.edge_a({1, 1}), g.edge_b({2, 3}), g.ground_points(5000), g.warning("few points");
             },
             {{"cloud_seq", "11"},
              {"segments.size", "3"},
              {"segments[2].label", "3"},
              {"segments[1].points", "2000"},
              {"segments[0].supervoxels", "5"},
              {"segments[1].centroid.y", "24691"},
              {"segments[2].bbox_max.z", "9"},
              {"edge_b[1]", "3"},
              {"ground_points", "5000"},
              {"warning", "few points"},
              {"warning.size", "10"}})},
        {"smx::msg::Image",
         headerSample<msg::Image>(
             [](msg::Image& im) {
                 im.width(2), im.height(2), im.encoding("rgb8"), im.step(6);
                 for (uint8_t i = 0; i < 12; ++i)
                     im.data().push_back(uint8_t(i * 20));
             },
             {{"encoding", "rgb8"}, {"step", "6"}, {"data[11]", "220"}})},
    };
    return samples;
}

msg::SegmentGraph graphSample()
{
    msg::SegmentGraph g;
    g.header(header(7));
    g.cloud_seq(11);
    for (uint32_t i = 1; i <= 3; ++i) {
        msg::Segment s;
        s.label(i), s.points(1000 * i), s.supervoxels(i + 4);
        s.centroid(vec(i, 12345.5 * i, -0.5)), s.bbox_min(vec(-1, -2, -3)), s.bbox_max(vec(1, 2, 3 * i));
        g.segments().push_back(s);
    }
    g.edge_a({1, 1}), g.edge_b({2, 3}), g.ground_points(5000), g.warning("few points");
    return g;
}

// A VGA labeled cloud as the simulator sends it: 640 x 480, 3 floats, 3 bytes and one label a point.
const msg::LabeledPointCloud& vgaCloud()
{
    static const msg::LabeledPointCloud c = [] {
        msg::LabeledPointCloud c;
        c.header(header(7));
        c.width(640), c.height(480);
        const size_t n = 640 * 480;
        c.xyz().resize(3 * n);
        c.rgb().resize(3 * n);
        c.labels().resize(n);
        for (size_t i = 0; i < 3 * n; ++i)
            c.xyz()[i] = float(i) * 0.5f, c.rgb()[i] = uint8_t(i % 251);
        for (size_t i = 0; i < n; ++i)
            c.labels()[i] = uint32_t(i);
        return c;
    }();
    return c;
}

} // namespace

// ---- Real types against Fast DDS -----------------------------------------------------------------

TEST_CASE("the IDL text of the build parses and has every registered message type")
{
    for (const msg::MessageType* t : msg::allTypes()) {
        INFO(t->name);
        REQUIRE(schema().has(t->name));
        REQUIRE(schema().fullName(t->name) == t->name);
    }
    REQUIRE(schema().has("PointCloud"));
    REQUIRE(schema().fullName("PointCloud") == "smx::msg::PointCloud");
    REQUIRE(schema().fullName("Header") == "smx::msg::base::Header");
    REQUIRE(schema().fullName("base::Header") == "smx::msg::base::Header");
    REQUIRE(schema().has("smx::msg::Segment")); // nested structs too
    REQUIRE_FALSE(schema().has("Nope"));
    const std::string e = errorOf([] { schema().fullName("Nope"); });
    REQUIRE(e.find("unknown type 'Nope'") != std::string::npos);
    REQUIRE(e.find("smx::msg::PointCloud") != std::string::npos); // names the known types
}

TEST_CASE("every type: a hand-written sample serialized by Fast DDS decodes to its values and encodes byte-exact")
{
    REQUIRE(msg::allTypes().size() >= 16);
    for (const msg::MessageType* t : msg::allTypes()) {
        DYNAMIC_SECTION(t->name)
        {
            if (!handWritten().count(t->name))
                FAIL("no hand-written sample of " << t->name << ": add one to handWritten()");
            handWritten().at(t->name)();
        }
    }
}

TEST_CASE("every type: every field of the IDL set, through Fast DDS and back, byte-exact")
{
    // The fields come from the IDL (Schema::example), so fields added to the IDL are covered too.
    for (const msg::MessageType* t : msg::allTypes()) {
        DYNAMIC_SECTION(t->name)
        {
            const YAML::Node doc = schema().example(t->name);
            requireNoDefaults(doc, t->name);
            std::unique_ptr<void, void (*)(void*)> sample(t->create(), t->destroy);
            msgyaml::fromYaml(schema(), *t, doc, sample.get()); // encode, then Fast DDS deserializes
            REQUIRE(t->header(sample.get()).seq() != 0);
            REQUIRE(!t->header(sample.get()).source().empty());
            const std::vector<uint8_t> cdr = msgyaml::serialize(*t, sample.get()); // Fast DDS serializes
            REQUIRE(cdr == schema().encode(t->name, doc));
            REQUIRE(flow(schema().decode(t->name, cdr.data(), cdr.size())) == flow(doc));
            REQUIRE(flow(msgyaml::toYaml(schema(), *t, sample.get())) == flow(doc));
        }
    }
}

TEST_CASE("big-endian CDR decodes to the same values as little-endian")
{
    const msg::SegmentGraph g = graphSample();
    std::vector<char> buf(4096);
    eprosima::fastcdr::FastBuffer fb(buf.data(), buf.size());
    eprosima::fastcdr::Cdr be(fb, eprosima::fastcdr::Cdr::BIG_ENDIANNESS, eprosima::fastcdr::Cdr::DDS_CDR);
    be.serialize_encapsulation();
    g.serialize(be);
    const std::vector<uint8_t> cdrBe(buf.begin(), buf.begin() + long(be.getSerializedDataLength()));
    REQUIRE(cdrBe[1] == 0x00);
    const std::vector<uint8_t> cdrLe = msgyaml::serialize(msg::typeOf<msg::SegmentGraph>(), &g);
    REQUIRE(cdrBe != cdrLe);
    const std::string type = "SegmentGraph";
    REQUIRE(flow(schema().decode(type, cdrBe.data(), cdrBe.size())) ==
            flow(schema().decode(type, cdrLe.data(), cdrLe.size())));
    REQUIRE(schema().select(type, cdrBe.data(), cdrBe.size(), "segments[1].centroid.y").Scalar() == "24691");
    REQUIRE(schema().select(type, cdrBe.data(), cdrBe.size(), "header.stamp_ns").Scalar() == "-1700000000123456789");
    // Encoding is little endian: the decoded big-endian message encodes to Fast DDS's little-endian bytes.
    REQUIRE(schema().encode(type, schema().decode(type, cdrBe.data(), cdrBe.size())) == cdrLe);
}

TEST_CASE("fromYaml: hand-written YAML documents fill typed samples: missing fields are zero")
{
    SECTION("SegmentGraph with a sequence of structs")
    {
        const YAML::Node doc = YAML::Load(R"(
header: {source: lccp, seq: 12, stamp_ns: 1700000000000000000, frame_id: camera}
cloud_seq: 11
segments:
  - {label: 1, points: 1200, supervoxels: 9, centroid: {x: 0.1, y: -0.2, z: 1.5}}
  - label: 2
    bbox_max: {x: 1, y: 2, z: 3}
edge_a: [1]
edge_b: [2]
warning: "none"
)");
        msg::SegmentGraph g;
        msgyaml::fromYaml(schema(), msg::typeOf<msg::SegmentGraph>(), doc, &g);
        REQUIRE(g.header().source() == "lccp");
        REQUIRE(g.header().seq() == 12);
        REQUIRE(g.header().stamp_ns() == 1700000000000000000LL);
        REQUIRE(g.cloud_seq() == 11);
        REQUIRE(g.segments().size() == 2);
        REQUIRE(g.segments()[0].points() == 1200);
        REQUIRE(g.segments()[0].centroid().y() == -0.2);
        REQUIRE(g.segments()[1].label() == 2);
        REQUIRE(g.segments()[1].supervoxels() == 0);
        REQUIRE(g.segments()[1].bbox_max().z() == 3.0);
        REQUIRE(g.edge_a() == std::vector<uint32_t>{1});
        REQUIRE(g.ground_points() == 0);
        REQUIRE(g.warning() == "none");
    }
    SECTION("ComponentStatus with ports")
    {
        const YAML::Node doc = YAML::Load(R"(
component_name: segmenter
pid: -1
state: connected
properties: [{key: voxel_resolution, value: "0.008"}]
ports:
  - {name: cloud, is_input: true, matched: 2, count: 18446744073709551615, rate_hz: 29.97}
  - {name: segments, is_input: false, drops: 3}
cpu_percent: 1e2
)");
        msg::ComponentStatus s;
        msgyaml::fromYaml(schema(), msg::typeOf<msg::ComponentStatus>(), doc, &s);
        REQUIRE(s.component_name() == "segmenter");
        REQUIRE(s.pid() == -1);
        REQUIRE(s.properties().size() == 1);
        REQUIRE(s.properties()[0].value() == "0.008");
        REQUIRE(s.ports().size() == 2);
        REQUIRE(s.ports()[0].is_input());
        REQUIRE(s.ports()[0].count() == 18446744073709551615ULL);
        REQUIRE(s.ports()[0].rate_hz() == 29.97);
        REQUIRE_FALSE(s.ports()[1].is_input());
        REQUIRE(s.ports()[1].drops() == 3);
        REQUIRE(s.cpu_percent() == 100.0);
        REQUIRE(s.header().seq() == 0);
    }
    SECTION("HandPose fingertips, PointCloud with NaN, Payload bytes")
    {
        msg::HandPose h;
        msgyaml::fromYaml(schema(), msg::typeOf<msg::HandPose>(),
                          YAML::Load("palm: {orientation: {w: 1}}\nfingertips: [{x: 1}, {y: 2}, {z: -3.5}]"), &h);
        REQUIRE(h.palm().orientation().w() == 1.0);
        REQUIRE(h.fingertips().size() == 3);
        REQUIRE(h.fingertips()[2].z() == -3.5);
        msg::PointCloud c;
        msgyaml::fromYaml(schema(), msg::typeOf<msg::PointCloud>(),
                          YAML::Load("width: 0x10\nheight: 1\nxyz: [.nan, 0.1, -.inf]\nrgb: [255, 0, 3.0]"), &c);
        REQUIRE(c.width() == 16);
        REQUIRE(std::isnan(c.xyz()[0]));
        REQUIRE(c.xyz()[1] == 0.1f);
        REQUIRE(c.xyz()[2] == -std::numeric_limits<float>::infinity());
        REQUIRE(c.rgb() == std::vector<uint8_t>{255, 0, 3});
        msg::Payload p;
        msgyaml::fromYaml(schema(), msg::typeOf<msg::Payload>(), YAML::Load("{}"), &p);
        REQUIRE(p.data().empty());
        REQUIRE(p.header().source().empty());
    }
}

// ---- select ----------------------------------------------------------------------------------------

TEST_CASE("select: nested paths, indexes and .size in a SegmentGraph")
{
    const msg::SegmentGraph g = graphSample();
    const auto cdr = msgyaml::serialize(msg::typeOf<msg::SegmentGraph>(), &g);
    auto sel = [&](const std::string& p) { return schema().select("SegmentGraph", cdr.data(), cdr.size(), p); };
    REQUIRE(sel("header.seq").Scalar() == "7");
    REQUIRE(sel("segments.size").Scalar() == "3");
    REQUIRE(sel("segments[2].bbox_max.z").Scalar() == "9");
    REQUIRE(sel("edge_a.size").Scalar() == "2");
    REQUIRE(sel("warning.size").Scalar() == "10");
    REQUIRE(sel("header.source.size").Scalar() == "9");
    REQUIRE(sel("segments[1].centroid").IsMap());
    REQUIRE(flow(sel("segments[1].centroid")) == "{x: 2, y: 24691, z: -0.5}");
    REQUIRE(flow(sel("edge_b")) == "[2, 3]");
    REQUIRE(flow(sel("")) == flow(schema().decode("SegmentGraph", cdr.data(), cdr.size())));
}

TEST_CASE("select on a VGA cloud skips the sequences of primitives without reading them")
{
    const msg::LabeledPointCloud& c = vgaCloud();
    const auto cdr = msgyaml::serialize(msg::typeOf<msg::LabeledPointCloud>(), &c);
    REQUIRE(cdr.size() > 5000000);
    auto sel = [&](const std::string& p) { return schema().select("LabeledPointCloud", cdr.data(), cdr.size(), p); };
    REQUIRE(sel("xyz.size").Scalar() == "921600");
    REQUIRE(sel("rgb.size").Scalar() == "921600");
    REQUIRE(sel("labels.size").Scalar() == "307200");
    REQUIRE(sel("labels[307199]").Scalar() == "307199");
    REQUIRE(sel("rgb[921599]").Scalar() == std::to_string(921599 % 251));
    REQUIRE(sel("xyz[3]").Scalar() == "1.5");
    REQUIRE(sel("height").Scalar() == "480");
    REQUIRE(sel("header.frame_id").Scalar() == "camera");

    // 200 selects behind both big sequences: arithmetic, not element by element (each would be ~2 M reads).
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < 200; ++i)
        REQUIRE(sel("labels.size").Scalar() == "307200");
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    INFO(ms << " ms for 200 selects");
    REQUIRE(ms < 200.0);
}

TEST_CASE("decode with maxElements shows the first elements and how many more")
{
    const msg::LabeledPointCloud& c = vgaCloud();
    const auto cdr = msgyaml::serialize(msg::typeOf<msg::LabeledPointCloud>(), &c);
    msgyaml::DecodeOptions o;
    o.maxElements = 4;
    const YAML::Node y = schema().decode("LabeledPointCloud", cdr.data(), cdr.size(), o);
    REQUIRE(flow(y["xyz"]) == "[0, 0.5, 1, 1.5, ... 921596 more]");
    REQUIRE(flow(y["rgb"]) == "[0, 1, 2, 3, ... 921596 more]");
    REQUIRE(flow(y["labels"]) == "[0, 1, 2, 3, ... 307196 more]"); // after the skipped ones: still in step
    REQUIRE(y["height"].Scalar() == "480");
    REQUIRE(y["header"]["frame_id"].Scalar() == "camera");
}

TEST_CASE("select errors: an unknown field lists the fields there: an index out of range says the length")
{
    const msg::SegmentGraph g = graphSample();
    const auto cdr = msgyaml::serialize(msg::typeOf<msg::SegmentGraph>(), &g);
    auto err = [&](const std::string& p) {
        return errorOf([&] { schema().select("SegmentGraph", cdr.data(), cdr.size(), p); });
    };
    REQUIRE(err("header.sequence") ==
            "select 'header.sequence' on smx::msg::SegmentGraph: no field 'sequence' in smx::msg::base::Header "
            "(header) (fields: source, seq, stamp_ns, frame_id)");
    REQUIRE(err("segment.size") ==
            "select 'segment.size' on smx::msg::SegmentGraph: no field 'segment' in smx::msg::SegmentGraph "
            "(fields: header, cloud_seq, segments, edge_a, edge_b, ground_points, warning, ground_ms, supervoxel_ms, lccp_ms)");
    REQUIRE(err("segments[1].colour")
                .find("no field 'colour' in smx::msg::Segment (segments[1]) (fields: label, "
                      "points, supervoxels, centroid, bbox_min, bbox_max)") != std::string::npos);
    REQUIRE(err("segments[3].label") == "select 'segments[3].label' on smx::msg::SegmentGraph: segments[3]: index 3 "
                                        "out of range: segments has 3 elements");
    REQUIRE(err("edge_a[2]").find("index 2 out of range: edge_a has 2 elements") != std::string::npos);
    REQUIRE(err("segments.label")
                .find("segments is a sequence<smx::msg::Segment>: no field 'label' (use "
                      "segments[i].label or segments.size)") != std::string::npos);
    REQUIRE(err("cloud_seq[0]").find("cloud_seq is unsigned long long, not a sequence") != std::string::npos);
    REQUIRE(err("cloud_seq.x").find("cloud_seq is unsigned long long: no field 'x'") != std::string::npos);
    REQUIRE(err("warning.length").find("warning is a string: no field 'length' (a string has only .size)") !=
            std::string::npos);
    REQUIRE(err("segments.size.x").find("segments.size is a number") != std::string::npos);
    REQUIRE(err("segments[x]").find("bad index '[x]'") != std::string::npos);
    REQUIRE(err("header..seq").find("empty field name") != std::string::npos);
}

// ---- encode errors ---------------------------------------------------------------------------------

TEST_CASE("encode errors name the YAML line and the field path")
{
    auto err = [](const std::string& type, const std::string& yaml) {
        return errorOf([&] { schema().encode(type, YAML::Load(yaml)); });
    };
    SECTION("not a number, deep in a sequence of structs")
    {
        REQUIRE(err("SegmentGraph", "header: {seq: 1}\n"
                                    "segments:\n"
                                    "  - {label: 1}\n"
                                    "  - {label: 2}\n"
                                    "  - label: 3\n"
                                    "    centroid:\n"
                                    "      x: abc\n") == "line 7: segments[2].centroid.x: 'abc' is not a number");
    }
    SECTION("unknown fields list the fields of the struct")
    {
        REQUIRE(err("SegmentGraph", "cloud_seq: 1\nsegments:\n  - label: 1\n    colour: red\n") ==
                "line 4: segments[0].colour: unknown field 'colour' of smx::msg::Segment (fields: label, points, "
                "supervoxels, centroid, bbox_min, bbox_max)");
        REQUIRE(err("PointCloud", "header:\n  sequence: 3\n") ==
                "line 2: header.sequence: unknown field 'sequence' of smx::msg::base::Header (fields: source, seq, "
                "stamp_ns, frame_id)");
        // At the top level: the fields as the IDL has them (derived, not listed here).
        const std::string e = err("ComponentStatus", "nonsense: 1\n");
        const YAML::Node example = schema().example("ComponentStatus");
        std::string fields;
        for (const auto& kv : example)
            fields += (fields.empty() ? "" : ", ") + kv.first.Scalar();
        REQUIRE(e ==
                "line 1: nonsense: unknown field 'nonsense' of smx::msg::ComponentStatus (fields: " + fields + ")");
    }
    SECTION("wrong kinds")
    {
        REQUIRE(err("PointCloud", "width: 1\nheader: 5\n") ==
                "line 2: header: expected a map (the fields of smx::msg::base::Header), got a scalar");
        REQUIRE(err("SegmentGraph", "segments: {label: 1}\n") ==
                "line 1: segments: expected a sequence of smx::msg::Segment, got a map");
        REQUIRE(err("PointCloud", "width: [1, 2]\n") == "line 1: width: expected a scalar, got a sequence");
        REQUIRE(err("PointCloud", "header: {source: [a]}\n") ==
                "line 1: header.source: expected a string, got a sequence");
        REQUIRE(err("PointCloud", "[1, 2]\n") ==
                "line 1: (message): expected a map (the fields of smx::msg::PointCloud), got a sequence");
        REQUIRE(err("ControlReply", "ok: maybe\n") == "line 1: ok: 'maybe' is not a boolean (true or false)");
        REQUIRE(err("PointCloud", "width: 2.5\n") == "line 1: width: '2.5' is not an integer (unsigned long)");
    }
    SECTION("numbers out of the range of the field's type")
    {
        REQUIRE(err("PointCloud", "width: -1\n") ==
                "line 1: width: -1 is out of range of unsigned long (0..4294967295)");
        REQUIRE(err("Payload", "data: [1,\n  300]\n") == "line 2: data[1]: 300 is out of range of octet (0..255)");
        REQUIRE(err("Payload", "data: [-1]\n") == "line 1: data[0]: -1 is out of range of octet (0..255)");
        REQUIRE(err("PointCloud", "header: {seq: 18446744073709551616}\n") ==
                "line 1: header.seq: 18446744073709551616 is out of range of unsigned long long "
                "(0..18446744073709551615)");
        REQUIRE(err("PointCloud", "header: {stamp_ns: -9223372036854775809}\n") ==
                "line 1: header.stamp_ns: -9223372036854775809 is out of range of long long "
                "(-9223372036854775808..9223372036854775807)");
        REQUIRE(err("LogRecord", "level: 2147483648\n") ==
                "line 1: level: 2147483648 is out of range of long (-2147483648..2147483647)");
        REQUIRE(err("PointCloud", "xyz: [0, 1e39]\n") == "line 1: xyz[1]: 1e39 is out of range of float");
        // The limits themselves are in range.
        REQUIRE(err("PointCloud", "header: {stamp_ns: -9223372036854775808, seq: 18446744073709551615}\n"
                                  "width: 4294967295\nxyz: [3.4028234e38]\n") == "(no error)");
        REQUIRE(err("LogRecord", "level: -2147483648\n") == "(no error)");
    }
}

// ---- decode errors ---------------------------------------------------------------------------------

TEST_CASE("decode errors: truncated data names the field where the data ended")
{
    const msg::SegmentGraph g = graphSample();
    const auto cdr = msgyaml::serialize(msg::typeOf<msg::SegmentGraph>(), &g);
    // Every shorter buffer is an error (never a crash, never a message), for decode and for select.
    for (size_t n = 0; n < cdr.size(); ++n) {
        INFO("length " << n);
        REQUIRE(errorOf([&] { schema().decode("SegmentGraph", cdr.data(), n); }) != "(no error)");
        REQUIRE(errorOf([&] { schema().select("SegmentGraph", cdr.data(), n, "lccp_ms"); }) != "(no error)");
    }
    // Cut inside segments[1].centroid.y (the double 24691.0).
    const double y = 24691.0;
    const auto where = std::search(cdr.begin(), cdr.end(), reinterpret_cast<const uint8_t*>(&y),
                                   reinterpret_cast<const uint8_t*>(&y) + 8);
    REQUIRE(where != cdr.end());
    const size_t cut = size_t(where - cdr.begin()) + 4;
    REQUIRE(errorOf([&] { schema().decode("SegmentGraph", cdr.data(), cut); }) ==
            fmt::format("smx::msg::SegmentGraph: segments[1].centroid.y: the data ends at byte {} of {} (8 bytes "
                        "needed for the double)",
                        cut - 4, cut));
    REQUIRE(errorOf([&] {
                schema().select("SegmentGraph", cdr.data(), cut, "ground_points");
            }).find("segments[1].centroid.y: the data ends") != std::string::npos);
    REQUIRE(errorOf([&] { schema().decode("SegmentGraph", cdr.data(), cdr.size() - 1); }) ==
            fmt::format("smx::msg::SegmentGraph: lccp_ms: the data ends at byte {} of {} (8 bytes needed for the "
                        "double)",
                        cdr.size() - 8, cdr.size() - 1));
    // Cut inside the warning's characters ("few points" and its NUL: 11 bytes).
    const std::string few = "few points";
    const auto chars = std::search(cdr.begin(), cdr.end(), few.begin(), few.end());
    REQUIRE(chars != cdr.end());
    const size_t inWarning = size_t(chars - cdr.begin()) + 5;
    REQUIRE(errorOf([&] { schema().decode("SegmentGraph", cdr.data(), inWarning); }) ==
            fmt::format("smx::msg::SegmentGraph: warning: the data ends at byte {} of {} (11 bytes needed for the "
                        "characters)",
                        inWarning - 5, inWarning));

    // A cloud cut inside xyz: the sequence is checked as a whole.
    msg::PointCloud c;
    c.width(1000), c.height(1), c.xyz().resize(3000), c.rgb().resize(3000);
    const auto pc = msgyaml::serialize(msg::typeOf<msg::PointCloud>(), &c);
    REQUIRE(errorOf([&] {
                schema().decode("PointCloud", pc.data(), 100);
            }).find("smx::msg::PointCloud: xyz: the data ends at byte") != std::string::npos);
    REQUIRE(errorOf([&] {
                schema().decode("PointCloud", pc.data(), 100);
            }).find("(12000 bytes needed for the elements)") != std::string::npos);
    REQUIRE(errorOf([&] { schema().select("PointCloud", pc.data(), 100, "rgb.size"); }).find("xyz: the data ends") !=
            std::string::npos);
}

TEST_CASE("decode errors: encapsulation and booleans")
{
    const uint8_t shortBuf[] = {0x00, 0x01};
    REQUIRE(errorOf([&] { schema().decode("Payload", shortBuf, 2); }) ==
            "smx::msg::Payload: 2 bytes, less than the 4-byte CDR encapsulation header");
    const uint8_t plCdr[] = {0x00, 0x03, 0x00, 0x00, 0, 0, 0, 0};
    REQUIRE(errorOf([&] { schema().decode("Payload", plCdr, sizeof plCdr); }).find("0x0003 is not plain CDR") !=
            std::string::npos);
    msg::ControlReply r;
    auto cdr = msgyaml::serialize(msg::typeOf<msg::ControlReply>(), &r);
    const YAML::Node ok = schema().decode("ControlReply", cdr.data(), cdr.size());
    REQUIRE(ok["ok"].Scalar() == "false");
    // The boolean follows the empty target string: find it by encoding ok: true.
    const auto withTrue = schema().encode("ControlReply", YAML::Load("ok: true"));
    size_t i = 0;
    while (withTrue[i] == cdr[i])
        ++i;
    cdr[i] = 2;
    REQUIRE(errorOf([&] {
                schema().decode("ControlReply", cdr.data(), cdr.size());
            }).find("ControlReply: ok: boolean byte 2") != std::string::npos);
}

// ---- the IDL parser --------------------------------------------------------------------------------

TEST_CASE("IDL: scopes, #include lines, comments, keys, bounds, several declarators")
{
    const Schema s = Schema::parse(R"(#include "Other.idl"
/* a block
   comment */
module a {
  struct X { long v; };        // a comment
  module b {
    struct Y {
      @key X x;                // a::X from the enclosing module
      ::a::X y;
      sequence<sequence<short>, 4> nested;
      string<8> name;
      unsigned short u, w;
      char c;
    };
  };
};
)");
    REQUIRE(s.fullName("Y") == "a::b::Y");
    REQUIRE(s.has("a::X"));
    const YAML::Node doc =
        YAML::Load("x: {v: -5}\ny: {v: 6}\nnested: [[1, 2], [], [-32768]]\nname: eight ch\nu: 65535\nw: 1\nc: Z");
    const auto cdr = s.encode("Y", doc);
    REQUIRE(flow(s.decode("Y", cdr.data(), cdr.size())) ==
            "{x: {v: -5}, y: {v: 6}, nested: [[1, 2], [], [-32768]], name: eight ch, u: 65535, w: 1, c: Z}");
    REQUIRE(s.select("Y", cdr.data(), cdr.size(), "nested[2][0]").Scalar() == "-32768");
    REQUIRE(s.select("Y", cdr.data(), cdr.size(), "nested[1].size").Scalar() == "0");
    REQUIRE(errorOf([&] { s.encode("Y", YAML::Load("name: nine chars")); }) ==
            "line 1: name: 10 characters, more than the bound 8 of string");
    REQUIRE(errorOf([&] { s.encode("Y", YAML::Load("nested: [[], [], [], [], []]")); }) ==
            "line 1: nested: 5 elements, more than the bound 4");
    REQUIRE(errorOf([&] { s.encode("Y", YAML::Load("c: ZZ")); }) == "line 1: c: 'ZZ' is not one character");
}

TEST_CASE("plain data against Fast CDR: empty and non-empty sequences of doubles, booleans, strings")
{
    // Fast CDR aligns the elements of a sequence only when it has some: after an empty
    // sequence<double> (its count at bytes 0..3), the long follows at byte 4, not 8.
    const Schema s = Schema::parse("struct Q {\n  sequence<double> empty;\n  long a;\n  long b;\n"
                                   "  sequence<double> one;\n  boolean f;\n  double g;\n  string str;\n"
                                   "  sequence<boolean> bits;\n  octet o;\n  unsigned short u;\n};\n");
    for (auto endian : {eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS, eprosima::fastcdr::Cdr::BIG_ENDIANNESS}) {
        std::vector<char> buf(256);
        eprosima::fastcdr::FastBuffer fb(buf.data(), buf.size());
        eprosima::fastcdr::Cdr c(fb, endian, eprosima::fastcdr::Cdr::DDS_CDR);
        c.serialize_encapsulation();
        c << std::vector<double>{} << int32_t(-7) << int32_t(8) << std::vector<double>{1.5} << true << 2.25
          << std::string("") << std::vector<bool>{true, false, true} << uint8_t(200) << uint16_t(65000);
        const std::vector<uint8_t> cdr(buf.begin(), buf.begin() + long(c.getSerializedDataLength()));
        const std::string doc = "{empty: [], a: -7, b: 8, one: [1.5], f: true, g: 2.25, str: '', bits: [true, false, "
                                "true], o: 200, u: 65000}";
        REQUIRE(flow(s.decode("Q", cdr.data(), cdr.size())) == flow(YAML::Load(doc)));
        REQUIRE(cdr.size() == 4 + 58);
        REQUIRE(s.select("Q", cdr.data(), cdr.size(), "a").Scalar() == "-7");
        REQUIRE(s.select("Q", cdr.data(), cdr.size(), "u").Scalar() == "65000");
        REQUIRE(s.select("Q", cdr.data(), cdr.size(), "bits[2]").Scalar() == "true");
        if (endian == eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS) REQUIRE(s.encode("Q", YAML::Load(doc)) == cdr);
    }
}

TEST_CASE("IDL errors name the line")
{
    auto err = [](const std::string& idl) { return errorOf([&] { Schema::parse(idl); }); };
    REQUIRE(err("module m {\n  struct S {\n    long a;\n    wstring b;\n  };\n};\n") ==
            "IDL line 4: type 'wstring' is not supported");
    REQUIRE(err("module m {\n  enum Color { RED };\n};\n") ==
            "IDL line 2: unsupported IDL 'enum' (smx messages use modules and structs only)");
    REQUIRE(err("struct S {\n  long a;\n  Missing m;\n};\n") == "IDL line 3: unknown type 'Missing'");
    REQUIRE(err("struct S {\n  long a\n};\n") == "IDL line 3: expected ';' after the member, got '}'");
    REQUIRE(err("struct S {\n  @optional long a;\n};\n") == "IDL line 2: unsupported annotation @optional");
    REQUIRE(err("struct S {\n  long a[3];\n};\n") == "IDL line 2: array member 'a' is not supported");
    REQUIRE(err("struct S {\n  long a;\n  long a;\n};\n") == "IDL line 3: member 'a' of S is declared twice");
    REQUIRE(err("struct S {\n  long a;\n};\nstruct S { long b; };\n") == "IDL line 4: struct S is defined twice");
    REQUIRE(err("struct S { long a; };\nstruct T {\n  sequence<T> again;\n};\n") ==
            "IDL line 3: struct T contains itself (member 'again')");
    REQUIRE(err("module m {\n  struct S { long a; };\n") == "IDL line 3: module is not closed ('}' missing)");
    REQUIRE(err("struct S {\n  long double d;\n};\n") == "IDL line 2: long double is not supported");
    REQUIRE(err("struct S {\n  long a; $\n};\n") == "IDL line 2: unexpected character '$'");
    REQUIRE(err("struct S {};\n") == "IDL line 1: struct S has no members");
}

TEST_CASE("type names: an ambiguous short name lists the candidates")
{
    const Schema s = Schema::parse("module a { struct S { long v; }; };\nmodule b { struct S { long v; }; };\n");
    REQUIRE_FALSE(s.has("S"));
    REQUIRE(s.has("a::S"));
    REQUIRE(errorOf([&] { s.fullName("S"); }) == "type 'S' is ambiguous: a::S, b::S");
}

// ---- matches -----------------------------------------------------------------------------------------

TEST_CASE("matches: each operator true and false: numbers numerically")
{
    auto m = [](const std::string& value, const std::string& cond) {
        std::string why;
        const bool r = msgyaml::matches(YAML::Load(value), YAML::Load(cond), "v", &why);
        REQUIRE(r == why.empty());
        return r;
    };
    // A scalar condition: equality.
    REQUIRE(m("3", "3.0"));
    REQUIRE(m("0.5", "5e-1"));
    REQUIRE_FALSE(m("3", "4"));
    REQUIRE(m("camera", "camera"));
    REQUIRE_FALSE(m("camera", "Camera"));
    REQUIRE(m("true", "true"));
    REQUIRE_FALSE(m("true", "false"));
    REQUIRE(m("18446744073709551615", "18446744073709551615"));
    REQUIRE_FALSE(m("18446744073709551615", "18446744073709551614")); // not through double
    REQUIRE(m(".nan", ".nan"));
    REQUIRE(m("[1, 2]", "[1.0, 2]"));
    REQUIRE_FALSE(m("[1, 2]", "[1, 2, 3]"));
    // Operators.
    REQUIRE(m("3", "{eq: 3}"));
    REQUIRE_FALSE(m("3", "{eq: 2}"));
    REQUIRE(m("3", "{ne: 2}"));
    REQUIRE_FALSE(m("3", "{ne: 3.0}"));
    REQUIRE(m("3", "{lt: 10}")); // numerically, not "3" < "10" as text
    REQUIRE_FALSE(m("3", "{lt: 3}"));
    REQUIRE(m("3", "{le: 3}"));
    REQUIRE_FALSE(m("3", "{le: 2.99}"));
    REQUIRE(m("3", "{gt: -1}"));
    REQUIRE_FALSE(m("3", "{gt: 3}"));
    REQUIRE(m("3", "{ge: 3}"));
    REQUIRE_FALSE(m("3", "{ge: 4}"));
    REQUIRE_FALSE(m("abc", "{gt: 1}")); // not a number: no order with a number
    REQUIRE(m("b", "{gt: a}"));         // two texts: string order
    REQUIRE(m("connected", "{in: [created, connected]}"));
    REQUIRE_FALSE(m("failed", "{in: [created, connected]}"));
    REQUIRE(m("2", "{in: [1, 2.0]}"));
    REQUIRE(m("lccp_segmenter", "{contains: segm}"));
    REQUIRE_FALSE(m("lccp_segmenter", "{contains: push}"));
    REQUIRE(m("[1, 2, 3]", "{contains: 2.0}"));
    REQUIRE_FALSE(m("[1, 2, 3]", "{contains: 5}"));
    REQUIRE(m("connected", "{matches: '^conn'}"));
    REQUIRE_FALSE(m("connected", "{matches: '^dis'}"));
    REQUIRE(m("push 3 of 4", "{matches: '\\d of \\d'}")); // a search, not a full match
    REQUIRE(m("5", "{ge: 4, le: 10}"));
    REQUIRE_FALSE(m("11", "{ge: 4, le: 10}"));
}

TEST_CASE("matches: why says what was found and expected: bad conditions throw with the line")
{
    std::string why;
    REQUIRE_FALSE(msgyaml::matches(YAML::Node("3"), YAML::Load("{ge: 4}"), "segments.size", &why));
    REQUIRE(why == "segments.size = 3, expected ge 4");
    REQUIRE_FALSE(msgyaml::matches(YAML::Node("3"), YAML::Load("{ge: 1, le: 2}"), "segments.size", &why));
    REQUIRE(why == "segments.size = 3, expected le 2");
    REQUIRE_FALSE(msgyaml::matches(YAML::Node("sim"), YAML::Load("simulator"), "header.source", &why));
    REQUIRE(why == "header.source = sim, expected simulator");
    REQUIRE_FALSE(msgyaml::matches(YAML::Node("x"), YAML::Load("{in: [a, b]}"), "p", &why));
    REQUIRE(why == "p = x, expected in [a, b]");

    auto err = [](const std::string& cond) {
        return errorOf([&] { msgyaml::matches(YAML::Node("3"), YAML::Load(cond), "segments.size", nullptr); });
    };
    REQUIRE(err("ge: 1\naround: 3\n") == "line 2: segments.size: unknown operator 'around' (operators: eq, ne, lt, "
                                         "le, gt, ge, in, contains, matches)");
    // An unknown operator is reported even when an earlier operator is false.
    REQUIRE(err("ge: 100\naround: 3\n").find("unknown operator 'around'") != std::string::npos);
    REQUIRE(err("in: 3\n") == "line 1: segments.size: 'in' takes a list, e.g. in: [1, 2]");
    REQUIRE(err("lt: [1]\n") == "line 1: segments.size: 'lt' takes a scalar, got [1]");
    REQUIRE(err("matches: '('\n").find("line 1: segments.size: 'matches': bad regular expression '('") !=
            std::string::npos);
}

TEST_CASE("select + matches: a predicate on a received message")
{
    const msg::SegmentGraph g = graphSample();
    const auto cdr = msgyaml::serialize(msg::typeOf<msg::SegmentGraph>(), &g);
    const YAML::Node checks = YAML::Load(R"(
segments.size: {ge: 3}
segments[1].points: 2000
segments[2].centroid.x: {gt: 2.5, lt: 3.5}
header.source: {matches: "^sim"}
warning: {contains: few}
)");
    for (const auto& c : checks) {
        std::string why;
        const std::string path = c.first.Scalar();
        INFO(path);
        REQUIRE(msgyaml::matches(schema().select("SegmentGraph", cdr.data(), cdr.size(), path), c.second, path, &why));
    }
    std::string why;
    REQUIRE_FALSE(msgyaml::matches(schema().select("SegmentGraph", cdr.data(), cdr.size(), "segments.size"),
                                   YAML::Load("{ge: 4}"), "segments.size", &why));
    REQUIRE(why == "segments.size = 3, expected ge 4");
}
