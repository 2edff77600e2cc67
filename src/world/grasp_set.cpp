#include "rearrange/world/grasp_set.hpp"

#include <cmath>
#include <string>

#include "rearrange/core/error.hpp"

namespace rearrange::world {

namespace {

/// The pose with rotation columns (x, y = z × x, z) and origin p.
Eigen::Isometry3d frameFromZx(const Eigen::Vector3d& z, const Eigen::Vector3d& x,
                              const Eigen::Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = x;
  X.linear().col(1) = z.cross(x);
  X.linear().col(2) = z;
  X.translation() = p;
  return X;
}

}  // namespace

Eigen::Isometry3d GraspSet::sideGrasp(double theta, double height) {
  return frameFromZx(-Eigen::Vector3d(std::cos(theta), std::sin(theta), 0.0),
                     Eigen::Vector3d::UnitZ(), Eigen::Vector3d(0.0, 0.0, height));
}

Eigen::Isometry3d GraspSet::topGrasp(double phi, double tcpHeight) {
  return frameFromZx(-Eigen::Vector3d::UnitZ(), Eigen::Vector3d(std::cos(phi), std::sin(phi), 0.0),
                     Eigen::Vector3d(0.0, 0.0, tcpHeight));
}

GraspSet::GraspSet(const ObjectType& type) : preGraspDistance_(type.grasps.preGraspDistance) {
  const GraspParams& p = type.grasps;
  const auto bad = [&](const std::string& why) {
    throw Error(ErrorKind::InvalidArgument, "grasps", "object type '" + type.name + "': " + why);
  };
  if (p.sideCount < 0 || p.topCount < 0 || p.sideCount + p.topCount == 0)
    bad("needs a positive number of side or top grasps");
  if (!(preGraspDistance_ > 0.0) || !std::isfinite(preGraspDistance_))
    bad("the pre-grasp distance must be positive");
  if (p.sideCount > 0 && !(p.sideHeight > 0.0 && p.sideHeight <= type.height))
    bad("the side-grasp height must be in (0, height]");
  if (p.topCount > 0 && !(p.topDepth > 0.0 && p.topDepth <= type.height))
    bad("the top-grasp depth must be in (0, height]");

  const Eigen::Isometry3d retreat(Eigen::Translation3d(0.0, 0.0, -preGraspDistance_));
  const auto add = [&](GraspKind kind, double angle, const Eigen::Isometry3d& X_OG) {
    grasps_.push_back(Grasp{kind, angle, X_OG, X_OG * retreat});
  };
  for (int i = 0; i < p.sideCount; ++i) {
    const double theta = p.sideYawMin + i * (p.sideYawMax - p.sideYawMin) / p.sideCount;
    add(GraspKind::Side, theta, sideGrasp(theta, p.sideHeight));
  }
  for (int i = 0; i < p.topCount; ++i) {
    const double phi = i * EIGEN_PI / p.topCount;
    add(GraspKind::Top, phi, topGrasp(phi, type.height - p.topDepth));
  }
  for (std::size_t i = 0; i < grasps_.size(); ++i) {
    // Side grasps come first, then top ones: a class starts at its kind's first grasp.
    const auto first = grasps_[i].kind == GraspKind::Side ? 0 : p.sideCount;
    classes_.push_back(type.axisymmetric ? static_cast<GraspId>(first) : static_cast<GraspId>(i));
  }
}

GraspId GraspSet::graspClass(GraspId id) const {
  grasp(id);  // range check
  return classes_[static_cast<std::size_t>(id)];
}

const Grasp& GraspSet::grasp(GraspId id) const {
  if (id < 0 || static_cast<std::size_t>(id) >= grasps_.size())
    throw Error(ErrorKind::InvalidArgument, "grasp",
                "grasp id " + std::to_string(id) + " is out of range (the set has " +
                    std::to_string(grasps_.size()) + " grasps)");
  return grasps_[static_cast<std::size_t>(id)];
}

std::vector<GraspId> GraspSet::allowedOn(const SupportRegion& region) const {
  std::vector<GraspId> ids;
  for (std::size_t i = 0; i < grasps_.size(); ++i)
    if (grasps_[i].kind == GraspKind::Side || region.topGraspsAllowed)
      ids.push_back(static_cast<GraspId>(i));
  return ids;
}

}  // namespace rearrange::world
