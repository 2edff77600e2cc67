#pragma once
// Number formatting for the messages of the world layer's errors (internal to src/world).

#include <Eigen/Core>
#include <sstream>
#include <string>

namespace rearrange::world {

/// `v` with up to 6 significant digits, e.g. "0.8", "1e+400".
inline std::string formatNumber(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

/// "(x, y, z)".
inline std::string formatPosition(const Eigen::Vector3d& p) {
  return "(" + formatNumber(p.x()) + ", " + formatNumber(p.y()) + ", " + formatNumber(p.z()) + ")";
}

}  // namespace rearrange::world
