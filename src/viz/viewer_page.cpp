#include "rearrange/viz/viewer_page.hpp"

#include <algorithm>
#include <cmath>

#include "rearrange/core/error.hpp"
#include "rearrange/validate/object_motion.hpp"
#include "rearrange/world/json_text.hpp"
#include "rearrange_viz_assets.hpp"  // generated: kThreeJs, kOrbitControlsJs, kThreeLicense, ...

namespace rearrange::viz {

namespace {

double rounded(double value, double scale = 1e5) { return std::round(value * scale) / scale; }

nlohmann::json vec(const Eigen::Vector3d& v) {
  return {rounded(v.x()), rounded(v.y()), rounded(v.z())};
}

void appendPose(nlohmann::json& out, const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.rotation());
  const Eigen::Vector3d p = X.translation();
  for (double v : {p.x(), p.y(), p.z()}) out.push_back(rounded(v));
  for (double v : {q.x(), q.y(), q.z(), q.w()}) out.push_back(rounded(v));
}

nlohmann::json poseJson(const Eigen::Isometry3d& X) {
  nlohmann::json out = nlohmann::json::array();
  appendPose(out, X);
  return out;
}

/// Pieces of an edge so that no joint moves more than `step` rad between two of them.
int pieces(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double step) {
  return std::max(1, static_cast<int>(std::ceil((b - a).cwiseAbs().maxCoeff() / step)));
}

}  // namespace

std::optional<Eigen::Vector2d> Camera::project(const Eigen::Vector3d& p_W, double width,
                                               double height) const {
  // three.js: Object3D.lookAt() for a camera points its -z at the target with +y towards `up`.
  const Eigen::Vector3d z = (position - target).normalized();
  Eigen::Vector3d x = up.cross(z);
  if (x.norm() < 1e-9) x = Eigen::Vector3d::UnitX();
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  const Eigen::Vector3d d = p_W - position;
  const double xc = d.dot(x), yc = d.dot(y), zc = d.dot(z);
  if (zc >= 0.0) return std::nullopt;
  const double f = 1.0 / std::tan(fovDegrees * M_PI / 360.0);
  const double aspect = width / height;
  const double ndcX = f / aspect * xc / -zc;
  const double ndcY = f * yc / -zc;
  return Eigen::Vector2d((ndcX + 1.0) * 0.5 * width, (1.0 - ndcY) * 0.5 * height);
}

Camera Camera::framing(const geometry::Aabb& work, const geometry::Aabb& all) {
  Camera c;
  c.target = 0.5 * (work.min + work.max);
  // From the front right, above: the robot (at the origin, facing +x) and the surfaces it works
  // on are both in view, and a bin open towards the robot is seen through its side wall only.
  const Eigen::Vector3d direction = Eigen::Vector3d(0.65, -0.67, 0.34).normalized();
  const double radius = 0.5 * (all.max - all.min).norm();
  c.position =
      c.target + direction * std::max(1.2, 1.1 * radius / std::tan(c.fovDegrees * M_PI / 360.0));
  return c;
}

std::string objectColour(std::size_t i) {
  static const char* const kPalette[] = {"#e6194b", "#3cb44b", "#4363d8", "#f58231",
                                         "#911eb4", "#1fb5c9", "#e632d2", "#9bc523",
                                         "#c2185b", "#00897b", "#ffb000", "#7b3f00",
                                         "#0d47a1", "#00a86b", "#8e24aa", "#ff5252"};
  constexpr std::size_t kCount = sizeof kPalette / sizeof kPalette[0];
  return kPalette[i % kCount];
}

nlohmann::json shapeJson(const geometry::Shape& s) {
  switch (s.kind) {
    case geometry::ShapeKind::Box:
      return {{"type", "box"}, {"size", vec(s.size)}};
    case geometry::ShapeKind::Cylinder:
      return {{"type", "cylinder"}, {"radius", s.radius}, {"length", s.length}};
    case geometry::ShapeKind::Sphere:
      return {{"type", "sphere"}, {"radius", s.radius}};
    case geometry::ShapeKind::Capsule:
      return {{"type", "capsule"}, {"radius", s.radius}, {"length", s.length}};
    case geometry::ShapeKind::Mesh:
      break;
  }
  nlohmann::json vertices = nlohmann::json::array(), triangles = nlohmann::json::array();
  if (s.mesh) {
    for (const Eigen::Vector3d& v : s.mesh->vertices)
      for (int k = 0; k < 3; ++k) vertices.push_back(rounded(v[k]));
    for (const Eigen::Vector3i& t : s.mesh->triangles)
      for (int k = 0; k < 3; ++k) triangles.push_back(t[k]);
  }
  return {{"type", "mesh"}, {"vertices", vertices}, {"triangles", triangles}};
}

nlohmann::json viewerData(const ViewerInput& in) {
  if (!in.armWorld) throw Error(ErrorKind::InvalidArgument, "viewer", "no robot armWorld");
  if (in.trajectory && !in.problem)
    throw Error(ErrorKind::InvalidArgument, "viewer", "a trajectory needs its problem");
  const arm::ArmWorld& armWorld = *in.armWorld;
  const world::Scene& scene = armWorld.scene();
  const robot::RobotModel& model = armWorld.model();
  const robot::PlanningGroup& group = armWorld.group();
  nlohmann::json data = {{"format", "rearrange-view"}, {"version", 1}, {"title", in.title}};
  // A plan of no move (the start is the goal) has nothing to animate: shown as its problem.
  const trajectory::JointTrajectory* t =
      in.trajectory && !in.trajectory->points.empty() ? in.trajectory : nullptr;
  data["mode"] = !in.problem ? "scene" : !t ? "problem" : "plan";

  // The robot: every link with collision shapes.
  std::vector<int> drawn;
  nlohmann::json links = nlohmann::json::array();
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    const robot::Link& link = model.links()[l];
    if (link.collision.empty()) continue;
    nlohmann::json shapes = nlohmann::json::array();
    for (const geometry::PlacedShape& s : link.collision)
      shapes.push_back({{"shape", shapeJson(s.shape)}, {"pose", poseJson(s.X_FS)}});
    links.push_back({{"name", link.name}, {"shapes", shapes}});
    drawn.push_back(static_cast<int>(l));
  }
  data["links"] = links;
  std::vector<char> moves(model.links().size(), 0);
  for (int l : group.movingLinks()) moves[l] = 1;
  nlohmann::json movingLinks = nlohmann::json::array();
  std::vector<int> moving;  // indices into `drawn`
  for (std::size_t i = 0; i < drawn.size(); ++i)
    if (moves[drawn[i]]) {
      moving.push_back(static_cast<int>(i));
      movingLinks.push_back(i);
    }

  // The scene.
  geometry::Aabb box;  // the support regions
  nlohmann::json obstacles = nlohmann::json::array();
  for (const world::StaticObstacle& o : scene.obstacles)
    obstacles.push_back({{"name", o.name}, {"shape", shapeJson(o.shape)}, {"pose", poseJson(o.X_WS)}});
  data["obstacles"] = obstacles;
  nlohmann::json regions = nlohmann::json::array();
  for (const world::SupportRegion& r : scene.regions) {
    regions.push_back({{"name", r.name},
                       {"center", {r.center.x(), r.center.y()}},
                       {"size", {r.size.x(), r.size.y()}},
                       {"yaw", r.yaw},
                       {"z", r.z},
                       {"top_grasps", r.topGraspsAllowed}});
    for (double sx : {-0.5, 0.5})
      for (double sy : {-0.5, 0.5}) {
        const Eigen::Vector2d c = r.toWorld(Eigen::Vector2d(sx * r.size.x(), sy * r.size.y()));
        box.extend(Eigen::Vector3d(c.x(), c.y(), r.z));
        box.extend(Eigen::Vector3d(c.x(), c.y(), r.z + 0.2));
      }
  }
  data["regions"] = regions;
  nlohmann::json types = nlohmann::json::array();
  for (const world::ObjectType& t : scene.types)
    types.push_back({{"name", t.name}, {"shape", shapeJson(t.shape)}, {"shape_pose", poseJson(t.X_OS)},
                     {"radius", t.radius}, {"height", t.height}});
  data["types"] = types;
  nlohmann::json pool = nlohmann::json::array();
  for (const PoolPose& p : in.pool)
    pool.push_back({{"pose", poseJson(p.X_WO)}, {"type", p.type}, {"reachable", p.reachable}});
  data["pool"] = pool;

  // The objects.
  nlohmann::json objects = nlohmann::json::array();
  std::vector<Eigen::Isometry3d> current;
  if (in.problem)
    for (std::size_t i = 0; i < in.problem->objects.size(); ++i) {
      const world::ProblemObject& o = in.problem->objects[i];
      objects.push_back({{"name", o.name},
                         {"type", o.type},
                         {"colour", objectColour(i)},
                         {"height", scene.type(o.type).height},
                         {"start", poseJson(o.start)},
                         {"goal", poseJson(o.goal)}});
      current.push_back(o.start);
    }
  data["objects"] = objects;

  // Arrangements before each move, and the moves' times.
  nlohmann::json arrangements = nlohmann::json::array();
  nlohmann::json moveList = nlohmann::json::array();
  const auto arrangement = [&] {
    nlohmann::json a = nlohmann::json::array();
    for (const Eigen::Isometry3d& X : current) a.push_back(poseJson(X));
    return a;
  };
  arrangements.push_back(arrangement());
  std::vector<const world::Grasp*> heldGrasp;  // per move
  if (t) {
    if (static_cast<int>(t->jointNames.size()) != model.variableCount())
      throw Error(ErrorKind::Mismatch, "trajectory",
                  "it has " + std::to_string(t->jointNames.size()) + " joints, the robot " +
                      std::to_string(model.variableCount()));
    for (int v = 0; v < model.variableCount(); ++v)
      if (t->jointNames[v] != model.joint(model.variableJoints()[v]).name)
        throw Error(ErrorKind::Mismatch, "trajectory",
                    "joint " + std::to_string(v) + " is '" + t->jointNames[v] + "', the robot's is '" +
                        model.joint(model.variableJoints()[v]).name + "'");
    double previousEnd = 0.0;
    for (std::size_t e = 0; e + 1 < t->events.size(); e += 2) {
      const trajectory::GraspEvent& attach = t->events[e];
      const trajectory::GraspEvent& detach = t->events[e + 1];
      const ObjectId o = attach.object;
      if (o < 0 || static_cast<std::size_t>(o) >= current.size())
        throw Error(ErrorKind::Mismatch, "trajectory",
                    "an event names object " + std::to_string(o) + ", not in the problem");
      heldGrasp.push_back(&armWorld.graspSet(in.problem->objects[o].type).grasp(attach.grasp));
      current[o] = detach.X_WO;
      arrangements.push_back(arrangement());
      double end = t->duration();
      for (std::size_t p = detach.point; p < t->points.size(); ++p)
        if (t->points[p].move != attach.move) break;
        else end = t->points[p].time;
      moveList.push_back({{"object", o},
                          {"start", previousEnd},
                          {"attach", attach.time},
                          {"detach", detach.time},
                          {"end", end}});
      previousEnd = end;
    }
  }
  data["arrangements"] = arrangements;
  data["moves"] = moveList;

  // The frames.
  const double duration = t ? t->duration() : 0.0;
  double fps = in.fps;
  if (duration * fps + 1.0 > static_cast<double>(in.maxFrames))
    fps = std::max(1e-3, (static_cast<double>(in.maxFrames) - 1.0) / std::max(duration, 1e-9));
  const std::size_t count =
      t ? static_cast<std::size_t>(std::floor(duration * fps)) + 2 : std::size_t{1};
  nlohmann::json times = nlohmann::json::array(), moveOf = nlohmann::json::array(),
                 segmentOf = nlohmann::json::array(), held = nlohmann::json::array(),
                 arrangementOf = nlohmann::json::array(), linkPoses = nlohmann::json::array(),
                 heldPoses = nlohmann::json::array(), staticPoses = nlohmann::json::array();
  std::size_t point = 0;  // the point at or before the frame's time
  for (std::size_t f = 0; f < count; ++f) {
    Eigen::VectorXd full = group.fullConfiguration(armWorld.home());
    int move = 0, segment = 0, holding = -1, arr = 0;
    double time = 0.0;
    if (t) {
      time = f + 1 == count ? duration : std::min(duration, static_cast<double>(f) / fps);
      while (point + 2 < t->points.size() && t->points[point + 1].time <= time) ++point;
      const trajectory::TrajectoryPoint& a = t->points[point];
      const trajectory::TrajectoryPoint& b = t->points[std::min(point + 1, t->points.size() - 1)];
      const double span = b.time - a.time;
      const double s = span > 0.0 ? std::clamp((time - a.time) / span, 0.0, 1.0) : 1.0;
      full = a.positions + s * (b.positions - a.positions);
      move = b.move;
      segment = static_cast<int>(b.segment);
      arr = segment == static_cast<int>(validate::Segment::TransitOut) ? move + 1 : move;
      arr = std::min<int>(arr, static_cast<int>(arrangements.size()) - 1);
      if (segment == static_cast<int>(validate::Segment::Transfer) &&
          static_cast<std::size_t>(move) < heldGrasp.size())
        holding = t->events[2 * move].object;
    }
    const std::vector<Eigen::Isometry3d> X_WL = model.forwardKinematics(full);
    if (f == 0)
      for (int l : drawn) appendPose(staticPoses, X_WL[l]);
    for (int i : moving) appendPose(linkPoses, X_WL[drawn[i]]);
    if (holding >= 0)
      appendPose(heldPoses, validate::heldObjectPose(X_WL[group.tipLink()], *heldGrasp[move]));
    else
      for (int k = 0; k < 7; ++k) heldPoses.push_back(0);
    times.push_back(rounded(time, 1e4));
    moveOf.push_back(move);
    segmentOf.push_back(segment);
    held.push_back(holding);
    arrangementOf.push_back(arr);
  }
  data["static_link_poses"] = staticPoses;
  data["frames"] = {{"count", count},       {"fps", fps},          {"duration", duration},
                    {"time", times},        {"move", moveOf},      {"segment", segmentOf},
                    {"held", held},         {"arrangement", arrangementOf},
                    {"moving_links", movingLinks}, {"link_poses", linkPoses},
                    {"held_poses", heldPoses}};

  // The explanation: each MCR move's TCP path and the poses it touches.
  nlohmann::json explained = nlohmann::json::array();
  std::vector<Eigen::Vector3d> pathPoints;
  for (const ExplainedObject& e : in.explanation) {
    nlohmann::json path = nlohmann::json::array();
    if (e.found) {
      const Eigen::VectorXd* last = nullptr;
      for (const JointPath* segment : {&e.move.transitIn, &e.move.transfer, &e.move.transitOut})
        for (const Eigen::VectorXd& q : *segment) {
          const int n = last ? pieces(*last, q, 0.03) : 1;
          for (int k = last ? 1 : 0; k <= n; ++k) {
            const Eigen::VectorXd qk =
                last ? Eigen::VectorXd(*last + (q - *last) * (static_cast<double>(k) / n)) : q;
            const Eigen::Vector3d p = group.tipPose(qk).translation();
            for (int c = 0; c < 3; ++c) path.push_back(rounded(p[c], 1e4));
            pathPoints.push_back(p);
            if (!last) break;
          }
          last = &q;
        }
    }
    nlohmann::json touches = nlohmann::json::array();
    for (const ExplainedObject::Touch& touch : e.touches) {
      const world::ProblemObject& other = in.problem->objects.at(touch.object);
      touches.push_back({{"object", touch.object},
                         {"goal", touch.goal},
                         {"pose", poseJson(touch.goal ? other.goal : other.start)}});
    }
    explained.push_back({{"object", e.object},
                         {"found", e.found},
                         {"tcp_path", path},
                         {"touches", touches},
                         {"text", e.text}});
  }
  nlohmann::json cycles = nlohmann::json::array();
  for (const std::vector<ObjectId>& c : in.cycles) cycles.push_back(c);
  data["explain"] = {{"objects", explained}, {"cycles", cycles}};
  data["camera"] = [&] {
    geometry::Aabb all = box;  // and the robot's shoulders and gripper at home
    for (double y : {-0.265, 0.265}) all.extend(Eigen::Vector3d(0.1, y, 1.2));
    all.extend(group.tipPose(armWorld.home()).translation());
    for (const Eigen::Vector3d& p : pathPoints) all.extend(p);  // the explained TCP paths
    if (box.empty()) box = all;
    const Camera c = Camera::framing(box, all);
    return nlohmann::json{{"position", vec(c.position)},
                          {"target", vec(c.target)},
                          {"up", vec(c.up)},
                          {"fov", c.fovDegrees}};
  }();
  return data;
}

nlohmann::json planViewerData(ViewerInput input, const world::PlanFile& file,
                              const validate::PlanValidator& validator,
                              const trajectory::TrajectoryOptions& options) {
  if (!input.armWorld || !input.problem)
    throw Error(ErrorKind::InvalidArgument, "viewer",
                "a plan's page needs its arm world and problem");
  const trajectory::JointTrajectory timed =
      trajectory::makeTrajectory(*input.armWorld, *input.problem, file, options);
  const validate::ValidationReport report = validator.validate(*input.problem, file);
  input.trajectory = &timed;
  nlohmann::json data = viewerData(input);
  if (!report.valid()) data["violation"] = report.violation->message();
  return data;
}

std::string viewerPage(const nlohmann::json& data) {
  // JSON inside <script>: '<' only occurs in strings, where \u003c means the same.
  std::string json = world::jsonText(data);
  std::string escaped;
  escaped.reserve(json.size() + 64);
  for (char c : json) {
    if (c == '<')
      escaped += "\\u003c";
    else
      escaped += c;
  }
  std::string licence = kThreeLicense;
  for (std::size_t at; (at = licence.find("--")) != std::string::npos;) licence.replace(at, 2, "- ");
  std::string html;
  html.reserve(escaped.size() + 700000);
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
          "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
          "<title>rearrange view: loading</title>\n<style>\n";
  html += kViewerCss;
  html += "</style>\n</head>\n<body>\n";
  html += kViewerHtml;
  html += "<script>\n";
  html += kViewerErrorJs;
  html += "</script>\n<!-- three.js r147 (https://threejs.org, npm package three@0.147.0): "
          "build/three.min.js and examples/js/controls/OrbitControls.js.\n";
  html += licence;
  html += "-->\n<script>\n";
  html += kThreeJs;
  html += "\n</script>\n<script>\n";
  html += kOrbitControlsJs;
  html += "\n</script>\n<script type=\"application/json\" id=\"rearrange-data\">";
  html += escaped;
  html += "</script>\n<script>\n";
  html += kViewerJs;
  html += "\n</script>\n</body>\n</html>\n";
  return html;
}

nlohmann::json pageData(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"rearrange-data\">";
  const std::size_t begin = html.find(open);
  const std::size_t end = begin == std::string::npos ? begin : html.find("</script>", begin);
  if (end == std::string::npos)
    throw Error(ErrorKind::Parse, "page", "no rearrange-data script in the page");
  try {
    return nlohmann::json::parse(html.substr(begin + open.size(), end - begin - open.size()));
  } catch (const nlohmann::json::exception& e) {
    throw Error(ErrorKind::Parse, "page", e.what());
  }
}

}  // namespace rearrange::viz
