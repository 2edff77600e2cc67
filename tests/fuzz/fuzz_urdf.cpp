// Fuzzes the URDF loader (RobotModel::parseUrdf, the body of RobotModel::loadUrdf), then forward
// kinematics and the chain to every link of what it accepts. Every input must either load or
// raise rearrange::Error; any other exception, crash, leak or undefined behaviour is a bug.
// Relative mesh paths resolve against data/robots/, package:// ones against data/.

#include <cstddef>
#include <cstdint>
#include <string>

#include "rearrange/core/error.hpp"
#include "rearrange/robot/robot_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const rearrange::robot::RobotModel model = rearrange::robot::RobotModel::parseUrdf(
        text, "fuzz_input.urdf", REARRANGE_DATA_DIR "/robots", {REARRANGE_DATA_DIR});
    model.forwardKinematics(model.configuration());
    for (int link = 0; link < static_cast<int>(model.links().size()); ++link) model.chain(0, link);
  } catch (const rearrange::Error&) {
  }
  return 0;
}
