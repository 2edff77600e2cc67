// PlanarSpace::checkPlan (space/planar_space.hpp): replays a plan without the roadmap or the
// label cache, sampling every segment densely against the world, the obstacles and the resting
// discs.

#include <cmath>
#include <string>

#include "planar_geometry.hpp"
#include "rearrange/space/planar_space.hpp"

namespace rearrange {

using namespace planar;

std::optional<std::string> PlanarSpace::checkPlan(const Instance& instance,
                                                  const Plan& plan) const {
  const std::size_t k = instance.objectCount();
  if (instance.start.size() != k || instance.goal.size() != k)
    return "instance: start and goal must have one pose per object";
  for (ObjectId o = 0; o < static_cast<ObjectId>(k); ++o)
    for (PoseId p : {instance.start[o], instance.goal[o]}) {
      if (p < 0 || static_cast<std::size_t>(p) >= poseCount())
        return "instance: object " + std::to_string(o) + " at pose " + std::to_string(p) +
               " out of range";
      if (scene_.poses[p].type != instance.objectTypes[o])
        return "instance: object " + std::to_string(o) + " at pose " + std::to_string(p) +
               " of another type";
    }
  if (!validArrangement(instance.start))
    return "instance: objects overlap in the start arrangement";

  const double rg = scene_.options.gripperRadius;
  const double step =
      std::min(rg, *std::min_element(scene_.typeRadii.begin(), scene_.typeRadii.end())) / 4.0;
  constexpr double tol = 1e-9;
  constexpr double joinTol = 1e-6;
  Arrangement current = instance.start;

  // The first violation of a disc of radius r at c against the world, obstacles and the
  // resting objects (all but `except`).
  auto discViolation = [&](const Vec2& c, double r, ObjectId except,
                           const char* what) -> std::optional<std::string> {
    if (!discInside(c, r - tol, scene_.bounds))
      return std::string(what) + " at " + describe(c) + " leaves the world";
    for (std::size_t i = 0; i < scene_.obstacles.size(); ++i)
      if (pointRectDistance(c, scene_.obstacles[i]) < r - tol)
        return std::string(what) + " at " + describe(c) + " hits obstacle " + std::to_string(i);
    for (ObjectId o = 0; o < static_cast<ObjectId>(k); ++o) {
      if (o == except) continue;
      const PlanarPose& p = scene_.poses[current[o]];
      if ((c - poseCentre(p)).norm() < r + scene_.typeRadii[p.type] - tol)
        return std::string(what) + " at " + describe(c) + " hits object " + std::to_string(o) +
               " at pose " + std::to_string(current[o]);
    }
    return std::nullopt;
  };

  Vec2 arm = scene_.home;  // where the next transit-in starts (core/plan.hpp)
  for (std::size_t m = 0; m < plan.moves.size(); ++m) {
    const Move& move = plan.moves[m];
    const std::string at = "move " + std::to_string(m) + ": ";
    if (move.object < 0 || static_cast<std::size_t>(move.object) >= k)
      return at + "object " + std::to_string(move.object) + " out of range";
    if (current[move.object] != move.from)
      return at + "object " + std::to_string(move.object) + " is at pose " +
             std::to_string(current[move.object]) + ", not at " + std::to_string(move.from);
    if (move.to < 0 || static_cast<std::size_t>(move.to) >= poseCount())
      return at + "target pose " + std::to_string(move.to) + " out of range";
    const TypeId type = instance.objectTypes[move.object];
    if (scene_.poses[move.to].type != type) return at + "target pose of another type";
    if (move.grasp < 0 || move.grasp >= scene_.options.grasps)
      return at + "grasp " + std::to_string(move.grasp) + " out of range";
    if (move.placeGrasp != move.grasp)
      return at + "placed with grasp " + std::to_string(move.placeGrasp) + ", picked with " +
             std::to_string(move.grasp) + " (planar grasps hold the object in different places)";
    const Vec2 offset = graspOffset(type, move.grasp);
    const Vec2 qFrom = poseCentre(scene_.poses[move.from]) + offset;
    const Vec2 qTo = poseCentre(scene_.poses[move.to]) + offset;

    struct Segment {
      const JointPath* path;
      const char* name;
      Vec2 start, end;
      bool holding;
    };
    // Only the last transit-out must end at home.
    const bool last = m + 1 == plan.moves.size();
    const Segment segments[3] = {{&move.transitIn, "transit-in", arm, qFrom, false},
                                 {&move.transfer, "transfer", qFrom, qTo, true},
                                 {&move.transitOut, "transit-out", qTo, scene_.home, false}};
    for (const Segment& s : segments) {
      const JointPath& path = *s.path;
      const std::string where = at + s.name + ": ";
      if (path.empty()) return where + "no waypoint";
      for (const Eigen::VectorXd& q : path)
        if (q.size() != 2 || !q.allFinite()) return where + "waypoints must be finite 2-vectors";
      if ((toVec2(path.front()) - s.start).norm() > joinTol)
        return where + "starts at " + describe(toVec2(path.front())) + ", not at " +
               describe(s.start);
      if (!(s.path == &move.transitOut && !last) && (toVec2(path.back()) - s.end).norm() > joinTol)
        return where + "ends at " + describe(toVec2(path.back())) + ", not at " + describe(s.end);
      const ObjectId except = s.holding ? move.object : kInvalidId;
      for (std::size_t i = 0; i < path.size(); ++i) {
        const Vec2 a = toVec2(path[i]);
        const Vec2 b = i + 1 < path.size() ? toVec2(path[i + 1]) : a;
        const int samples = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
        for (int j = 0; j <= samples; ++j) {
          const Vec2 c = a + (b - a) * (static_cast<double>(j) / samples);
          if (auto v = discViolation(c, rg, except, "the gripper")) return where + *v;
          if (s.holding)
            if (auto v = discViolation(c - offset, radius(type), except, "the held object"))
              return where + *v;
        }
      }
      if (s.holding) current[move.object] = move.to;
    }
    arm = toVec2(move.transitOut.back());
  }
  for (ObjectId o = 0; o < static_cast<ObjectId>(k); ++o)
    if (current[o] != instance.goal[o])
      return "object " + std::to_string(o) + " ends at pose " + std::to_string(current[o]) +
             ", its goal is " + std::to_string(instance.goal[o]);
  return std::nullopt;
}

}  // namespace rearrange
