#pragma once
/// @file
/// A kinematic tree of links and joints read from a URDF file, with collision shapes in link
/// frames and forward kinematics for a full joint vector. urdfdom is used only in src/robot, so
/// including this header is cheap.
///
/// Frames: W is the frame of the root link (the URDF's root; for the SDA10F, `base_link` on the
/// floor). Each link L has its URDF frame; X_WL is its pose in W. A joint's frame J sits at X_PJ
/// (the URDF `<origin>`) in its parent link P, and the child link's frame is J moved by the joint
/// (rotated about, or translated along, the unit axis given in J). Lengths in metres, angles in
/// radians.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "rearrange/geometry/shape.hpp"

namespace rearrange::robot {

enum class JointType { Revolute, Continuous, Prismatic, Fixed };

/// "revolute", "continuous", "prismatic" or "fixed" (the URDF names).
const char* toString(JointType type);

/// A joint of the URDF: type, parent and child links, axis, limits, mimic.
struct Joint {
  std::string name;
  JointType type = JointType::Fixed;
  int parentLink = -1;                                     ///< index into RobotModel::links()
  int childLink = -1;                                      ///< index into RobotModel::links()
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  ///< joint frame in the parent link
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();         ///< unit axis, in the joint frame
  double lower = 0.0;                                      ///< rad or m; -inf for continuous joints
  double upper = 0.0;                                      ///< rad or m; +inf for continuous joints
  double velocity = 0.0;  ///< velocity limit, rad/s or m/s (0 if the URDF gives none)
  /// Index of this joint's value in the full joint vector; -1 for fixed and mimic joints.
  int variable = -1;
  /// A mimic joint's value is mimicMultiplier * value(mimicJoint) + mimicOffset.
  int mimicJoint = -1;
  double mimicMultiplier = 1.0;
  double mimicOffset = 0.0;

  bool movable() const { return type != JointType::Fixed; }
  /// X_JC: the child link frame C in the joint frame J when the joint has `value`.
  Eigen::Isometry3d motion(double value) const;
};

/// The most links a robot may have: forward kinematics and the collision update walk every link
/// at every check, shapes or not, so 5 000 links without geometry took `scene` of the arm6
/// tabletop 16 s (1.7 s as shipped) and 20 000 ran past 60 s. The SDA10F has 23 links,
/// rearrange_arm6 10; a cell of several arms with their grippers and fixtures a few hundred.
constexpr std::size_t kMaxRobotLinks = 500;
/// The most collision shapes (`<collision>` elements) one link may have: a real robot's link has
/// a handful (the SDA10F's at most 3), and 200 000 boxes on one link ran `robot --check` past
/// 60 s.
constexpr std::size_t kMaxLinkCollisionShapes = 256;
/// The most pairs of collision shapes on different links a robot may have (the sum over pairs of
/// links of the product of their shapes): the self-collision checks test each pair, so their cost
/// grows with it. 256 copies of a link's own mesh on each of four links, 1 024 shapes, are about
/// 400 000 pairs and took `robot --check` 41 s and `scene` past 60 s; the SDA10F has 788 (41
/// shapes), rearrange_arm6 45. At 10 575 `robot --check` of the arm6 tabletop took 1.5 s (0.2 s as
/// shipped) and `scene` 5 s (1.9 s). It bounds the shapes too: with at most 256 on a link, a robot
/// within it has fewer than 300.
constexpr std::size_t kMaxCollisionShapePairs = 10000;
/// The most triangles a robot's collision meshes may hold together, each mesh counted as often
/// as it is used: every collision check of the robot against the scene tests them, and the hand's
/// meet the objects at every grasp. A hand of 238 000 triangles took `scene` of the arm6 tabletop
/// 25 s, one of 99 000 6.7 s and one of 49 000 5.1 s (1.7 s as shipped: rearrange_arm6 has a few
/// hundred triangles, the SDA10F none); the bound of a scene's meshes (geometry::
/// kMaxModelTriangles, 1 000 000) let four such links take `scene` 31 s. It is set above the
/// collision meshes of vendors' robot packages, which are often their visual meshes (tens of
/// thousands of triangles a link): a robot beyond it is slow in every check, and its meshes are
/// better simplified (a convex hull, or a decimation) than loaded.
constexpr std::size_t kMaxRobotTriangles = 300'000;
/// What a primitive (box, sphere, cylinder) weighs in kMaxCollisionPairTriangles: a box's 12
/// triangles.
constexpr std::size_t kPrimitiveCollisionTriangles = 12;
/// The most work the self-collision checks may have, counted as the sum over pairs of collision
/// shapes on different links of the triangles of both shapes (a primitive weighing
/// kPrimitiveCollisionTriangles): a pair of meshes costs with their triangles, which the pair
/// count does not see. On the arm6 tabletop, 36 meshes on each of `wrist_1_link` and `hand`
/// (about 1 900 pairs of meshes) took `scene` 8.4 s at 256 and 432 triangles a mesh (1 120 000)
/// and 24.8 s at 1 024 and 1 452 (3 950 000); 60 on each at 256 and 432 (2 860 000) 13.3 s; 92
/// on each at 5 200 (8.9e7) took `robot --check` 18 s and `scene` past 60 s. rearrange_arm6
/// weighs about 6 000, the SDA10F (primitives) under 20 000. Calibration: docs/hostile-inputs.md
/// ("collision shapes"). A chain of n links of one mesh each weighs (n - 1) times the
/// robot's triangles: the bound lets eleven links reach kMaxRobotTriangles.
constexpr std::size_t kMaxCollisionPairTriangles = 3'000'000;

/// A link of the URDF: name, collision shapes, parent and child joints.
struct Link {
  std::string name;
  int parentJoint = -1;          ///< -1 for the root
  std::vector<int> childJoints;  ///< indices into RobotModel::joints()
  /// Collision shapes, each placed in the link frame (PlacedShape::X_FS is X_LS). A URDF cylinder
  /// with two spheres of its radius centred on its end faces is read as one Capsule.
  std::vector<geometry::PlacedShape> collision;
  /// Added by RobotModel::withFrame(), not in the URDF: a file written for the URDF (an SRDF)
  /// names its parent instead.
  bool addedFrame = false;
};

/// A robot read from URDF. Links are ordered so that every joint's parent link comes before its
/// child link (the root is link 0), and joints in the order of their child links, so forward
/// kinematics is one pass. Immutable once loaded; copying shares the meshes.
class RobotModel {
 public:
  /// Reads the URDF file at `path`. Mesh file names may be absolute, relative to the URDF's
  /// directory, `file://...`, or `package://NAME/REST`: REST in the directory of the package.xml
  /// whose `<name>` is NAME, found below the directories of `packageDirs`, then of the
  /// environment's ROS_PACKAGE_PATH (colon-separated), the first directory first, at most 6
  /// levels below each and through 200 000 entries in all, hidden directories skipped; where no
  /// package.xml names NAME, DIR/NAME/REST, or DIR/REST when DIR itself is named NAME.
  /// Supported joints: revolute, continuous, prismatic, fixed, and mimic joints of those.
  /// @throws Error(Io, path) when the file cannot be read; Error(Parse, path) for malformed XML or
  ///         URDF (the parser's reason is in the message) and for XML nested more than 100 deep
  ///         or of more than 1 000 000 elements (checked before parsing); Error(Robot, path)
  ///         for more links than kMaxRobotLinks, a floating or planar joint, a bad mimic, or more
  ///         collision shapes than
  ///         kMaxLinkCollisionShapes on a link, or more pairs of them across links than
  ///         kMaxCollisionShapePairs, or pairs holding more than kMaxCollisionPairTriangles;
  ///         Error(MissingMesh, path) naming the link and the mesh for a mesh that cannot be found
  ///         or loaded, or meshes beyond kMaxRobotTriangles together; Error(Schema, path)
  ///         for a package URI that leaves its package; Error(InvalidArgument,
  ///         "<link> collision") for a bad shape dimension.
  static RobotModel loadUrdf(const std::string& path,
                             const std::vector<std::string>& packageDirs = {});

  /// As loadUrdf() for URDF text; `source` names it in messages and relative mesh paths are
  /// resolved against `baseDirectory`.
  static RobotModel parseUrdf(const std::string& xml, const std::string& source,
                              const std::string& baseDirectory,
                              const std::vector<std::string>& packageDirs = {});

  const std::string& name() const { return name_; }
  /// The file (or source) the model was read from.
  const std::string& source() const { return source_; }
  /// The package.xml files read to resolve its package:// URIs.
  const std::vector<std::string>& packageFiles() const { return packageFiles_; }
  const std::vector<Link>& links() const { return links_; }
  const std::vector<Joint>& joints() const { return joints_; }
  const Link& link(int index) const { return links_.at(index); }
  const Joint& joint(int index) const { return joints_.at(index); }

  /// Index of the link or joint named `name`, or -1.
  int findLink(const std::string& name) const;
  int findJoint(const std::string& name) const;
  /// Index of the link or joint named `name`.
  /// @throws Error(UnknownName, name) naming the robot's file when there is none.
  int linkIndex(const std::string& name) const;
  int jointIndex(const std::string& name) const;

  /// Size of the full joint vector: one value per movable joint that is not a mimic joint.
  int variableCount() const { return static_cast<int>(variableJoints_.size()); }
  /// The joint index of each entry of the full joint vector.
  const std::vector<int>& variableJoints() const { return variableJoints_; }

  /// The full joint vector with every joint at 0 except those named in `values`. A mimic joint's
  /// value sets its master's (value = multiplier * master + offset), unless the master is named
  /// too: then the two must agree within 1e-9.
  /// @throws Error(UnknownName, joint name) for a name that is not a joint;
  ///         Error(InvalidArgument, joint name) for a fixed joint, a non-finite value, or a mimic
  ///         joint's value its master's does not give.
  Eigen::VectorXd configuration(const std::map<std::string, double>& values = {}) const;

  /// The value of joint `joint` for the full joint vector `q` (0 for fixed joints; mimic joints
  /// follow their master).
  double jointValue(int joint, const Eigen::VectorXd& q) const;

  /// Pose X_WL of every link (indexed like links()) for the full joint vector `q`. Joint values
  /// are not checked against limits.
  /// @throws Error(InvalidArgument, "q") when q.size() != variableCount().
  std::vector<Eigen::Isometry3d> forwardKinematics(const Eigen::VectorXd& q) const;

  /// This model with one more link, `name`, fixed to link `parent` at X_PF by a fixed joint of
  /// the same name: a frame without collision geometry, such as a tool centre point given beside
  /// the URDF. Its link comes last, so the order of links and joints holds.
  /// @throws Error(UnknownName, parent) for a link the model does not have; Error(Robot, name)
  ///         for a name the model already has as a link or joint.
  RobotModel withFrame(const std::string& name, const std::string& parent,
                       const Eigen::Isometry3d& X_PF) const;

  /// The joints from link `base` down to link `tip`, in order from base to tip.
  /// @throws Error(Robot, tip link name) when `tip` is not `base` or a descendant of it.
  std::vector<int> chain(int base, int tip) const;

 private:
  RobotModel() = default;
  friend class UrdfReader;

  std::string name_;
  std::string source_;
  std::vector<std::string> packageFiles_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<int> variableJoints_;
  std::map<std::string, int> linkByName_;
  std::map<std::string, int> jointByName_;
};

}  // namespace rearrange::robot
