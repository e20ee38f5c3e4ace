#include <smx/msg/validate.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fmt/format.h>

namespace smx::msg {
namespace {

// The rules, each a function returning the first problem it finds (or none). `field` is the path
// of what is checked, as the message codec writes it (hypotheses[2].centroid).
using F = const std::string&;

// The kind leaves out indices ("non-finite hypotheses[].centroid"): one kind per rule and field.
Problem fail(const std::string& kind, std::string detail)
{
    std::string k;
    for (size_t i = 0; i < kind.size(); ++i) {
        k += kind[i];
        if (kind[i] == '[')
            while (i + 1 < kind.size() && kind[i + 1] != ']') ++i;
    }
    return Problem{k, std::move(detail)};
}

Problem count(F field, uint64_t n, uint64_t limit)
{
    if (n <= limit) return {};
    return fail(field + " count", fmt::format("{} holds {} entries, over the limit {}", field, n, limit));
}

Problem size(F field, uint64_t n, uint64_t expected, F why)
{
    if (n == expected) return {};
    return fail(field + " size", fmt::format("{} holds {} entries, {} = {}", field, n, why, expected));
}

Problem finite(F field, double v)
{
    if (std::isfinite(v)) return {};
    return fail("non-finite " + field, fmt::format("{} = {}", field, v));
}

Problem finite(F field, const Vector3& v)
{
    for (double c : {v.x(), v.y(), v.z()}) {
        if (!std::isfinite(c)) return fail("non-finite " + field, fmt::format("{} = ({}, {}, {})", field, v.x(), v.y(), v.z()));
    }
    return {};
}

Problem finite(F field, const Pose& p)
{
    const Quaternion& q = p.orientation();
    for (double c : {q.x(), q.y(), q.z(), q.w()}) {
        if (!std::isfinite(c)) {
            return fail("non-finite " + field, fmt::format("{}.orientation = ({}, {}, {}, {})", field, q.x(), q.y(), q.z(), q.w()));
        }
    }
    return finite(field + ".position", p.position());
}

Problem finiteAll(F field, const std::vector<float>& v)
{
    for (size_t i = 0; i < v.size(); ++i) {
        if (!std::isfinite(v[i])) return fail("non-finite " + field, fmt::format("{}[{}] = {}", field, i, v[i]));
    }
    return {};
}

Problem fraction(F field, double v)
{
    if (std::isfinite(v) && v >= 0 && v <= 1) return {};
    return fail(field + " range", fmt::format("{} = {}, outside 0..1", field, v));
}

// xyz and rgb of w × h points; NaN marks an invalid point (the pixel of an organized cloud with no
// depth), infinity is never a coordinate.
// The index of the first infinite value, else n. Blocks are tested without branches (the compiler
// vectorizes the test: 0.1 ms, not 0.5 ms, for a VGA cloud), only a block with one is searched.
size_t firstInfinite(const float* v, size_t n)
{
    constexpr size_t kBlock = 4096;
    for (size_t b = 0; b < n; b += kBlock) {
        const size_t e = std::min(n, b + kBlock);
        uint32_t any = 0;
        for (size_t i = b; i < e; ++i) {
            uint32_t bits;
            std::memcpy(&bits, v + i, sizeof bits);
            any |= static_cast<uint32_t>((bits & 0x7fffffffu) == 0x7f800000u);
        }
        if (any) {
            for (size_t i = b; i < e; ++i)
                if (std::isinf(v[i])) return i;
        }
    }
    return n;
}

Problem points(uint32_t w, uint32_t h, const float* xyz, size_t xyzCount, size_t rgbCount)
{
    const uint64_t n = uint64_t(w) * h;
    if (n > Limits::points) {
        return fail("points count", fmt::format("width × height = {} × {} = {} points, over the limit {}", w, h, n,
                                                Limits::points));
    }
    const std::string why = fmt::format("3 × width × height = 3 × {} × {}", w, h);
    if (Problem p = size("xyz", xyzCount, 3 * n, why); !p.ok()) return p;
    if (Problem p = size("rgb", rgbCount, 3 * n, why); !p.ok()) return p;
    if (const size_t i = firstInfinite(xyz, xyzCount); i < xyzCount) {
        return fail("infinite xyz", fmt::format("point {} has {} = {} (NaN marks an invalid point; infinity is not allowed)",
                                                i / 3, "xyz"[i % 3], xyz[i]));
    }
    return {};
}

template <class... P>
Problem first(P&&... problems)
{
    Problem out;
    ((out.ok() && !problems.ok() ? (out = problems, 0) : 0), ...);
    return out;
}

}  // namespace

uint32_t bytesPerPixel(const std::string& encoding)
{
    if (encoding == "rgb8" || encoding == "bgr8") return 3;
    if (encoding == "mono8") return 1;
    if (encoding == "mono16") return 2;
    if (encoding == "32FC1") return 4;
    return 0;
}

Problem validate(const Header& h)
{
    return first(count("header.source", h.source().size(), Limits::text),
                 count("header.frame_id", h.frame_id().size(), Limits::text));
}

Problem validate(const Payload& m) { return validate(m.header()); }

Problem validateCloud(const Header& header, uint32_t w, uint32_t h, const float* xyz, size_t xyzCount,
                      size_t rgbCount, const size_t* labelsCount)
{
    if (Problem p = first(validate(header), points(w, h, xyz, xyzCount, rgbCount)); !p.ok()) return p;
    if (!labelsCount) return {};
    return size("labels", *labelsCount, uint64_t(w) * h, fmt::format("width × height = {} × {}", w, h));
}

Problem validate(const PointCloud& m)
{
    return validateCloud(m.header(), m.width(), m.height(), m.xyz().data(), m.xyz().size(), m.rgb().size(), nullptr);
}

Problem validate(const LabeledPointCloud& m)
{
    const size_t labels = m.labels().size();
    return validateCloud(m.header(), m.width(), m.height(), m.xyz().data(), m.xyz().size(), m.rgb().size(), &labels);
}

Problem validate(const ObjectHypotheses& m)
{
    if (Problem p = first(validate(m.header()), count("hypotheses", m.hypotheses().size(), Limits::items)); !p.ok()) return p;
    for (size_t i = 0; i < m.hypotheses().size(); ++i) {
        const ObjectHypothesis& h = m.hypotheses()[i];
        const std::string at = fmt::format("hypotheses[{}]", i);
        Problem p = first(count(at + ".segment_labels", h.segment_labels().size(), Limits::items),
                          count(at + ".point_indices", h.point_indices().size(), Limits::points),
                          finite(at + ".centroid", h.centroid()), finite(at + ".extent", h.extent()),
                          fraction(at + ".confidence", h.confidence()));
        if (!p.ok()) return p;
    }
    return {};
}

Problem validate(const VerifiedObject& m)
{
    return first(validate(m.header()), count("point_indices", m.point_indices().size(), Limits::points),
                 finite("centroid", m.centroid()), finite("motion", m.motion()), fraction("confidence", m.confidence()));
}

Problem validate(const SegmentGraph& m)
{
    if (Problem p = first(validate(m.header()), count("segments", m.segments().size(), Limits::items),
                          count("edge_a", m.edge_a().size(), Limits::items),
                          size("edge_b", m.edge_b().size(), m.edge_a().size(), "the size of edge_a"));
        !p.ok())
        return p;
    for (size_t i = 0; i < m.segments().size(); ++i) {
        const Segment& s = m.segments()[i];
        const std::string at = fmt::format("segments[{}]", i);
        Problem p = first(finite(at + ".centroid", s.centroid()), finite(at + ".bbox_min", s.bbox_min()),
                          finite(at + ".bbox_max", s.bbox_max()), count(at + ".points", s.points(), Limits::points));
        if (!p.ok()) return p;
    }
    return {};
}

Problem validate(const PushCommand& m)
{
    return first(validate(m.header()), finite("contact_point", m.contact_point()), finite("direction", m.direction()),
                 finite("distance", m.distance()), finite("speed", m.speed()));
}

Problem validate(const PushResult& m) { return first(validate(m.header()), finite("distance_moved", m.distance_moved())); }

Problem validate(const HandPose& m)
{
    if (Problem p = first(validate(m.header()), finite("palm", m.palm()),
                          count("fingertips", m.fingertips().size(), Limits::fingertips));
        !p.ok())
        return p;
    for (size_t i = 0; i < m.fingertips().size(); ++i) {
        if (Problem p = finite(fmt::format("fingertips[{}]", i), m.fingertips()[i]); !p.ok()) return p;
    }
    return {};
}

Problem validate(const GraspCommand& m)
{
    return first(validate(m.header()), finite("pregrasp", m.pregrasp()), finite("grasp", m.grasp()),
                 finite("speed", m.speed()));
}

Problem validate(const Image& m)
{
    if (Problem p = validate(m.header()); !p.ok()) return p;
    const uint32_t bpp = bytesPerPixel(m.encoding());
    if (bpp == 0) {
        return fail("encoding", fmt::format("encoding '{}' is not one of rgb8, bgr8, mono8, mono16, 32FC1",
                                            m.encoding().substr(0, 64)));
    }
    if (m.width() > Limits::imageSide || m.height() > Limits::imageSide) {
        return fail("image side", fmt::format("{} × {} px, over the limit {} px a side", m.width(), m.height(),
                                              Limits::imageSide));
    }
    const uint64_t row = uint64_t(m.width()) * bpp;
    if (m.height() > 0 && m.step() < row) {
        return fail("step", fmt::format("step is {} bytes, less than width × {} bytes = {} ({})", m.step(), bpp, row,
                                        m.encoding()));
    }
    const uint64_t bytes = uint64_t(m.step()) * m.height();
    if (bytes > Limits::imageBytes) {
        return fail("data count", fmt::format("step × height = {} bytes, over the limit {}", bytes, Limits::imageBytes));
    }
    return size("data", m.data().size(), bytes, fmt::format("step × height = {} × {}", m.step(), m.height()));
}

Problem validate(const SecMatrix& m)
{
    if (Problem p = first(validate(m.header()), count("rows", m.rows(), Limits::items), count("cols", m.cols(), Limits::items),
                          size("segment_a", m.segment_a().size(), m.rows(), "rows"),
                          size("segment_b", m.segment_b().size(), m.rows(), "rows"),
                          size("key_frames", m.key_frames().size(), m.cols(), "cols"),
                          size("relations", m.relations().size(), uint64_t(m.rows()) * m.cols(),
                               fmt::format("rows × cols = {} × {}", m.rows(), m.cols())));
        !p.ok())
        return p;
    for (size_t i = 0; i < m.relations().size(); ++i) {
        const uint8_t r = m.relations()[i];
        if (r != 'A' && r != 'N' && r != 'T') {
            return fail("relations value", fmt::format("relations[{}] (row {}, column {}) is {}, not 'A', 'N' or 'T'", i,
                                                       i / m.cols(), i % m.cols(), int(r)));
        }
    }
    return {};
}

Problem validate(const ComponentStatus& m) { return validate(m.header()); }

Problem validate(const LogRecord& m) { return validate(m.header()); }
Problem validate(const Control& m) { return validate(m.header()); }
Problem validate(const ControlReply& m) { return validate(m.header()); }

Problem validate(const CollisionEvent& m)
{
    return first(validate(m.header()), finite("contact_point", m.contact_point()), finite("step_ms", m.step_ms()));
}

Problem validate(const GraspCorrection& m)
{
    return first(validate(m.header()), finite("translation", m.translation()), finite("rotation", m.rotation()),
                 finite("grasp", m.grasp()));
}

Problem validate(const GraspOutcome& m) { return validate(m.header()); }

Problem validate(const ObjectMotionCommand& m)
{
    return first(validate(m.header()), finite("displacement", m.displacement()), finite("duration", m.duration()));
}

Problem validate(const ObjectPose& m)
{
    return first(validate(m.header()), finite("placement", m.placement()), finite("centre", m.centre()),
                 finite("extent", m.extent()));
}

Problem validate(const SceneGraph& m)
{
    return first(validate(m.header()), count("segments", m.segments().size(), Limits::items),
                 count("touch_a", m.touch_a().size(), Limits::items),
                 size("touch_b", m.touch_b().size(), m.touch_a().size(), "the size of touch_a"));
}

Problem validate(const SecLabel& m)
{
    return first(validate(m.header()), finite("similarity", m.similarity()), finite("tau", m.tau()));
}

Problem validate(const EdgeCloud& m)
{
    const uint64_t n = m.confidences().size();
    const std::string why = fmt::format("3 × the size of confidences = 3 × {}", n);
    return first(validate(m.header()), count("confidences", n, Limits::points), size("xyz", m.xyz().size(), 3 * n, why),
                 size("directions", m.directions().size(), 3 * n, why), finiteAll("xyz", m.xyz()),
                 finiteAll("directions", m.directions()), finiteAll("confidences", m.confidences()));
}

Problem validate(const CameraView& m)
{
    return first(validate(m.header()), finite("camera_pose", m.camera_pose()),
                 points(m.width(), m.height(), m.xyz().data(), m.xyz().size(), m.rgb().size()));
}

Problem validate(const ObjectRecognition& m)
{
    return first(validate(m.header()), count("ranked_ids", m.ranked_ids().size(), Limits::items),
                 size("ranked_votes", m.ranked_votes().size(), m.ranked_ids().size(), "the size of ranked_ids"),
                 finite("confidence", m.confidence()), finite("object_pose", m.object_pose()));
}

}  // namespace smx::msg
