#pragma once
// The SDA10F as its shipped planning file describes it, loaded once per test process: the robot
// of the collision tests.

#include <string>

#include "rearrange/robot/robot_setup.hpp"

namespace rearrange::testing {

inline const robot::RobotSetup& sda10fSetup() {
  static const robot::RobotSetup setup =
      robot::RobotSetup::load(std::string(REARRANGE_DATA_DIR) + "/robots/sda10f.planning.json");
  return setup;
}

}  // namespace rearrange::testing
