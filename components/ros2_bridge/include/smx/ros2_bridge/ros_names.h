// ROS 2 names and stamps on DDS (plain data).
#pragma once

#include <cstdint>
#include <string>

namespace smx::ros2_bridge {

// The DDS topic of a ROS 2 topic: "rt" + the fully qualified name (/camera/points -> rt/camera/points).
// Throws std::invalid_argument saying what is wrong with a name that is not a fully qualified ROS 2
// topic name (starts with '/', then tokens of letters, digits and '_' separated by single '/', a token
// not starting with a digit, no '/' at the end).
std::string ddsTopic(const std::string& rosTopic);

// builtin_interfaces/Time from and to ns since the Unix epoch.
struct RosTime
{
    int32_t sec = 0;
    uint32_t nanosec = 0;
};
RosTime toRosTime(int64_t stampNs);
int64_t fromRosTime(const RosTime& t);

}  // namespace smx::ros2_bridge
