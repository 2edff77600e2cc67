// The trajectory's files (trajectory/joint_trajectory.hpp): JSON and CSV written, JSON read
// back, and the plan file of a trajectory.

#include "rearrange/trajectory/joint_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "rearrange/core/csv.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/validate/object_motion.hpp"
#include "rearrange/world/json_text.hpp"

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
  if (t.size() != 3 || r.size() != 4)
    throw nlohmann::json::other_error::create(501, "bad transform", &j);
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

std::vector<double> values(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

}  // namespace

Eigen::VectorXd groupPositions(const JointTrajectory& trajectory, const robot::PlanningGroup& group,
                               const TrajectoryPoint& point) {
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

std::string toJson(const JointTrajectory& t, std::size_t maxBytes) {
  // The points are written one at a time, as the whole document would write them (two levels
  // deeper), so that a trajectory of a million points is neither one document in memory (the
  // 489 939 points of a slow timing took 2.2 GB) nor written past maxBytes.
  std::string points;
  for (const TrajectoryPoint& p : t.points) {
    const double whole = std::floor(p.time);
    auto nanosec = static_cast<long long>(std::llround((p.time - whole) * 1e9));
    auto sec = static_cast<long long>(whole);
    if (nanosec >= 1000000000LL) {
      ++sec;
      nanosec -= 1000000000LL;
    }
    const std::string point = world::jsonText({{"positions", values(p.positions)},
                                                {"velocities", values(p.velocities)},
                                                {"accelerations", values(p.accelerations)},
                                                {"time_from_start", {{"sec", sec}, {"nanosec", nanosec}}},
                                                {"move", p.move},
                                                {"segment", segmentName(p.segment)}},
                                               1);
    points += points.empty() ? "  " : ",\n  ";
    for (const char c : point) {
      points += c;
      if (c == '\n') points += "  ";
    }
    if (points.size() > maxBytes) return points;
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
      {"version", 2},
      {"problem", {{"file", t.problemFile}, {"fingerprint", t.problemFingerprint}}},
      {"header", {{"frame_id", t.frameId}}},
      {"joint_names", t.jointNames},
      {"fixed_joints", t.fixedJoints},
      {"velocity_limits", values(t.velocityLimits)},
      {"acceleration_limits", values(t.accelerationLimits)},
      {"velocity_scale", t.velocityScale},
      {"acceleration_scale", t.accelerationScale},
      {"blend_deviation", t.blendDeviation},
      {"unblended_moves", t.unblendedMoves},
      {"time_parameterization", kTimeParameterization},
      {"tcp_link", t.tcpLink},
      {"points", nlohmann::json::array()},
      {"events", events}};
  std::string text = world::jsonText(out, 1) + "\n";
  // No string holds this unescaped: a quote inside one is written \".
  const std::string empty = "\"points\": []";
  if (!points.empty())
    text.replace(text.find(empty), empty.size(), "\"points\": [\n" + points + "\n ]");
  return text;
}

std::string toCsv(const JointTrajectory& t, std::size_t maxBytes) {
  std::ostringstream out;
  out << "time_from_start,move,segment,held_object";
  for (const char* suffix : {"", "_velocity", "_acceleration"})
    for (const std::string& name : t.jointNames) out << ',' << csvField(name + suffix);
  out << '\n';
  std::size_t e = 0;
  std::string held;
  char number[40];
  for (std::size_t i = 0; i < t.points.size(); ++i) {
    const TrajectoryPoint& p = t.points[i];
    std::snprintf(number, sizeof number, "%.9f", p.time);
    out << number << ',' << p.move << ',' << segmentName(p.segment) << ',' << csvField(held);
    for (const Eigen::VectorXd* v : {&p.positions, &p.velocities, &p.accelerations})
      for (std::size_t k = 0; k < t.jointNames.size(); ++k) {
        out << ',';
        // A version 1 file has neither velocities nor accelerations: their cells stay empty.
        if (k >= static_cast<std::size_t>(v->size())) continue;
        std::snprintf(number, sizeof number, "%.9g", (*v)[k]);
        out << number;
      }
    out << '\n';
    // Events at this point change what the next edge carries.
    for (; e < t.events.size() && t.events[e].point == static_cast<int>(i); ++e)
      held = t.events[e].kind == EventKind::Attach ? t.events[e].objectName : std::string();
    if (static_cast<std::size_t>(out.tellp()) > maxBytes) break;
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
    const int version =
        j.at("format") == "rearrange-trajectory" && j.at("version").is_number_integer()
            ? j.at("version").get<int>()
            : 0;
    if (version != 1 && version != 2)
      throw Error(ErrorKind::Schema, source, "not a rearrange-trajectory file of version 1 or 2");
    const bool timed = version >= 2;  // with velocities, accelerations and their limits
    t.problemFile = j.at("problem").at("file").get<std::string>();
    t.problemFingerprint = j.at("problem").at("fingerprint").get<std::string>();
    t.frameId = j.at("header").at("frame_id").get<std::string>();
    t.tcpLink = j.at("tcp_link").get<std::string>();
    t.jointNames = j.at("joint_names").get<std::vector<std::string>>();
    t.fixedJoints = j.at("fixed_joints").get<std::vector<std::string>>();
    const std::size_t n = t.jointNames.size();
    // Per-joint values: `field` of `object`, `name` in messages.
    const auto perJoint = [&](const nlohmann::json& object, const char* field,
                              const std::string& name) -> Eigen::VectorXd {
      const auto v = object.at(field).get<std::vector<double>>();
      if (v.size() != n)
        throw Error(ErrorKind::Schema, source,
                    name + " has " + std::to_string(v.size()) + " values for " + std::to_string(n) +
                        " joints");
      return Eigen::Map<const Eigen::VectorXd>(v.data(), v.size());
    };
    t.velocityLimits = perJoint(j, "velocity_limits", "velocity_limits");
    t.velocityScale = j.at("velocity_scale").get<double>();
    if (timed) {
      t.accelerationLimits = perJoint(j, "acceleration_limits", "acceleration_limits");
      t.accelerationScale = j.at("acceleration_scale").get<double>();
      t.blendDeviation = j.value("blend_deviation", 0.0);
      t.unblendedMoves = j.value("unblended_moves", std::vector<int>());
    }
    for (std::size_t i = 0; i < j.at("points").size(); ++i) {
      const nlohmann::json& p = j.at("points")[i];
      const std::string at = "points[" + std::to_string(i) + "]";
      TrajectoryPoint point;
      point.positions = perJoint(p, "positions", at + ".positions");
      if (timed) {
        point.velocities = perJoint(p, "velocities", at + ".velocities");
        point.accelerations = perJoint(p, "accelerations", at + ".accelerations");
      }
      point.time =
          static_cast<double>(p.at("time_from_start").at("sec").get<long long>()) +
          1e-9 * static_cast<double>(p.at("time_from_start").at("nanosec").get<long long>());
      point.move = p.at("move").get<int>();
      point.segment = segmentNamed(p.at("segment").get<std::string>());
      if (!t.points.empty() && !(point.time > t.points.back().time))
        throw Error(ErrorKind::Schema, source, at + ": time_from_start does not increase");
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
        throw Error(ErrorKind::Schema, source,
                    "an event at point " + std::to_string(event.point) + ", which does not exist");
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
