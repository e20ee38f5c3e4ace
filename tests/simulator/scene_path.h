// The repository's scene files by name, for the simulator's tests.
#pragma once

#include <string>

namespace smx::test {

// "step" -> config/scenes/step.yaml
inline std::string scenePath(const std::string& name) { return std::string(SMX_SCENES_DIR) + "/" + name + ".yaml"; }

// "grasp_can" -> config/scenes/grasping/can.yaml (outside the default glob of the push evaluation).
inline std::string graspScenePath(const std::string& name)
{
    return std::string(SMX_SCENES_DIR) + "/grasping/" + name.substr(std::string("grasp_").size()) + ".yaml";
}

}  // namespace smx::test
