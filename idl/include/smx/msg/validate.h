// What every incoming sample must satisfy before a component sees it: sizes that agree with each other
// (a cloud's xyz against width × height, a SEC's relations against rows × cols), counts within
// limits, and finite numbers where the type does not allow NaN or infinity. An input port drops a
// sample that breaks a rule, counts it by the rule's kind and logs the first of each kind.
#pragma once

#include <cstdint>

#include <smx/msg/types.h>

namespace smx::msg {

// The limits against which counts are checked (far above any real use, below what exhausts memory).
struct Limits
{
    static constexpr uint64_t points = 1ull << 24;      // per cloud: 4096 × 4096
    static constexpr uint64_t imageSide = 1ull << 15;   // px, width or height
    static constexpr uint64_t imageBytes = 1ull << 28;  // step × height
    static constexpr uint64_t items = 1ull << 16;       // hypotheses, segments, edges, SEC rows and columns, ...
    static constexpr uint64_t fingertips = 16;
    static constexpr uint64_t text = 4096;              // characters of a header's source and frame_id
};

Problem validate(const Header& h);
Problem validate(const Payload& m);
Problem validate(const PointCloud& m);
Problem validate(const LabeledPointCloud& m);
// The rules of the two above on a cloud's data wherever it is (a view of the zero-copy path,
// smx/ports.h): w × h points, `xyzCount` and `rgbCount` values; `labelsCount` null for a PointCloud.
Problem validateCloud(const Header& header, uint32_t w, uint32_t h, const float* xyz, size_t xyzCount,
                      size_t rgbCount, const size_t* labelsCount);
Problem validate(const ObjectHypotheses& m);
Problem validate(const VerifiedObject& m);
Problem validate(const SegmentGraph& m);
Problem validate(const PushCommand& m);
Problem validate(const PushResult& m);
Problem validate(const HandPose& m);
Problem validate(const GraspCommand& m);
Problem validate(const Image& m);
Problem validate(const SecMatrix& m);
Problem validate(const ComponentStatus& m);
Problem validate(const LogRecord& m);
Problem validate(const Control& m);
Problem validate(const ControlReply& m);
Problem validate(const CollisionEvent& m);
Problem validate(const GraspCorrection& m);
Problem validate(const GraspOutcome& m);
Problem validate(const ObjectMotionCommand& m);
Problem validate(const ObjectPose& m);
Problem validate(const SceneGraph& m);
Problem validate(const SecLabel& m);
Problem validate(const EdgeCloud& m);
Problem validate(const CameraView& m);
Problem validate(const ObjectRecognition& m);

// Bytes per pixel of an Image encoding ("rgb8", "bgr8", "mono8", "mono16", "32FC1"); 0 when unknown.
uint32_t bytesPerPixel(const std::string& encoding);

}  // namespace smx::msg
