// What the TabletopSimulator's parts (table_top.h, head_camera.h, hand_and_grasp.h,
// scene_graph_publisher.h) use of their component: its ports, timers, log and metrics. The component
// derives from PartHost; each part holds a reference to it and to the one World the parts share.
#pragma once

#include <smx/component.h>

#include <Eigen/Core>

#include <chrono>
#include <stdexcept>
#include <string>
#include <vector>

namespace smx::simulator {

class PartHost : public Component
{
  public:
    using Component::every;
    using Component::input;
    using Component::log;
    using Component::output;
    using Component::setMetric;
};

// Milliseconds of wall-clock time since `t0`.
inline double msSince(std::chrono::steady_clock::time_point t0)
{
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// A property of 3 numbers [x, y, z] as a point (std::invalid_argument naming the property otherwise).
inline Eigen::Vector3d point(const std::vector<double>& v, const std::string& name)
{
    if (v.size() != 3) throw std::invalid_argument("property " + name + ": expected 3 numbers [x, y, z]");
    return {v[0], v[1], v[2]};
}

} // namespace smx::simulator
