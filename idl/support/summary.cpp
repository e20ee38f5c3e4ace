#include <smx/msg/summary.h>

#include <cmath>
#include <fmt/format.h>

namespace smx::msg {
namespace {

std::string vec(const Vector3& v) { return fmt::format("({:.3f}, {:.3f}, {:.3f})", v.x(), v.y(), v.z()); }

std::string pose(const Pose& p)
{
    const auto& q = p.orientation();
    return fmt::format("{} q({:.3f}, {:.3f}, {:.3f}, {:.3f})", vec(p.position()), q.x(), q.y(), q.z(), q.w());
}

size_t finitePoints(const std::vector<float>& xyz)
{
    size_t n = 0;
    for (size_t i = 0; i + 2 < xyz.size(); i += 3) {
        if (std::isfinite(xyz[i]) && std::isfinite(xyz[i + 1]) && std::isfinite(xyz[i + 2])) ++n;
    }
    return n;
}

std::string cloud(uint32_t w, uint32_t h, const std::vector<float>& xyz)
{
    return fmt::format("{}x{} {} ({} points, {} finite)", w, h, h > 1 ? "organized" : "unorganized", xyz.size() / 3,
                       finitePoints(xyz));
}

template <class Seq, class F>
std::string list(const Seq& s, F f, size_t max = 8)
{
    std::string out = "[";
    for (size_t i = 0; i < s.size() && i < max; ++i) out += (i ? ", " : "") + f(s[i]);
    if (s.size() > max) out += fmt::format(", ... {} more", s.size() - max);
    return out + "]";
}

std::string withFull(std::string line, bool full, const std::string& details)
{
    return full ? line + "\n" + details : line;
}

}  // namespace

std::string summarize(const Header& h)
{
    return fmt::format("[{} #{} t={:.6f} frame={}]", h.source(), h.seq(), h.stamp_ns() * 1e-9,
                       h.frame_id().empty() ? "-" : h.frame_id());
}

std::string summarize(const Payload& m, bool full)
{
    return withFull(summarize(m.header()) + fmt::format(" payload {} bytes", m.data().size()), full,
                    fmt::format("data: {}", list(m.data(), [](uint8_t b) { return std::to_string(b); }, 32)));
}

std::string summarize(const PointCloud& m, bool full)
{
    return withFull(summarize(m.header()) + " cloud " + cloud(m.width(), m.height(), m.xyz()), full,
                    fmt::format("width: {}\nheight: {}\nxyz: {} floats\nrgb: {} bytes", m.width(), m.height(),
                                m.xyz().size(), m.rgb().size()));
}

std::string summarize(const LabeledPointCloud& m, bool full)
{
    std::vector<uint32_t> seen;
    for (uint32_t l : m.labels()) {
        if (l != 0 && (seen.empty() || seen.back() != l)) {
            bool found = false;
            for (uint32_t s : seen) found = found || s == l;
            if (!found) seen.push_back(l);
        }
        if (seen.size() > 10000) break;
    }
    return withFull(summarize(m.header()) + " labeled cloud " + cloud(m.width(), m.height(), m.xyz()) +
                        fmt::format(", {} labels", seen.size()),
                    full,
                    fmt::format("width: {}\nheight: {}\nxyz: {} floats\nrgb: {} bytes\nlabels: {} values", m.width(),
                                m.height(), m.xyz().size(), m.rgb().size(), m.labels().size()));
}

std::string summarize(const ObjectHypotheses& m, bool full)
{
    std::string details = "hypotheses:";
    for (const auto& h : m.hypotheses()) {
        details += fmt::format("\n  - id: {}\n    segments: {}\n    points: {}\n    centroid: {}\n    confidence: {:.3f}",
                               h.id(), list(h.segment_labels(), [](uint32_t l) { return std::to_string(l); }),
                               h.point_indices().size(), vec(h.centroid()), h.confidence());
    }
    return withFull(summarize(m.header()) + fmt::format(" {} hypotheses of cloud #{}", m.hypotheses().size(), m.cloud_seq()),
                    full, details);
}

std::string summarize(const VerifiedObject& m, bool full)
{
    return withFull(summarize(m.header()) + fmt::format(" object {} (hypothesis {}) {} after {} pushes, {} points",
                                                        m.object_id(), m.hypothesis_id(),
                                                        m.verified() ? "verified" : "not verified", m.pushes(),
                                                        m.point_indices().size()),
                    full, fmt::format("centroid: {}\nmotion: {}\nconfidence: {:.3f}", vec(m.centroid()), pose(m.motion()),
                                      m.confidence()));
}

std::string summarize(const SegmentGraph& m, bool full)
{
    std::string details = "segments:";
    for (const auto& s : m.segments()) {
        details += fmt::format("\n  - label: {}\n    points: {}\n    supervoxels: {}\n    centroid: {}\n    bbox: {} .. {}",
                               s.label(), s.points(), s.supervoxels(), vec(s.centroid()), vec(s.bbox_min()),
                               vec(s.bbox_max()));
    }
    details += "\nedges:";
    for (size_t i = 0; i < m.edge_a().size() && i < m.edge_b().size(); ++i)
        details += fmt::format(" {}-{}", m.edge_a()[i], m.edge_b()[i]);
    std::string line = summarize(m.header()) + fmt::format(" {} segments, {} edges of cloud #{}, {} ground points",
                                                           m.segments().size(), m.edge_a().size(), m.cloud_seq(),
                                                           m.ground_points());
    if (!m.warning().empty()) line += " warning: " + m.warning();
    return withFull(line, full, details);
}

std::string summarize(const PushCommand& m, bool full)
{
    return withFull(summarize(m.header()) + fmt::format(" push target {} at {} dir {} {:.3f} m at {:.3f} m/s",
                                                        m.target_id(), vec(m.contact_point()), vec(m.direction()),
                                                        m.distance(), m.speed()),
                    full, "");
}

std::string summarize(const PushResult& m, bool full)
{
    return withFull(summarize(m.header()) + fmt::format(" push #{} {} moved {:.3f} m {}", m.command_seq(),
                                                        m.success() ? "succeeded" : "failed", m.distance_moved(),
                                                        m.message()),
                    full, "");
}

std::string summarize(const HandPose& m, bool full)
{
    return withFull(summarize(m.header()) + " hand " + pose(m.palm()) + fmt::format(", {} fingertips", m.fingertips().size()),
                    full, "fingertips: " + list(m.fingertips(), vec));
}

std::string summarize(const GraspCommand& m, bool full)
{
    return withFull(summarize(m.header()) + " grasp from " + pose(m.pregrasp()) + " to " + pose(m.grasp()) +
                        fmt::format(" at {:.3f} m/s", m.speed()),
                    full, "");
}

std::string summarize(const Image& m, bool full)
{
    return withFull(summarize(m.header()) + fmt::format(" image {}x{} {} ({} bytes)", m.width(), m.height(),
                                                        m.encoding(), m.data().size()),
                    full, fmt::format("step: {}", m.step()));
}

std::string summarize(const SecMatrix& m, bool full)
{
    std::string details;
    for (uint32_t r = 0; r < m.rows(); ++r) {
        details += fmt::format("{:>4},{:<4} ", r < m.segment_a().size() ? m.segment_a()[r] : 0,
                               r < m.segment_b().size() ? m.segment_b()[r] : 0);
        for (uint32_t c = 0; c < m.cols(); ++c) {
            size_t i = size_t(r) * m.cols() + c;
            details += i < m.relations().size() ? char(m.relations()[i]) : '?';
            details += ' ';
        }
        details += '\n';
    }
    return withFull(summarize(m.header()) + fmt::format(" SEC {}x{}{}", m.rows(), m.cols(), m.denoised() ? " de-noised" : ""),
                    full, details);
}

std::string summarize(const ComponentStatus& m, bool full)
{
    std::string details = "ports:";
    for (const auto& p : m.ports()) {
        details += fmt::format("\n  - {} {} {} count={} rate={:.1f}Hz drops={} matched={}", p.is_input() ? "in " : "out",
                               p.name(), p.topic(), p.count(), p.rate_hz(), p.drops(), p.matched());
    }
    return withFull(summarize(m.header()) + fmt::format(" {} ({}) in {} pid {}: {}{}", m.component_name(),
                                                        m.component_type(), m.process(), m.pid(), m.state(),
                                                        m.last_error().empty() ? "" : " - " + m.last_error()),
                    full, details);
}

std::string summarize(const LogRecord& m, bool full)
{
    return withFull(summarize(m.header()) + fmt::format(" [{}] {}: {}", m.level(), m.component_name(), m.message()), full, "");
}

std::string summarize(const ControlReply& m, bool full)
{
    return withFull(summarize(m.header()) + fmt::format(" reply to {}#{} from {}: {} {}", m.request_source(),
                                                        m.request_seq(), m.target(), m.ok() ? "ok" : "error",
                                                        m.message()),
                    full, "");
}

std::string summarize(const Control& m, bool full)
{
    return withFull(summarize(m.header()) + fmt::format(" control {} -> {} {}", m.command(), m.target(),
                                                        list(m.args(), [](const KeyValue& kv) {
                                                            return kv.key() + "=" + kv.value();
                                                        })),
                    full, "");
}

std::string summarize(const CollisionEvent& m, bool full)
{
    return withFull(summarize(m.header()) +
                        fmt::format(" {} region {}x{}+{}+{}, {} clusters", m.collision() ? "COLLISION" : "no collision",
                                    m.region_width(), m.region_height(), m.region_x(), m.region_y(), m.clusters()) +
                        (m.cluster() >= 0 ? fmt::format(", cluster {}: {}/{} px in region, fingertip {}", m.cluster(),
                                                        m.region_pixels(), m.cluster_pixels(), m.fingertip())
                                          : std::string()) +
                        fmt::format(" ({:.1f} ms)", m.step_ms()),
                    full, "contact_point: " + vec(m.contact_point()));
}

std::string summarize(const GraspCorrection& m, bool full)
{
    return withFull(summarize(m.header()) + fmt::format(" correction {} of grasp #{} by {} (finger {}): t {} r {}",
                                                        m.attempt(), m.command_seq(), m.strategy(), m.fingertip(),
                                                        vec(m.translation()), vec(m.rotation())),
                    full, "grasp: " + pose(m.grasp()));
}

std::string summarize(const GraspOutcome& m, bool full)
{
    return withFull(summarize(m.header()) + fmt::format(" grasp #{} {}: {} collisions, {} corrections{}", m.command_seq(),
                                                        m.success() ? "succeeded" : (m.reached() ? "failed (end pose reached)" : "failed"), m.collisions(),
                                                        m.corrections(), m.message().empty() ? "" : " - " + m.message()),
                    full, "");
}

std::string summarize(const ObjectMotionCommand& m, bool full)
{
    return withFull(summarize(m.header()) + fmt::format(" move object {} by {} in {:.2f} s", m.object_id(),
                                                        vec(m.displacement()), m.duration()),
                    full, "");
}

std::string summarize(const ObjectPose& m, bool full)
{
    const std::string estimated =
        m.seconds() > 0 ? fmt::format(", {:.1f} % inliers in {:.0f} ms", 100 * m.inlier_fraction(), 1000 * m.seconds()) : "";
    return withFull(summarize(m.header()) + fmt::format(" object {} centre {} extent {}{}", m.object_id(), vec(m.centre()),
                                                        vec(m.extent()), estimated),
                    full, "");
}

std::string summarize(const EdgeCloud& m, bool full)
{
    return withFull(summarize(m.header()) + fmt::format(" cloud {}: {} edge points of {} ({}{}) in {:.0f} ms", m.cloud_seq(),
                                                        m.confidences().size(), m.sampled_points(), m.confidence(),
                                                        m.suppressed() ? ", thinned" : "", 1000 * m.seconds()),
                    full, "");
}

std::string summarize(const SceneGraph& m, bool full)
{
    std::string details;
    for (size_t i = 0; i < m.touch_a().size() && i < m.touch_b().size(); ++i)
        details += fmt::format("{}{}-{}", details.empty() ? "touching " : ", ", m.touch_a()[i], m.touch_b()[i]);
    return withFull(summarize(m.header()) + fmt::format(" recording {} frame {}: {} segments, {} touching{}",
                                                        m.recording(), m.frame(), m.segments().size(),
                                                        m.touch_a().size(), m.last() ? " (last)" : ""),
                    full, details);
}

std::string summarize(const SecLabel& m, bool full)
{
    return withFull(summarize(m.header()) +
                        fmt::format(" recording {}: {} (similarity {:.1f}){}", m.recording(),
                                    m.unknown() ? std::string("unknown") : "label " + std::to_string(m.label()),
                                    m.similarity(),
                                    m.models() ? fmt::format(", tau {:.1f}, {} models{}", m.tau(), m.models(),
                                                             m.new_model() ? ", new" : "")
                                               : std::string()),
                    full, "");
}

std::string summarize(const CameraView& m, bool full)
{
    return withFull(summarize(m.header()) + fmt::format(" camera {} shot {}: cloud {}, colours {}", m.camera(), m.shot(),
                                                        cloud(m.width(), m.height(), m.xyz()), m.calibration()),
                    full, "camera_pose: " + pose(m.camera_pose()) +
                              (m.calibration_residual() >= 0 ? fmt::format("\ncalibration_residual: {:.1f}", m.calibration_residual()) : ""));
}

std::string summarize(const ObjectRecognition& m, bool full)
{
    std::string views;
    for (size_t i = 0; i < m.view_states().size(); ++i)
        views += (i ? ", " : "") + m.view_states()[i];
    std::string ranked;
    for (size_t i = 0; i < m.ranked_ids().size() && i < m.ranked_votes().size() && i < 4; ++i)
        ranked += fmt::format("{}{} {:.2f}", i ? ", " : "", m.ranked_ids()[i], m.ranked_votes()[i]);
    std::string line = summarize(m.header()) + fmt::format(" shot {}: {}", m.shot(), m.state());
    if (m.object_id() >= 0) line += fmt::format(" {} '{}' ({:.2f})", m.object_id(), m.object_name(), m.confidence());
    line += fmt::format(", views [{}], {} textlets, {:.0f} ms", views, m.textlets(), 1000 * m.recognition_seconds());
    if (m.posed()) line += fmt::format("; pose {} ({:.0f} % fitting, {:.0f} ms)", vec(m.object_pose().position()), 100 * m.pose_inliers(), 1000 * m.pose_seconds());
    if (!m.message().empty()) line += " - " + m.message();
    if (m.truth_id() >= 0)
        line += m.correct() ? (m.pose_error() >= 0 ? fmt::format(" [right; pose {:.1f} mm off]", 1000 * m.pose_error()) : std::string(" [right]"))
                            : fmt::format(" [wrong: truth {}]", m.truth_id());
    std::string details = "top-4: [" + ranked + "]";
    for (size_t i = 0; i < m.view_messages().size(); ++i)
        if (!m.view_messages()[i].empty()) details += fmt::format("\nview {}: {}", i, m.view_messages()[i]);
    if (m.posed()) details += "\npose: " + pose(m.object_pose());
    return withFull(line, full, details);
}

}  // namespace smx::msg
