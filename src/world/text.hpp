#pragma once
// Number formatting for the messages of the world layer's errors (internal to src/world).

#include <Eigen/Core>
#include <string>

#include "rearrange/core/decimal.hpp"

namespace rearrange::world {

/// "(x, y, z)", each by decimalText().
inline std::string formatPosition(const Eigen::Vector3d& p) {
  return "(" + decimalText(p.x()) + ", " + decimalText(p.y()) + ", " + decimalText(p.z()) + ")";
}

}  // namespace rearrange::world
