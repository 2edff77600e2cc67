// The timing of a plan (trajectory/joint_trajectory.hpp): straight pieces, corner blends and
// their time parameterisation; the trajectory's files are in trajectory_files.cpp.

#include "rearrange/trajectory/joint_trajectory.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <tuple>
#include <utility>

#include "rearrange/core/error.hpp"
#include "rearrange/validate/object_motion.hpp"

namespace rearrange::trajectory {

using validate::Segment;

Trapezoid::Trapezoid(double distance, double maxSpeed, double maxAcceleration, double entrySpeed,
                     double exitSpeed)
    : distance_(distance), acceleration_(maxAcceleration), entry_(entrySpeed), exit_(exitSpeed) {
  // Relative slack for speeds that a forward-backward pass computed with rounding.
  constexpr double kSlack = 1e-9;
  const double reach = 2.0 * maxAcceleration * distance;
  if (!(distance >= 0.0 && std::isfinite(distance) && maxSpeed > 0.0 && maxAcceleration > 0.0 &&
        std::isfinite(maxAcceleration) && entrySpeed >= 0.0 && exitSpeed >= 0.0 &&
        entrySpeed <= maxSpeed * (1.0 + kSlack) && exitSpeed <= maxSpeed * (1.0 + kSlack) &&
        std::abs(exitSpeed * exitSpeed - entrySpeed * entrySpeed) <=
            reach * (1.0 + kSlack) +
                kSlack * std::max(entrySpeed, exitSpeed) * std::max(entrySpeed, exitSpeed)))
    throw Error(ErrorKind::InvalidArgument, "speed profile",
                "needs a finite distance >= 0, a speed limit > 0, a finite acceleration limit "
                "> 0 and entry and exit speeds within the speed limit that the acceleration "
                "limit can join over the distance, not " +
                    std::to_string(distance) + ", " + std::to_string(maxSpeed) + ", " +
                    std::to_string(maxAcceleration) + ", " + std::to_string(entrySpeed) + ", " +
                    std::to_string(exitSpeed));
  // The speed where accelerating from the entry meets decelerating to the exit, capped; never
  // below either end (rounding).
  const double meet = std::sqrt(0.5 * (reach + entrySpeed * entrySpeed + exitSpeed * exitSpeed));
  peak_ = std::max({std::min(maxSpeed, meet), entrySpeed, exitSpeed});
  accelerationTime_ = (peak_ - entrySpeed) / maxAcceleration;
  decelerationTime_ = (peak_ - exitSpeed) / maxAcceleration;
  const double ramps = 0.5 * (peak_ + entrySpeed) * accelerationTime_ +
                       0.5 * (peak_ + exitSpeed) * decelerationTime_;
  // The max() keeps rounding from making a cruise of zero length negative.
  if (peak_ > 0.0) cruiseTime_ = std::max(0.0, (distance - ramps) / peak_);
}

Trapezoid::State Trapezoid::at(double t) const {
  const double end = duration();
  if (!(t < end)) return {distance_, exit_, 0.0};
  if (t < accelerationTime_)
    return {entry_ * t + 0.5 * acceleration_ * t * t, entry_ + acceleration_ * t, acceleration_};
  if (t < decelerationStart())
    return {0.5 * (entry_ + peak_) * accelerationTime_ + peak_ * (t - accelerationTime_), peak_,
            0.0};
  const double left = end - t;  // measured from the end, so that the end is reached exactly
  return {distance_ - exit_ * left - 0.5 * acceleration_ * left * left,
          exit_ + acceleration_ * left, -acceleration_};
}

double Trapezoid::timeAt(double s) const {
  s = std::clamp(s, 0.0, distance_);
  // The time to cover `d` from speed v0 at acceleration a, in the form without cancellation.
  const auto ramp = [&](double d, double v0) {
    const double v1 = std::sqrt(v0 * v0 + 2.0 * acceleration_ * d);
    return v0 + v1 > 0.0 ? 2.0 * d / (v0 + v1) : 0.0;
  };
  const double rise = 0.5 * (entry_ + peak_) * accelerationTime_;
  const double fall = 0.5 * (exit_ + peak_) * decelerationTime_;
  if (s <= rise) return ramp(s, entry_);
  if (s <= distance_ - fall) return accelerationTime_ + (s - rise) / peak_;
  return duration() - ramp(distance_ - s, exit_);
}

CornerBlend CornerBlend::at(const Eigen::VectorXd& previous, const Eigen::VectorXd& corner,
                            const Eigen::VectorXd& next, double deviation) {
  CornerBlend b;
  const Eigen::VectorXd in = corner - previous, out = next - corner;
  const double inLength = in.norm(), outLength = out.norm();
  if (!(deviation > 0.0 && inLength > 0.0 && outLength > 0.0)) return b;
  const Eigen::VectorXd u0 = in / inLength, u1 = out / outLength;
  // The angle from both the difference and the sum: accurate near 0 and near pi alike.
  const double angle = 2.0 * std::atan2((u1 - u0).norm(), (u1 + u0).norm());
  const Eigen::VectorXd across = u1 - u0.dot(u1) * u0;
  if (!(angle > kCollinearTolerance && std::tan(0.5 * angle) < 1e12 && across.norm() > 0.0))
    return b;
  b.angle = angle;
  // sin(a/2) / (1 - cos(a/2)) = 1 / tan(a/4).
  b.length = std::min({0.5 * inLength, 0.5 * outLength, deviation / std::tan(0.25 * angle)});
  b.radius = b.length / std::tan(0.5 * angle);
  if (!(b.radius > 0.0)) return CornerBlend();  // a deviation too small to be represented
  b.x = u0;
  b.y = across.normalized();
  b.center = corner - b.length * b.x + b.radius * b.y;
  return b;
}

Eigen::VectorXd CornerBlend::position(double theta) const {
  return center + radius * (std::sin(theta) * x - std::cos(theta) * y);
}

Eigen::VectorXd CornerBlend::tangent(double theta) const {
  return std::cos(theta) * x + std::sin(theta) * y;
}

Eigen::VectorXd CornerBlend::normal(double theta) const {
  return std::cos(theta) * y - std::sin(theta) * x;
}

double CornerBlend::stepAngle() const {
  // The parabola q + v t + a t^2 / 2 from a point of the arc strays from it by at most
  // radius phi^3 / 6 over an angle phi.
  return std::min(kBlendStepAngle, std::cbrt(6.0 * kBlendTolerance / radius));
}

double CornerBlend::maxSpeed(const TimingLimits& limits) const {
  // Between points the parabola's velocity is v (tangent + psi normal), psi <= phi, whose
  // joint components are at most v sqrt(1 + phi^2) w_i.
  const double phi = stepAngle();
  const double stretch = std::sqrt(1.0 + phi * phi);
  double speed = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double w = std::hypot(x[i], y[i]);
    if (!(w > 0.0)) continue;
    if (limits.velocity[i] > 0.0) speed = std::min(speed, limits.velocity[i] / (stretch * w));
    speed = std::min(speed, std::sqrt(limits.acceleration[i] * radius / w));
  }
  return speed;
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

TimingLimits timingLimits(const arm::ArmWorld& world, const TrajectoryOptions& options) {
  return timingLimits(world.group(), world.jointLimits(), options);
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
  double length = 0.0;  ///< Euclidean, in joint space
  double start = 0.0;   ///< where it starts along its piece
  int move = 0;         ///< the plan's move and segment it belongs to
  Segment segment = Segment::None;
  Eigen::VectorXd direction() const { return (*to - *from) / length; }
  double end() const { return start + length; }
};

/// Consecutive collinear edges: a straight part between the blends at its ends.
struct Piece {
  std::vector<Edge> edges;
  double maxSpeed = 0.0, maxAcceleration = 0.0;  ///< along the path, within the limits
  double offset = 0.0;  ///< where the straight part starts: the length of the blend before it
  Trapezoid profile{0.0, 1.0, 1.0};  ///< over the straight part
  CornerBlend blend;                 ///< at the corner after the piece; empty: a stop
  double blendSpeed = 0.0;           ///< through `blend`, and the profile's exit speed
  double length() const { return edges.back().end(); }
  double straight() const { return std::max(0.0, length() - offset - blend.length); }
};

/// The pieces from one rest to the next: a segment, or a transit-out and the next transit-in.
struct Stretch {
  std::vector<Piece> pieces;
  double duration() const {
    double d = 0.0;
    for (const Piece& p : pieces)
      d += p.profile.duration() + (p.blend.empty() ? 0.0 : p.blend.arcLength() / p.blendSpeed);
    return d;
  }
};

/// The plan's path cut into stretches and pieces, blended and timed (see the file comment).
struct TimedPath {
  const Eigen::VectorXd* start = nullptr;  ///< the first waypoint; null for an empty plan
  std::vector<Stretch> stretches;
  /// Per move, how many stretches come before its attach and before its detach.
  std::vector<std::array<std::size_t, 2>> events;
  double duration() const {
    double d = 0.0;
    for (const Stretch& stretch : stretches) d += stretch.duration();
    return d;
  }
};

/// The speed and acceleration limits along `edges` within `limits`: min_i v_i / |u_i|,
/// min_i a_i / |u_i|.
std::pair<double, double> pathLimits(const std::vector<Edge>& edges, const TimingLimits& limits) {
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
  return {speed, acceleration};
}

/// Blends the corners of `stretch` and times it: the arcs' speed limits, then the forward and
/// the backward pass, then each straight part's profile between the speeds at its ends.
void timeStretch(Stretch& stretch, const TimingLimits& limits, double deviation) {
  std::vector<Piece>& pieces = stretch.pieces;
  for (std::size_t j = 0; j + 1 < pieces.size(); ++j) {
    Piece& p = pieces[j];
    p.blend = CornerBlend::at(*p.edges.front().from, *p.edges.back().to,
                              *pieces[j + 1].edges.back().to, deviation);
    p.blendSpeed = p.blend.empty()
                       ? 0.0
                       : std::min({p.blend.maxSpeed(limits), p.maxSpeed, pieces[j + 1].maxSpeed});
    pieces[j + 1].offset = p.blend.length;
  }
  // Each straight part reaches at most sqrt(v^2 + 2 A L) from the speed at either end.
  const auto reach = [](const Piece& p, double speed) {
    return std::sqrt(speed * speed + 2.0 * p.maxAcceleration * p.straight());
  };
  double entry = 0.0;
  for (Piece& p : pieces) entry = p.blendSpeed = std::min(p.blendSpeed, reach(p, entry));
  for (std::size_t j = pieces.size() - 1; j > 0; --j)
    pieces[j - 1].blendSpeed =
        std::min(pieces[j - 1].blendSpeed, reach(pieces[j], pieces[j].blendSpeed));
  entry = 0.0;
  for (Piece& p : pieces) {
    p.profile = Trapezoid(p.straight(), p.maxSpeed, p.maxAcceleration, entry, p.blendSpeed);
    entry = p.blendSpeed;
  }
}

/// `source` names the plan in messages.
TimedPath timedPath(const Plan& plan, const TimingLimits& limits, double deviation,
                    const std::vector<int>& unblendedMoves, const std::string& source) {
  const Eigen::Index dof = limits.velocity.size();
  if (limits.acceleration.size() != dof || !(limits.acceleration.array() > 0.0).all())
    throw Error(ErrorKind::InvalidArgument, "timing limits",
                "needs as many acceleration limits as velocity limits, each > 0");
  if (!(deviation >= 0.0 && std::isfinite(deviation)))
    throw Error(ErrorKind::InvalidArgument, "blend deviation",
                "must be a finite number of radians >= 0, not " + std::to_string(deviation));
  TimedPath path;
  path.events.resize(plan.moves.size());
  Stretch stretch;         // the stretch being built
  std::vector<Edge> open;  // its piece being built
  const auto closePiece = [&] {
    if (open.empty()) return;
    Piece piece;
    std::tie(piece.maxSpeed, piece.maxAcceleration) = pathLimits(open, limits);
    piece.edges = std::move(open);
    stretch.pieces.push_back(std::move(piece));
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
        Edge edge{last, &q, (q - *last).norm(), 0.0, static_cast<int>(m), segment};
        // An edge too short to give two distinct times, alone, adds nothing to the path. (Twice
        // the gap: a stretch's first half-edge from rest then lasts at least kMinPointGap.)
        if (!(edge.length > kSamePoint)) continue;
        const auto [speed, acceleration] = pathLimits({edge}, limits);
        if (Trapezoid(edge.length, speed, acceleration).duration() < 2.0 * kMinPointGap) continue;
        if (!open.empty() &&
            (edge.direction() - open.back().direction()).norm() > kCollinearTolerance)
          closePiece();
        edge.start = open.empty() ? 0.0 : open.back().end();
        open.push_back(edge);
        last = &q;
      }
      // The arm rests at attach, at detach and at the plan's end; from one move's place to the
      // next pick it passes home (or the corner of the joined transits) without stopping.
      if (segment == Segment::TransitOut && m + 1 < plan.moves.size()) continue;
      closePiece();
      if (!stretch.pieces.empty()) {
        bool unblended = false;
        for (const Piece& piece : stretch.pieces)
          for (const Edge& e : piece.edges)
            unblended = unblended || std::find(unblendedMoves.begin(), unblendedMoves.end(),
                                               e.move) != unblendedMoves.end();
        timeStretch(stretch, limits, unblended ? 0.0 : deviation);
        path.stretches.push_back(std::move(stretch));
        stretch.pieces.clear();
      }
      if (segment != Segment::TransitOut)
        path.events[m][segment == Segment::TransitIn ? 0 : 1] = path.stretches.size();
    }
  }
  return path;
}

}  // namespace

double planDuration(const Plan& plan, const TimingLimits& limits, double blendDeviation) {
  return timedPath(plan, limits, blendDeviation, {}, "plan").duration();
}

JointTrajectory makeTrajectory(const arm::ArmWorld& armWorld, const world::Problem& problem,
                               const world::PlanFile& file, const TrajectoryOptions& options) {
  const robot::RobotModel& model = armWorld.model();
  const robot::PlanningGroup& group = armWorld.group();
  const robot::JointLimits& jointLimits = armWorld.jointLimits();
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
  t.blendDeviation = options.blendDeviation;
  t.unblendedMoves = options.unblendedMoves;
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
    const world::GraspSet& grasps = armWorld.graspSet(problem.objects[move.object].type);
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

  const TimedPath path =
      timedPath(file.plan, limits, options.blendDeviation, options.unblendedMoves, file.source);
  if (!path.start) return t;
  if (options.maxValues > 0) {
    // Consecutive points are at most kMaxPointInterval apart: the duration alone bounds them.
    const double duration = path.duration();
    const double points = duration / kMaxPointInterval;
    if (!(points * model.variableCount() <= options.maxValues))
      throw Error(ErrorKind::InvalidArgument, file.source,
                  "its trajectory takes " + std::to_string(duration) + " s, at least " +
                      std::to_string(static_cast<std::uint64_t>(std::min(points, 1e18))) +
                      " points of " + std::to_string(model.variableCount()) +
                      " joints, more than the " +
                      std::to_string(static_cast<std::uint64_t>(options.maxValues)) +
                      " values it may hold");
  }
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
  const auto addEvents = [&](std::size_t stretchesBefore) {
    for (;
         nextEvent < events.size() &&
         path.events[events[nextEvent].move][events[nextEvent].kind == EventKind::Attach ? 0 : 1] ==
             stretchesBefore;
         ++nextEvent) {
      GraspEvent& e = events[nextEvent];
      e.point = static_cast<int>(t.points.size()) - 1;
      e.time = t.points.back().time;
      t.events.push_back(e);
    }
  };
  addEvents(0);
  for (std::size_t k = 0; k < path.stretches.size(); ++k) {
    const Stretch& stretch = path.stretches[k];
    std::size_t rest = t.points.size() - 1;  // the last point at rest: a waypoint, kept exactly
    // A point arriving along edge `on`; one closer in time than kMinPointGap to the last takes
    // its place, except a point at rest (where events are), which then only leaves with its
    // motion.
    const auto add = [&](const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                         const Eigen::VectorXd& a, double time, const Edge& on) {
      if (time - t.points.back().time < kMinPointGap) {
        if (t.points.size() - 1 == rest) {
          t.points.back().accelerations = full(a);
          return;
        }
        t.points.pop_back();
      }
      t.points.push_back({group.fullConfiguration(q), full(v), full(a), time, on.move, on.segment});
    };
    // The motion leaving the last point is that of the phase starting there.
    const auto leave = [&](const Eigen::VectorXd& v, const Eigen::VectorXd& a) {
      t.points.back().velocities = full(v);
      t.points.back().accelerations = full(a);
    };
    double clock = t.points.back().time;  // when the current phase starts
    for (const Piece& piece : stretch.pieces) {
      const Trapezoid& profile = piece.profile;
      std::size_t edge = 0;  // the edge the last point is on
      // The state at `time` of the straight part and the edge it arrives by; endOf >= 0 at the
      // end of that edge.
      const auto straightPoint = [&](double time, int endOf) {
        const Trapezoid::State state = profile.at(time);
        const double s = piece.offset + state.position;
        if (endOf >= 0)
          edge = static_cast<std::size_t>(endOf);
        else
          while (edge + 1 < piece.edges.size() && s > piece.edges[edge].end()) ++edge;
        const Edge* on = &piece.edges[edge];
        Eigen::VectorXd q = *on->to;
        if (endOf < 0) {
          const double f = std::clamp((s - on->start) / on->length, 0.0, 1.0);
          q = *on->from + f * (*on->to - *on->from);
        }
        // At a waypoint the motion leaves along the next edge.
        if (endOf >= 0 && edge + 1 < piece.edges.size()) ++edge;
        const Eigen::VectorXd u = piece.edges[edge].direction();
        return std::tuple<Eigen::VectorXd, Eigen::VectorXd, Eigen::VectorXd, const Edge*>{
            q, state.speed * u, state.acceleration * u, on};
      };
      {
        const auto [q, v, a, on] = straightPoint(0.0, -1);
        leave(v, a);
      }
      // The times points must be at: waypoints passed (edge ends, by index), then the phase
      // switches (-1), then the straight part's end (a waypoint at a stop).
      std::vector<std::pair<double, int>> knots;
      const double end = piece.offset + piece.straight();
      for (std::size_t e = 0; e + 1 < piece.edges.size(); ++e)
        if (piece.edges[e].end() > piece.offset && piece.edges[e].end() < end)
          knots.emplace_back(profile.timeAt(piece.edges[e].end() - piece.offset),
                             static_cast<int>(e));
      for (double switchTime : {profile.accelerationEnd(), profile.decelerationStart()})
        if (switchTime > 0.0 && switchTime < profile.duration()) knots.emplace_back(switchTime, -1);
      std::sort(knots.begin(), knots.end());
      knots.emplace_back(profile.duration(),
                         piece.blend.empty() ? static_cast<int>(piece.edges.size()) - 1 : -1);
      double previous = 0.0;  // the time of the straight part's last point so far
      for (const auto& [time, endOf] : knots) {
        const double gap = time - previous;
        const int intervals = static_cast<int>(std::ceil(gap / kMaxPointInterval - 1e-9));
        for (int i = 1; i < intervals; ++i) {
          const double at = previous + gap * i / intervals;
          const auto [q, v, a, on] = straightPoint(at, -1);
          add(q, v, a, clock + at, *on);
        }
        const auto [q, v, a, on] = straightPoint(time, endOf);
        add(q, v, a, clock + time, *on);
        previous = time;
      }
      clock += profile.duration();
      if (piece.blend.empty()) {
        rest = t.points.size() - 1;
        continue;
      }
      // The arc at constant speed, its points at most stepAngle() and kMaxPointInterval apart.
      const CornerBlend& b = piece.blend;
      const double speed = piece.blendSpeed, duration = b.arcLength() / speed;
      const double centripetal = speed * speed / b.radius;
      leave(speed * b.tangent(0.0), centripetal * b.normal(0.0));
      const int steps = static_cast<int>(std::max(std::ceil(b.angle / b.stepAngle() - 1e-9),
                                                  std::ceil(duration / kMaxPointInterval - 1e-9)));
      for (int i = 1; i <= steps; ++i) {
        const double theta = b.angle * i / steps;
        add(b.position(theta), speed * b.tangent(theta), centripetal * b.normal(theta),
            clock + duration * i / steps, piece.edges.back());
      }
      clock += duration;
    }
    addEvents(k + 1);
  }
  return t;
}

ValidTrajectory makeValidTrajectory(
    const arm::ArmWorld& armWorld, const validate::PlanValidator& validator,
    const world::Problem& problem, const world::PlanFile& file, TrajectoryOptions options,
    const std::function<void(int move, const std::string& violation)>& note) {
  ValidTrajectory out;
  const validate::ValidationReport report = validator.validate(problem, file);
  if (!report.valid()) {
    out.planInvalid = true;
    out.violation = report.violation->message();
    return out;
  }
  for (;;) {
    JointTrajectory t = makeTrajectory(armWorld, problem, file, options);
    if (options.beforeValidation) options.beforeValidation(t);
    const validate::ValidationReport written =
        validator.validate(problem, toPlanFile(t, armWorld.group()));
    if (written.valid()) {
      out.trajectory = std::move(t);
      return out;
    }
    // Only a move's blends leave the validated path: the move is timed again without them.
    // Anything else (a move already without blends, the goal) is not the blends' doing.
    const int move = written.violation->move;
    const std::vector<int>& unblended = options.unblendedMoves;
    if (options.blendDeviation == 0.0 || move < 0 ||
        std::find(unblended.begin(), unblended.end(), move) != unblended.end()) {
      out.violation = written.violation->message();
      return out;
    }
    out.blendViolations.push_back(written.violation->message());
    if (note) note(move, out.blendViolations.back());
    options.unblendedMoves.push_back(move);
  }
}

}  // namespace rearrange::trajectory
