// Readable one-line summaries (and, with full = true, YAML-like dumps) of every smx message.
#pragma once

#include <string>

#include <smx/msg/types.h>

namespace smx::msg {

std::string summarize(const Header& h);
std::string summarize(const Payload& m, bool full);
std::string summarize(const PointCloud& m, bool full);
std::string summarize(const LabeledPointCloud& m, bool full);
std::string summarize(const ObjectHypotheses& m, bool full);
std::string summarize(const VerifiedObject& m, bool full);
std::string summarize(const SegmentGraph& m, bool full);
std::string summarize(const PushCommand& m, bool full);
std::string summarize(const PushResult& m, bool full);
std::string summarize(const HandPose& m, bool full);
std::string summarize(const GraspCommand& m, bool full);
std::string summarize(const Image& m, bool full);
std::string summarize(const SecMatrix& m, bool full);
std::string summarize(const ComponentStatus& m, bool full);
std::string summarize(const LogRecord& m, bool full);
std::string summarize(const Control& m, bool full);
std::string summarize(const ControlReply& m, bool full);
std::string summarize(const CollisionEvent& m, bool full);
std::string summarize(const GraspCorrection& m, bool full);
std::string summarize(const GraspOutcome& m, bool full);
std::string summarize(const ObjectMotionCommand& m, bool full);
std::string summarize(const ObjectPose& m, bool full);
std::string summarize(const SceneGraph& m, bool full);
std::string summarize(const SecLabel& m, bool full);
std::string summarize(const EdgeCloud& m, bool full);
std::string summarize(const CameraView& m, bool full);
std::string summarize(const ObjectRecognition& m, bool full);

}  // namespace smx::msg
