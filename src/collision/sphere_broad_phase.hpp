#pragma once
/// @file
/// Internal to src/collision: the sphere model's broad phase of CollisionChecker, for
/// kSphereLanes configurations at once. Each lane holds one configuration; forward kinematics of
/// the moving links and the tests of their shapes' covering spheres (collision/sphere_model.hpp)
/// against the static robot shapes, the other moving shapes and the obstacles run as loops over
/// the lanes, in single precision, which the compiler turns into vector instructions (AVX2 where
/// the CPU has it, chosen at run time). A lane found clear is final; a lane whose spheres touch
/// something is left to the exact test.

#include <Eigen/Geometry>
#include <cstdint>
#include <utility>
#include <vector>

#include "rearrange/collision/prepared_shape.hpp"
#include "rearrange/collision/sphere_model.hpp"
#include "rearrange/robot/planning_group.hpp"

namespace rearrange::collision {

/// A solid the spheres are tested against, in the world frame: a box, a cylinder or a capsule
/// (a sphere is a capsule of no length; a mesh is replaced by its outer box).
struct SpherePrimitive {
  enum class Kind { Box, Cylinder, Capsule } kind = Kind::Box;
  float toLocal[9] = {};    ///< world-to-local rotation, row-major (box, cylinder)
  float origin[3] = {};     ///< centre (box, cylinder) or the segment's start (capsule)
  float half[3] = {};       ///< box: half extents; cylinder: radius, half length; capsule: segment
  float grow = 0.0f;        ///< capsule: its radius, added to the sphere's
  float invLength2 = 0.0f;  ///< capsule: 1 / squared segment length (0 for a sphere)

  /// `shape` placed at X_WS, bounded as conservatively as its kind needs.
  SpherePrimitive(const PreparedShape& shape, const Eigen::Isometry3d& X_WS);
};

/// @brief The batched sphere broad phase of one planning group's shapes (see the file comment).
class SphereBroadPhase {
 public:
  /// A moving robot shape: its link's slot in PlanningGroup::movingLinks(), its pose in that
  /// link's frame and its covering spheres (in its own frame).
  struct MovingShape {
    int slot = -1;
    Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();
    std::vector<Sphere> spheres;
  };

  SphereBroadPhase() = default;
  /// @param moving the moving shapes, numbered as the checker numbers its shapes (the first ones).
  /// @param fixed the static robot shapes at their world poses, numbered after the moving ones.
  /// @param obstacles the static obstacles at their world poses.
  SphereBroadPhase(const robot::PlanningGroup& group, const std::vector<MovingShape>& moving,
                   const std::vector<std::pair<PreparedShape, Eigen::Isometry3d>>& fixed,
                   const std::vector<std::pair<PreparedShape, Eigen::Isometry3d>>& obstacles);

  /// For the `count` configurations qs[0..count) (dof values each), sets mayCollide[i] to 0 when
  /// at qs[i] the spheres of no pair of `pairs` listed in `pairIds` (pairs of shape indices, the
  /// first moving) meet, and those of no shape of `obstacleShapes` meet an obstacle; else 1.
  void mayCollide(const double* const* qs, std::size_t count,
                  const std::vector<std::pair<int, int>>& pairs, const std::vector<int>& pairIds,
                  const std::vector<int>& obstacleShapes, char* mayCollide) const;

  /// One joint of the moving subtree in lane form: X_child = X_parent * A * motion(value), value
  /// = multiplier * q[groupIndex] + offset (joints that do not follow q are folded into A).
  struct Step {
    int parentSlot = -1;  ///< -1: the parent is static and A holds its pose too
    float A[12] = {};     ///< rotation row-major, then translation
    int kind = 0;         ///< 0 fixed, 1 revolute, 2 prismatic
    float axis[3] = {};
    int groupIndex = -1;
    float multiplier = 1.0f, offset = 0.0f;
  };
  /// A ball in its link's frame bounding a range of balls of the next level down: a shape's bound
  /// holds its clusters, a cluster up to kClusterSize of its covering spheres. Tests go down a
  /// level only where a ball meets something.
  struct Bound {
    int first = 0, count = 0;
    float center[3] = {};
    float radius = 0.0f;
  };
  static constexpr int kClusterSize = 8;
  /// The whole model, as the lane kernel reads it.
  struct Model {
    int dof = 0;
    std::vector<Step> steps;
    std::vector<int> shapeSlot;   ///< per moving shape, its link's slot
    std::vector<Bound> shapes;    ///< per moving shape: over `clusters`
    std::vector<Bound> clusters;  ///< over the spheres
    std::vector<float> centers;   ///< x, y, z per covering sphere, in its link's frame
    std::vector<float> radii;     ///< grown by the single-precision allowance
    std::vector<SpherePrimitive> fixed, obstacles;
  };

 private:
  Model model_;
};

}  // namespace rearrange::collision
