#pragma once
/// @file
/// The viewer: one self-contained HTML page (no server, no network) that draws a scene, a problem,
/// a plan as an animation, and the MCR moves of an explanation with three.js. This side computes
/// everything geometric with the project's own code: the pose of every robot link per animation
/// frame by RobotModel forward kinematics, the held object by validate::heldObjectPose() (the
/// PlanValidator's rule), the timeline by the trajectory export's time parameterisation
/// (trajectory/joint_trajectory.hpp). The page only draws what the data says: primitives as
/// three.js geometries, meshes as their triangles.
///
/// The page is built in two steps: viewerData() makes the JSON document (the data the page draws,
/// schema below), viewerPage() wraps it with the vendored three.js (third_party/three, embedded at
/// build time) and the viewer script into the HTML text.
///
/// @par Data document (JSON), poses as [x, y, z, qx, qy, qz, qw] in the world frame W
/// @code{.json}
/// {"format": "rearrange-view", "version": 1, "title": "...", "mode": "scene|problem|plan",
///  "camera": {"position": [..], "target": [..], "up": [0, 0, 1], "fov": 40},
///  "links": [{"name": "arm_left_link_1_s", "shapes": [{"shape": {...}, "pose": [...]}]}],
///  "obstacles": [{"name": "...", "shape": {...}, "pose": [...]}],
///  "regions": [{"name": "...", "center": [x, y], "size": [sx, sy], "yaw": 0, "z": 0.8}],
///  "objects": [{"name": "c0", "colour": "#e6194b", "shape": {...}, "shape_pose": [...],
///               "height": 0.14, "start": [...], "goal": [...]}],
///  "pool": [{"pose": [...], "type": 0, "reachable": true}],            // scene mode
///  "moves": [{"object": 0, "start": 0.0, "attach": 1.2, "detach": 2.9, "end": 4.1}],
///  "frames": {"count": N, "fps": 25, "time": [...], "move": [...], "segment": [...],
///             "held": [...], "arrangement": [...], "moving_links": [link indices],
///             "link_poses": [7 per moving link per frame], "held_poses": [7 per frame]},
///  "arrangements": [[pose per object], ...],   // before each move, then after the last
///  "explain": {"objects": [{"object": 0, "found": true, "tcp_path": [x, y, z, ...],
///              "touches": [{"object": 1, "goal": false, "pose": [...]}], "text": "..."}],
///              "cycles": [[0, 1]]},
///  "violation": "move 3 transfer step 41: ..."}   // optional: the page then says the plan is invalid
/// @endcode
/// A shape is {"type": "box", "size": [..]}, {"type": "cylinder" | "capsule", "radius", "length"}
/// (axis along z, centred), {"type": "sphere", "radius"} or {"type": "mesh", "vertices": [x, y,
/// z, ...], "triangles": [i, j, k, ...]}. `segment` is 0 at home, 1 transit in, 2 transfer,
/// 3 transit out; `held` is the held object or -1; `arrangement` indexes "arrangements".
/// Links without collision shapes are left out; `moving_links` lists the drawn links whose pose
/// depends on the planning group, the others keep their pose of frame 0 ("static_link_poses").
///
/// @par Page URL fragment
/// `page.html#frame=N` opens at frame N, paused; `&probe=x,y` (pixels from the top left of the
/// canvas) makes the page read the WebGL canvas around that pixel after drawing and write the
/// colours into `<pre id="probe">`. The page sets its title to "rearrange view: ready" once drawn,
/// or "rearrange view: error: ..." (and a red banner) when a script fails: what the browser
/// tests check.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "rearrange/arm/arm_world.hpp"
#include "rearrange/core/ids.hpp"
#include "rearrange/core/plan.hpp"
#include "rearrange/geometry/shape.hpp"
#include "rearrange/trajectory/joint_trajectory.hpp"
#include "rearrange/validate/plan_validator.hpp"
#include "rearrange/world/plan_io.hpp"
#include "rearrange/world/problem.hpp"

namespace rearrange::viz {

/// A perspective camera as three.js's PerspectiveCamera renders it (Z up).
struct Camera {
  Eigen::Vector3d position = Eigen::Vector3d(2.0, -2.0, 2.0);
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  double fovDegrees = 40.0;  ///< vertical field of view

  /// The pixel (x right, y down, from the top-left corner) where three.js draws world point p_W
  /// in a width x height canvas; nullopt for a point behind the camera.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_W, double width,
                                         double height) const;

  /// A camera looking at the centre of `work` (the support regions) from the front right, above
  /// (the robot at the origin faces +x), far enough to have all of `all` in view.
  static Camera framing(const geometry::Aabb& work, const geometry::Aabb& all);
};

/// A candidate pose of the pool (scene mode).
struct PoolPose {
  TypeId type = kInvalidId;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  bool reachable = false;
};

/// One object's MCR move of an explanation, and the poses of other objects it touches.
struct ExplainedObject {
  ObjectId object = kInvalidId;
  bool found = false;
  Move move;  ///< the MCR move when found
  /// A start or goal pose of another object that the move touches.
  struct Touch {
    ObjectId object = kInvalidId;  ///< the other object
    bool goal = false;             ///< its goal pose (else its start)
  };
  std::vector<Touch> touches;
  std::string text;  ///< one line saying what the move touches, or why there is none
};

/// What a page shows. scene mode: problem null; problem mode: problem set, trajectory null; plan
/// mode: both.
struct ViewerInput {
  std::string title;
  const arm::ArmWorld* armWorld = nullptr;
  const world::Problem* problem = nullptr;
  const trajectory::JointTrajectory* trajectory = nullptr;
  std::vector<PoolPose> pool;
  std::vector<ExplainedObject> explanation;
  std::vector<std::vector<ObjectId>> cycles;
  double fps = 25.0;             ///< animation frames per second of trajectory time
  std::size_t maxFrames = 4000;  ///< fps is lowered so that a long plan stays within this
};

/// The colour ("#rrggbb") of object i: a fixed palette of saturated colours, none grey.
std::string objectColour(std::size_t i);

/// The JSON of a shape (see the file comment).
nlohmann::json shapeJson(const geometry::Shape& shape);

/// The data document of a page (see the file comment).
/// @throws Error(InvalidArgument, "viewer", ...) without an arm world, or with a trajectory but no
///         problem; Error(Mismatch, "trajectory", ...) for a trajectory of another robot.
nlohmann::json viewerData(const ViewerInput& input);

/// The data document of `input` (its arm world and problem set) with the plan of `file` animated,
/// as `rearrange view PROBLEM PLAN` draws it: the plan timed with `options` and replayed by
/// `validator`, drawn as it is; the document of an invalid plan holds its first violation
/// ("violation"), which the page names.
/// @throws Error as viewerData(), trajectory::makeTrajectory() and PlanValidator::validate().
nlohmann::json planViewerData(ViewerInput input, const world::PlanFile& file,
                              const validate::PlanValidator& validator,
                              const trajectory::TrajectoryOptions& options);

/// The HTML page drawing `data`: the document, three.js r147 with its MIT licence, OrbitControls
/// and the viewer script, all inline.
std::string viewerPage(const nlohmann::json& data);

/// The data document embedded in a page viewerPage() wrote.
/// @throws Error(Parse, "page", ...) if `html` holds none.
nlohmann::json pageData(const std::string& html);

}  // namespace rearrange::viz
