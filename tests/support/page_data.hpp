#pragma once
// Reading the viewer page's data document in the viewer tests.

#include <Eigen/Geometry>
#include <cstddef>
#include <nlohmann/json.hpp>

namespace rearrange::testing {

/// The pose stored flat at flat[offset ..]: x, y, z, then the quaternion qx, qy, qz, qw.
inline Eigen::Isometry3d poseAt(const nlohmann::json& flat, std::size_t offset = 0) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(flat[offset], flat[offset + 1], flat[offset + 2]);
  X.linear() = Eigen::Quaterniond(flat[offset + 6].get<double>(), flat[offset + 3].get<double>(),
                                  flat[offset + 4].get<double>(), flat[offset + 5].get<double>())
                   .toRotationMatrix();
  return X;
}

}  // namespace rearrange::testing
