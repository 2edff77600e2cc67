#include "rearrange/trajectory/joint_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "rearrange/core/error.hpp"
#include "rearrange/validate/object_motion.hpp"

namespace rearrange::trajectory {

namespace {

using validate::Segment;

nlohmann::json transformJson(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.rotation());
  const Eigen::Vector3d p = X.translation();
  return {{"translation", {p.x(), p.y(), p.z()}}, {"rotation", {q.x(), q.y(), q.z(), q.w()}}};
}

Eigen::Isometry3d transformFromJson(const nlohmann::json& j) {
  const auto& t = j.at("translation");
  const auto& r = j.at("rotation");
  if (t.size() != 3 || r.size() != 4) throw nlohmann::json::other_error::create(501, "bad transform", &j);
  Eigen::Quaterniond q(r[3].get<double>(), r[0].get<double>(), r[1].get<double>(),
                       r[2].get<double>());
  if (!(q.norm() > 0.5)) throw nlohmann::json::other_error::create(501, "bad quaternion", &j);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = q.normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(t[0].get<double>(), t[1].get<double>(), t[2].get<double>());
  return X;
}

Segment segmentNamed(const std::string& name) {
  for (Segment s : {Segment::TransitIn, Segment::Transfer, Segment::TransitOut})
    if (name == validate::toString(s)) return s;
  if (name == "start") return Segment::None;
  throw nlohmann::json::other_error::create(501, "unknown segment '" + name + "'", nullptr);
}

const char* segmentName(Segment s) { return s == Segment::None ? "start" : validate::toString(s); }

}  // namespace

double edgeDuration(const robot::PlanningGroup& group, const Eigen::VectorXd& qa,
                    const Eigen::VectorXd& qb, double velocityScale) {
  double duration = 0.0;
  for (int i = 0; i < group.dof(); ++i) {
    const double limit = group.velocity()[i] * velocityScale;
    if (limit > 0.0) duration = std::max(duration, std::abs(qb[i] - qa[i]) / limit);
  }
  return duration;
}

JointTrajectory makeTrajectory(const collision::ArmWorld& setup, const world::Problem& problem,
                               const world::PlanFile& file, const TrajectoryOptions& options) {
  if (!(options.velocityScale > 0.0 && options.velocityScale <= 1.0))
    throw Error(ErrorKind::InvalidArgument, "velocity scale",
                "must be in (0, 1], not " + std::to_string(options.velocityScale));
  if (file.problemFingerprint != problem.fingerprint())
    throw Error(ErrorKind::Mismatch, file.source,
                "the plan is for another problem (fingerprint " + file.problemFingerprint +
                    ", the problem's is " + problem.fingerprint() + ")");
  const robot::RobotModel& model = setup.model();
  const robot::PlanningGroup& group = setup.group();
  JointTrajectory t;
  t.problemFile = file.problemFile;
  t.problemFingerprint = file.problemFingerprint;
  t.frameId = model.link(0).name;
  t.tcpLink = model.link(group.tipLink()).name;
  t.velocityScale = options.velocityScale;
  std::vector<bool> variable(model.joints().size(), false);
  t.velocityLimits.resize(model.variableCount());
  for (int v = 0; v < model.variableCount(); ++v) {
    const int j = model.variableJoints()[v];
    variable[j] = true;
    t.jointNames.push_back(model.joint(j).name);
    t.velocityLimits[v] = model.joint(j).velocity;
  }
  for (std::size_t j = 0; j < model.joints().size(); ++j)
    if (!variable[j]) t.fixedJoints.push_back(model.joints()[j].name);

  const auto addPoint = [&](const Eigen::VectorXd& q, int move, Segment segment) {
    const Eigen::VectorXd full = group.fullConfiguration(q);
    if (t.points.empty()) {
      t.points.push_back({full, 0.0, move, Segment::None});
      return;
    }
    const Eigen::VectorXd previous = group.groupConfiguration(t.points.back().positions);
    const double dt = edgeDuration(group, previous, q, options.velocityScale);
    // The same configuration (within a few nanoseconds of motion): written once, so times
    // written in whole nanoseconds still increase.
    if (!(dt > 2e-9)) return;
    t.points.push_back({full, t.points.back().time + dt, move, segment});
  };
  for (std::size_t m = 0; m < file.plan.moves.size(); ++m) {
    const Move& move = file.plan.moves[m];
    const int mi = static_cast<int>(m);
    if (move.object < 0 || static_cast<std::size_t>(move.object) >= problem.objects.size())
      throw Error(ErrorKind::Mismatch, file.source,
                  "move " + std::to_string(m) + " moves object " + std::to_string(move.object) +
                      ", the problem has " + std::to_string(problem.objects.size()));
    const world::GraspSet& grasps = setup.graspSet(problem.objects[move.object].type);
    for (GraspId g : {move.grasp, move.placeGrasp})
      if (g < 0 || static_cast<std::size_t>(g) >= grasps.size())
        throw Error(ErrorKind::Mismatch, file.source,
                    "move " + std::to_string(m) + " has grasp " + std::to_string(g) + ", its type has " +
                        std::to_string(grasps.size()));
    for (const JointPath* path : {&move.transitIn, &move.transfer, &move.transitOut})
      for (const Eigen::VectorXd& q : *path)
        if (q.size() != group.dof())
          throw Error(ErrorKind::Mismatch, file.source,
                      "move " + std::to_string(m) + " has a waypoint of " +
                          std::to_string(q.size()) + " values, the planning group has " +
                          std::to_string(group.dof()));
    const world::Grasp& grasp = grasps.grasp(move.grasp);
    const world::Grasp& placeGrasp = grasps.grasp(move.placeGrasp);
    const world::PlanFile::MoveRecord& ends = file.records[m];
    const auto event = [&](EventKind kind, const Eigen::Isometry3d& X_WO) {
      GraspEvent e;
      e.kind = kind;
      e.move = mi;
      e.point = static_cast<int>(t.points.size()) - 1;
      e.time = t.points.back().time;
      e.object = move.object;
      e.objectName = problem.objects[move.object].name;
      e.grasp = move.grasp;
      e.placeGrasp = move.placeGrasp;
      e.X_GO = validate::gripperToObject(grasp);
      e.X_WO = X_WO;
      t.events.push_back(e);
    };
    for (const Eigen::VectorXd& q : move.transitIn) addPoint(q, mi, Segment::TransitIn);
    event(EventKind::Attach, ends.X_WFrom);
    for (const Eigen::VectorXd& q : move.transfer) addPoint(q, mi, Segment::Transfer);
    event(EventKind::Detach, validate::placedObjectPose(ends.X_WTo, grasp, placeGrasp));
    for (const Eigen::VectorXd& q : move.transitOut) addPoint(q, mi, Segment::TransitOut);
  }
  return t;
}

Eigen::VectorXd groupPositions(const JointTrajectory& trajectory,
                               const robot::PlanningGroup& group, const TrajectoryPoint& point) {
  Eigen::VectorXd q(group.dof());
  for (int i = 0; i < group.dof(); ++i) {
    const std::string& name = group.jointNames()[i];
    const auto it = std::find(trajectory.jointNames.begin(), trajectory.jointNames.end(), name);
    if (it == trajectory.jointNames.end())
      throw Error(ErrorKind::Mismatch, "trajectory",
                  "it has no joint '" + name + "' of the planning group");
    q[i] = point.positions[it - trajectory.jointNames.begin()];
  }
  return q;
}

std::string toJson(const JointTrajectory& t) {
  nlohmann::json points = nlohmann::json::array();
  for (const TrajectoryPoint& p : t.points) {
    const double whole = std::floor(p.time);
    auto nanosec = static_cast<long long>(std::llround((p.time - whole) * 1e9));
    auto sec = static_cast<long long>(whole);
    if (nanosec >= 1000000000LL) {
      ++sec;
      nanosec -= 1000000000LL;
    }
    points.push_back({{"positions", std::vector<double>(p.positions.data(),
                                                        p.positions.data() + p.positions.size())},
                      {"time_from_start", {{"sec", sec}, {"nanosec", nanosec}}},
                      {"move", p.move},
                      {"segment", segmentName(p.segment)}});
  }
  nlohmann::json events = nlohmann::json::array();
  for (const GraspEvent& e : t.events)
    events.push_back({{"type", e.kind == EventKind::Attach ? "attach" : "detach"},
                      {"move", e.move},
                      {"point", e.point},
                      {"time", e.time},
                      {"object", e.objectName},
                      {"object_index", e.object},
                      {"link", t.tcpLink},
                      {"grasp", e.grasp},
                      {"place_grasp", e.placeGrasp},
                      {"gripper_to_object", transformJson(e.X_GO)},
                      {"object_pose", transformJson(e.X_WO)}});
  const nlohmann::json out = {
      {"format", "rearrange-trajectory"},
      {"version", 1},
      {"problem", {{"file", t.problemFile}, {"fingerprint", t.problemFingerprint}}},
      {"header", {{"frame_id", t.frameId}}},
      {"joint_names", t.jointNames},
      {"fixed_joints", t.fixedJoints},
      {"velocity_limits", std::vector<double>(t.velocityLimits.data(),
                                              t.velocityLimits.data() + t.velocityLimits.size())},
      {"velocity_scale", t.velocityScale},
      {"time_parameterization", "constant velocity per edge, slowest joint at its limit"},
      {"tcp_link", t.tcpLink},
      {"points", points},
      {"events", events}};
  return out.dump(1) + "\n";
}

std::string toCsv(const JointTrajectory& t) {
  std::ostringstream out;
  out << "time_from_start,move,segment,held_object";
  for (const std::string& name : t.jointNames) out << ',' << name;
  out << '\n';
  std::size_t e = 0;
  std::string held;
  char number[40];
  for (std::size_t i = 0; i < t.points.size(); ++i) {
    const TrajectoryPoint& p = t.points[i];
    std::snprintf(number, sizeof number, "%.9f", p.time);
    out << number << ',' << p.move << ',' << segmentName(p.segment) << ',' << held;
    for (int k = 0; k < p.positions.size(); ++k) {
      std::snprintf(number, sizeof number, "%.9g", p.positions[k]);
      out << ',' << number;
    }
    out << '\n';
    // Events at this point change what the next edge carries.
    for (; e < t.events.size() && t.events[e].point == static_cast<int>(i); ++e)
      held = t.events[e].kind == EventKind::Attach ? t.events[e].objectName : std::string();
  }
  return out.str();
}

JointTrajectory parseTrajectory(const std::string& text, const std::string& source) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw Error(ErrorKind::Parse, source, e.what());
  }
  JointTrajectory t;
  try {
    if (j.at("format") != "rearrange-trajectory" || j.at("version") != 1)
      throw Error(ErrorKind::Schema, source, "not a rearrange-trajectory file of version 1");
    t.problemFile = j.at("problem").at("file").get<std::string>();
    t.problemFingerprint = j.at("problem").at("fingerprint").get<std::string>();
    t.frameId = j.at("header").at("frame_id").get<std::string>();
    t.tcpLink = j.at("tcp_link").get<std::string>();
    t.jointNames = j.at("joint_names").get<std::vector<std::string>>();
    t.fixedJoints = j.at("fixed_joints").get<std::vector<std::string>>();
    const auto limits = j.at("velocity_limits").get<std::vector<double>>();
    t.velocityLimits = Eigen::Map<const Eigen::VectorXd>(limits.data(), limits.size());
    t.velocityScale = j.at("velocity_scale").get<double>();
    const std::size_t n = t.jointNames.size();
    if (limits.size() != n)
      throw Error(ErrorKind::Schema, source, "velocity_limits has " + std::to_string(limits.size()) +
                                                 " values for " + std::to_string(n) + " joints");
    for (std::size_t i = 0; i < j.at("points").size(); ++i) {
      const nlohmann::json& p = j.at("points")[i];
      const auto positions = p.at("positions").get<std::vector<double>>();
      if (positions.size() != n)
        throw Error(ErrorKind::Schema, source,
                    "points[" + std::to_string(i) + "] has " + std::to_string(positions.size()) +
                        " positions for " + std::to_string(n) + " joints");
      TrajectoryPoint point;
      point.positions = Eigen::Map<const Eigen::VectorXd>(positions.data(), positions.size());
      point.time = static_cast<double>(p.at("time_from_start").at("sec").get<long long>()) +
                   1e-9 * static_cast<double>(p.at("time_from_start").at("nanosec").get<long long>());
      point.move = p.at("move").get<int>();
      point.segment = segmentNamed(p.at("segment").get<std::string>());
      if (!t.points.empty() && !(point.time > t.points.back().time))
        throw Error(ErrorKind::Schema, source,
                    "points[" + std::to_string(i) + "]: time_from_start does not increase");
      t.points.push_back(point);
    }
    for (const nlohmann::json& e : j.at("events")) {
      GraspEvent event;
      const std::string type = e.at("type").get<std::string>();
      if (type != "attach" && type != "detach")
        throw Error(ErrorKind::Schema, source, "unknown event type '" + type + "'");
      event.kind = type == "attach" ? EventKind::Attach : EventKind::Detach;
      event.move = e.at("move").get<int>();
      event.point = e.at("point").get<int>();
      if (event.point < 0 || static_cast<std::size_t>(event.point) >= t.points.size())
        throw Error(ErrorKind::Schema, source, "an event at point " + std::to_string(event.point) +
                                                   ", which does not exist");
      event.time = e.at("time").get<double>();
      event.objectName = e.at("object").get<std::string>();
      event.object = e.at("object_index").get<int>();
      event.grasp = e.at("grasp").get<int>();
      event.placeGrasp = e.at("place_grasp").get<int>();
      event.X_GO = transformFromJson(e.at("gripper_to_object"));
      event.X_WO = transformFromJson(e.at("object_pose"));
      t.events.push_back(event);
    }
  } catch (const nlohmann::json::exception& e) {
    throw Error(ErrorKind::Schema, source, e.what());
  }
  return t;
}

world::PlanFile toPlanFile(const JointTrajectory& t, const robot::PlanningGroup& group) {
  world::PlanFile file;
  file.source = "trajectory";
  file.problemFile = t.problemFile;
  file.problemFingerprint = t.problemFingerprint;
  if (t.events.size() % 2 != 0)
    throw Error(ErrorKind::Schema, "trajectory", "events do not pair up into attach and detach");
  const std::size_t moves = t.events.size() / 2;
  file.plan.moves.resize(moves);
  file.records.resize(moves);
  for (std::size_t m = 0; m < moves; ++m) {
    const GraspEvent& attach = t.events[2 * m];
    const GraspEvent& detach = t.events[2 * m + 1];
    if (attach.kind != EventKind::Attach || detach.kind != EventKind::Detach ||
        attach.move != static_cast<int>(m) || detach.move != static_cast<int>(m) ||
        attach.object != detach.object)
      throw Error(ErrorKind::Schema, "trajectory",
                  "events of move " + std::to_string(m) + " are not one attach and one detach");
    Move& move = file.plan.moves[m];
    move.object = attach.object;
    move.grasp = attach.grasp;
    move.placeGrasp = attach.grasp;
    file.records[m] = {attach.objectName, attach.X_WO, detach.X_WO};
  }
  for (std::size_t i = 1; i < t.points.size(); ++i) {
    const TrajectoryPoint& p = t.points[i];
    if (p.move < 0 || static_cast<std::size_t>(p.move) >= moves || p.segment == Segment::None)
      throw Error(ErrorKind::Schema, "trajectory",
                  "point " + std::to_string(i) + " belongs to no move's segment");
    Move& move = file.plan.moves[p.move];
    JointPath& path = p.segment == Segment::TransitIn  ? move.transitIn
                      : p.segment == Segment::Transfer ? move.transfer
                                                       : move.transitOut;
    if (path.empty()) path.push_back(groupPositions(t, group, t.points[i - 1]));
    path.push_back(groupPositions(t, group, p));
  }
  for (std::size_t m = 0; m < moves; ++m) {
    Move& move = file.plan.moves[m];
    // A segment whose every waypoint equalled the previous point has no point of its own.
    const auto fill = [&](JointPath& path, const JointPath& before, int point) {
      if (!path.empty()) return;
      if (!before.empty())
        path.push_back(before.back());
      else
        path.push_back(groupPositions(t, group, t.points[point]));
    };
    fill(move.transitIn, {}, t.events[2 * m].point);
    fill(move.transfer, move.transitIn, t.events[2 * m].point);
    fill(move.transitOut, move.transfer, t.events[2 * m + 1].point);
  }
  return file;
}

}  // namespace rearrange::trajectory
