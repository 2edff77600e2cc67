#include "rearrange/trajectory/joint_trajectory.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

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

std::vector<double> values(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

}  // namespace

RestToRest::RestToRest(double distance, double maxSpeed, double maxAcceleration)
    : distance_(distance), acceleration_(maxAcceleration) {
  if (!(distance >= 0.0 && std::isfinite(distance) && maxSpeed > 0.0 && maxAcceleration > 0.0 &&
        std::isfinite(maxAcceleration)))
    throw Error(ErrorKind::InvalidArgument, "rest-to-rest profile",
                "needs a finite distance >= 0, a speed limit > 0 and a finite acceleration limit "
                "> 0, not " +
                    std::to_string(distance) + ", " + std::to_string(maxSpeed) + ", " +
                    std::to_string(maxAcceleration));
  if (distance * maxAcceleration < maxSpeed * maxSpeed) {  // a triangle: no cruise
    peak_ = std::sqrt(distance * maxAcceleration);
  } else {
    peak_ = maxSpeed;
    // The max() keeps rounding from making a cruise of zero length negative.
    cruiseTime_ = std::max(0.0, distance / maxSpeed - maxSpeed / maxAcceleration);
  }
  accelerationTime_ = peak_ / maxAcceleration;
}

RestToRest::State RestToRest::at(double t) const {
  const double end = duration();
  if (!(t < end)) return {distance_, 0.0, 0.0};
  if (t < accelerationTime_) return {0.5 * acceleration_ * t * t, acceleration_ * t, acceleration_};
  if (t < decelerationStart())
    return {0.5 * peak_ * accelerationTime_ + peak_ * (t - accelerationTime_), peak_, 0.0};
  const double left = end - t;  // measured from the end, so that the end is reached exactly
  return {distance_ - 0.5 * acceleration_ * left * left, acceleration_ * left, -acceleration_};
}

double RestToRest::timeAt(double s) const {
  s = std::clamp(s, 0.0, distance_);
  const double ramp = 0.5 * peak_ * accelerationTime_;  // the distance of each ramp
  if (s <= ramp) return std::sqrt(2.0 * s / acceleration_);
  if (s <= distance_ - ramp) return accelerationTime_ + (s - ramp) / peak_;
  return duration() - std::sqrt(2.0 * (distance_ - s) / acceleration_);
}

TimingLimits timingLimits(const robot::PlanningGroup& group, const robot::JointLimits& limits,
                          const TrajectoryOptions& options) {
  for (const auto& [name, scale] :
       {std::pair<const char*, double>{"velocity scale", options.velocityScale},
        {"acceleration scale", options.accelerationScale}})
    if (!(scale > 0.0 && scale <= 1.0))
      throw Error(ErrorKind::InvalidArgument, name,
                  "must be in (0, 1], not " + std::to_string(scale));
  TimingLimits scaled;
  scaled.velocity.resize(group.dof());
  scaled.acceleration.resize(group.dof());
  for (int i = 0; i < group.dof(); ++i) {
    const int j = group.jointIndices()[i];
    scaled.velocity[i] = limits.velocity[j] * options.velocityScale;
    scaled.acceleration[i] = limits.acceleration[j] * options.accelerationScale;
  }
  return scaled;
}

TimingLimits timingLimits(const collision::ArmWorld& world, const TrajectoryOptions& options) {
  return timingLimits(world.group(), robot::JointLimits::load(world.model(), world.planningFile()),
                      options);
}

namespace {

/// A waypoint this close (rad, Euclidean) to the previous point is the same point.
constexpr double kSamePoint = 1e-9;
/// Points closer in time (s) are one: times are written in whole nanoseconds.
constexpr double kMinPointGap = 1e-8;

/// One straight edge of the plan's path.
struct Edge {
  const Eigen::VectorXd* from = nullptr;
  const Eigen::VectorXd* to = nullptr;
  int move = 0;
  Segment segment = Segment::None;
  double length = 0.0;  ///< Euclidean, in joint space
  double start = 0.0;   ///< where it starts along its piece
  Eigen::VectorXd direction() const { return (*to - *from) / length; }
  double end() const { return start + length; }
};

/// Consecutive collinear edges, run from rest to rest.
struct Piece {
  std::vector<Edge> edges;
  RestToRest profile;
};

/// The plan's path cut into pieces (see the file comment), timed.
struct TimedPath {
  const Eigen::VectorXd* start = nullptr;  ///< the first waypoint; null for an empty plan
  std::vector<Piece> pieces;
  /// Per move, how many pieces come before its attach and before its detach.
  std::vector<std::array<std::size_t, 2>> events;
};

/// The fastest motion along `edges` (length `length`) within `limits`.
RestToRest fastest(const std::vector<Edge>& edges, double length, const TimingLimits& limits) {
  double speed = std::numeric_limits<double>::infinity();
  double acceleration = std::numeric_limits<double>::infinity();
  for (const Edge& e : edges) {
    const Eigen::VectorXd u = e.direction().cwiseAbs();
    for (int i = 0; i < u.size(); ++i) {
      if (!(u[i] > 0.0)) continue;
      if (limits.velocity[i] > 0.0) speed = std::min(speed, limits.velocity[i] / u[i]);
      acceleration = std::min(acceleration, limits.acceleration[i] / u[i]);
    }
  }
  return RestToRest(length, speed, acceleration);
}

/// `source` names the plan in messages.
TimedPath timedPath(const Plan& plan, const TimingLimits& limits, const std::string& source) {
  const Eigen::Index dof = limits.velocity.size();
  if (limits.acceleration.size() != dof || !(limits.acceleration.array() > 0.0).all())
    throw Error(ErrorKind::InvalidArgument, "timing limits",
                "needs as many acceleration limits as velocity limits, each > 0");
  TimedPath path;
  path.events.resize(plan.moves.size());
  std::vector<Edge> open;  // the piece being built
  const auto close = [&] {
    if (open.empty()) return;
    const RestToRest profile = fastest(open, open.back().end(), limits);
    path.pieces.push_back({std::move(open), profile});
    open.clear();
  };
  const Eigen::VectorXd* last = nullptr;
  for (std::size_t m = 0; m < plan.moves.size(); ++m) {
    const Move& move = plan.moves[m];
    for (const auto& [segment, waypoints] :
         {std::pair<Segment, const JointPath*>{Segment::TransitIn, &move.transitIn},
          {Segment::Transfer, &move.transfer},
          {Segment::TransitOut, &move.transitOut}}) {
      for (const Eigen::VectorXd& q : *waypoints) {
        if (q.size() != dof)
          throw Error(ErrorKind::Mismatch, source,
                      "move " + std::to_string(m) + " has a waypoint of " +
                          std::to_string(q.size()) + " values for " + std::to_string(dof) +
                          " joints");
        if (!last) {
          path.start = last = &q;
          continue;
        }
        Edge edge{last, &q, static_cast<int>(m), segment, (q - *last).norm(), 0.0};
        // An edge too short to give two distinct times, alone, adds nothing to the path.
        if (!(edge.length > kSamePoint) ||
            fastest({edge}, edge.length, limits).duration() < kMinPointGap)
          continue;
        if (!open.empty() &&
            (edge.direction() - open.back().direction()).norm() > kCollinearTolerance)
          close();
        edge.start = open.empty() ? 0.0 : open.back().end();
        open.push_back(edge);
        last = &q;
      }
      // The gripper acts at rest.
      if (segment == Segment::TransitOut) continue;
      close();
      path.events[m][segment == Segment::TransitIn ? 0 : 1] = path.pieces.size();
    }
  }
  close();
  return path;
}

}  // namespace

double planDuration(const Plan& plan, const TimingLimits& limits) {
  double duration = 0.0;
  for (const Piece& piece : timedPath(plan, limits, "plan").pieces)
    duration += piece.profile.duration();
  return duration;
}

JointTrajectory makeTrajectory(const collision::ArmWorld& setup, const world::Problem& problem,
                               const world::PlanFile& file, const TrajectoryOptions& options) {
  const robot::RobotModel& model = setup.model();
  const robot::PlanningGroup& group = setup.group();
  const robot::JointLimits jointLimits = robot::JointLimits::load(model, setup.planningFile());
  const TimingLimits limits = timingLimits(group, jointLimits, options);
  if (file.problemFingerprint != problem.fingerprint())
    throw Error(ErrorKind::Mismatch, file.source,
                "the plan is for another problem (fingerprint " + file.problemFingerprint +
                    ", the problem's is " + problem.fingerprint() + ")");
  JointTrajectory t;
  t.problemFile = file.problemFile;
  t.problemFingerprint = file.problemFingerprint;
  t.frameId = model.link(0).name;
  t.tcpLink = model.link(group.tipLink()).name;
  t.velocityScale = options.velocityScale;
  t.accelerationScale = options.accelerationScale;
  std::vector<bool> variable(model.joints().size(), false);
  t.velocityLimits.resize(model.variableCount());
  t.accelerationLimits.resize(model.variableCount());
  for (int v = 0; v < model.variableCount(); ++v) {
    const int j = model.variableJoints()[v];
    variable[j] = true;
    t.jointNames.push_back(model.joint(j).name);
    t.velocityLimits[v] = jointLimits.velocity[j];
    t.accelerationLimits[v] = jointLimits.acceleration[j];
  }
  for (std::size_t j = 0; j < model.joints().size(); ++j)
    if (!variable[j]) t.fixedJoints.push_back(model.joints()[j].name);

  std::vector<GraspEvent> events;  // attach and detach of every move, in order
  for (std::size_t m = 0; m < file.plan.moves.size(); ++m) {
    const Move& move = file.plan.moves[m];
    if (move.object < 0 || static_cast<std::size_t>(move.object) >= problem.objects.size())
      throw Error(ErrorKind::Mismatch, file.source,
                  "move " + std::to_string(m) + " moves object " + std::to_string(move.object) +
                      ", the problem has " + std::to_string(problem.objects.size()));
    const world::GraspSet& grasps = setup.graspSet(problem.objects[move.object].type);
    for (GraspId g : {move.grasp, move.placeGrasp})
      if (g < 0 || static_cast<std::size_t>(g) >= grasps.size())
        throw Error(ErrorKind::Mismatch, file.source,
                    "move " + std::to_string(m) + " has grasp " + std::to_string(g) +
                        ", its type has " + std::to_string(grasps.size()));
    const world::Grasp& grasp = grasps.grasp(move.grasp);
    const world::Grasp& placeGrasp = grasps.grasp(move.placeGrasp);
    const world::PlanFile::MoveRecord& ends = file.records[m];
    for (EventKind kind : {EventKind::Attach, EventKind::Detach}) {
      GraspEvent e;
      e.kind = kind;
      e.move = static_cast<int>(m);
      e.object = move.object;
      e.objectName = problem.objects[move.object].name;
      e.grasp = move.grasp;
      e.placeGrasp = move.placeGrasp;
      e.X_GO = validate::gripperToObject(grasp);
      e.X_WO = kind == EventKind::Attach
                   ? ends.X_WFrom
                   : validate::placedObjectPose(ends.X_WTo, grasp, placeGrasp);
      events.push_back(e);
    }
  }

  const TimedPath path = timedPath(file.plan, limits, file.source);
  if (!path.start) return t;
  // Velocities or accelerations of the group's joints as those of every joint (the others rest).
  const auto full = [&](const Eigen::VectorXd& values) {
    Eigen::VectorXd out = Eigen::VectorXd::Zero(model.variableCount());
    for (int i = 0; i < group.dof(); ++i)
      out[model.joint(group.jointIndices()[i]).variable] = values[i];
    return out;
  };
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.variableCount());
  t.points.push_back({group.fullConfiguration(*path.start), zero, zero, 0.0, 0, Segment::None});
  std::size_t nextEvent = 0;
  const auto addEvents = [&](std::size_t piecesBefore) {
    for (;
         nextEvent < events.size() &&
         path.events[events[nextEvent].move][events[nextEvent].kind == EventKind::Attach ? 0 : 1] ==
             piecesBefore;
         ++nextEvent) {
      GraspEvent& e = events[nextEvent];
      e.point = static_cast<int>(t.points.size()) - 1;
      e.time = t.points.back().time;
      t.events.push_back(e);
    }
  };
  addEvents(0);
  for (std::size_t p = 0; p < path.pieces.size(); ++p) {
    const Piece& piece = path.pieces[p];
    const RestToRest& profile = piece.profile;
    const double start = t.points.back().time;
    t.points.back().accelerations =
        full(profile.at(0.0).acceleration * piece.edges.front().direction());
    // The times points must be at: waypoints (edge ends, by index), then the phase switches (-1).
    std::vector<std::pair<double, int>> knots;
    for (std::size_t e = 0; e + 1 < piece.edges.size(); ++e)
      knots.emplace_back(profile.timeAt(piece.edges[e].end()), static_cast<int>(e));
    for (double switchTime : {profile.accelerationEnd(), profile.decelerationStart()})
      knots.emplace_back(switchTime, -1);
    std::sort(knots.begin(), knots.end());
    knots.emplace_back(profile.duration(), static_cast<int>(piece.edges.size()) - 1);
    std::size_t edge = 0;  // the edge the last point is on
    const auto addPoint = [&](double time, int endOf) {
      const RestToRest::State state = profile.at(time);
      if (endOf < 0)
        while (edge + 1 < piece.edges.size() && state.position > piece.edges[edge].end()) ++edge;
      else
        edge = static_cast<std::size_t>(endOf);
      const Edge& arriving = piece.edges[edge];
      Eigen::VectorXd q = *arriving.to;
      if (endOf < 0) {
        const double f = std::clamp((state.position - arriving.start) / arriving.length, 0.0, 1.0);
        q = *arriving.from + f * (*arriving.to - *arriving.from);
      }
      // At a waypoint the motion leaves along the next edge.
      const Edge& leaving =
          endOf >= 0 && edge + 1 < piece.edges.size() ? piece.edges[edge + 1] : arriving;
      const Eigen::VectorXd u = leaving.direction();
      t.points.push_back({group.fullConfiguration(q), full(state.speed * u),
                          full(state.acceleration * u), start + time, arriving.move,
                          arriving.segment});
      if (endOf >= 0 && edge + 1 < piece.edges.size()) ++edge;
    };
    double previous = 0.0;  // the time of the piece's last point so far
    for (const auto& [time, endOf] : knots) {
      const double gap = time - previous;
      const int intervals = static_cast<int>(std::ceil(gap / kMaxPointInterval - 1e-9));
      for (int k = 1; k < intervals; ++k) addPoint(previous + gap * k / intervals, -1);
      if (gap < kMinPointGap) {
        // Too close to the last point to be another: the knot takes its place, so that the
        // point leaves with the motion after the knot. The piece's start stays (the piece lasts
        // at least kMinPointGap, so its end is never that close to it) and only leaves so.
        if (previous == 0.0) {
          t.points.back().accelerations =
              full(profile.at(time).acceleration * piece.edges.front().direction());
          continue;
        }
        t.points.pop_back();
      }
      addPoint(time, endOf);
      previous = time;
    }
    addEvents(p + 1);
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
    points.push_back({{"positions", values(p.positions)},
                      {"velocities", values(p.velocities)},
                      {"accelerations", values(p.accelerations)},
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
      {"version", 2},
      {"problem", {{"file", t.problemFile}, {"fingerprint", t.problemFingerprint}}},
      {"header", {{"frame_id", t.frameId}}},
      {"joint_names", t.jointNames},
      {"fixed_joints", t.fixedJoints},
      {"velocity_limits", values(t.velocityLimits)},
      {"acceleration_limits", values(t.accelerationLimits)},
      {"velocity_scale", t.velocityScale},
      {"acceleration_scale", t.accelerationScale},
      {"time_parameterization", kTimeParameterization},
      {"tcp_link", t.tcpLink},
      {"points", points},
      {"events", events}};
  return world::jsonText(out, 1) + "\n";
}

std::string toCsv(const JointTrajectory& t) {
  std::ostringstream out;
  out << "time_from_start,move,segment,held_object";
  for (const char* suffix : {"", "_velocity", "_acceleration"})
    for (const std::string& name : t.jointNames) out << ',' << name << suffix;
  out << '\n';
  std::size_t e = 0;
  std::string held;
  char number[40];
  for (std::size_t i = 0; i < t.points.size(); ++i) {
    const TrajectoryPoint& p = t.points[i];
    std::snprintf(number, sizeof number, "%.9f", p.time);
    out << number << ',' << p.move << ',' << segmentName(p.segment) << ',' << held;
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
      point.time = static_cast<double>(p.at("time_from_start").at("sec").get<long long>()) +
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
