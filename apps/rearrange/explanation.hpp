#pragma once
// Why a monotone solver does or does not solve a problem: per object that must move, fmRS's
// query of Alg. 2 (its minimum-constraint-removal move from start to goal, the objects that stay
// put being obstacles) and which other moving objects' start and goal poses that move touches;
// then the constraint graph of those moves, its cycles and the move count they imply
// (primitives/move_reference.hpp). `rearrange explain` prints it,
// `rearrange view --explain` draws it.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "problem_environment.hpp"
#include "rearrange/primitives/fmrs.hpp"
#include "rearrange/primitives/move_reference.hpp"
#include "rearrange/world/json_text.hpp"

namespace rearrange::cli {

/// A start or goal pose of another object that an object's MCR move touches.
struct TouchedPose {
  ObjectId object = kInvalidId;  ///< the other object
  bool goal = false;             ///< its goal pose (else its start pose)
  PoseId pose = kInvalidId;
};

struct ObjectExplanation {
  ObjectId object = kInvalidId;
  MoveQuery query;        ///< fmRS's MCR query for it
  ObjectId blocker = -1;  ///< an object that stays put on its goal, or -1
  bool alone = false;     ///< it has a move from start to goal with no other object present
  MoveResult mcr;         ///< its MCR move (found false if none, or if a blocker stays)
  std::vector<TouchedPose> touches;
};

struct Explanation {
  std::vector<ObjectId> objects;  ///< the objects that must move
  std::vector<ObjectExplanation> perObject;
  std::size_t edges = 0;                      ///< edges of the constraint graph
  std::vector<std::vector<ObjectId>> cycles;  ///< its components of two or more objects
  bool allFound = true;                       ///< every object has an MCR move
  MoveReference reference;                    ///< the move count these moves imply
  bool monotone() const { return allFound && cycles.empty(); }
};

/// What an object's explanation says, e.g. `move touches ["c0@start"]` (names by `name`).
template <typename NameOf>
std::string explanationLine(const ObjectExplanation& e, const NameOf& name) {
  if (!e.alone) return "no move from start to goal even alone";
  if (e.blocker >= 0) return "its goal is occupied by '" + name(e.blocker) + "', which stays";
  if (!e.mcr.found) return "no move past the objects that stay put";
  if (e.touches.empty()) return "move touches nothing";
  nlohmann::json list = nlohmann::json::array();
  for (const TouchedPose& t : e.touches)
    list.push_back(name(t.object) + (t.goal ? "@goal" : "@start"));
  return "move touches " + world::jsonText(list);
}

inline Explanation explainProblem(const ProblemEnvironment& env) {
  const Instance& instance = env.instance;
  const StartConstraints constraints = startConstraints(*env.space, instance);
  Explanation out;
  out.objects = constraints.objects;
  const auto count = static_cast<ObjectId>(instance.objectCount());
  for (std::size_t i = 0; i < out.objects.size(); ++i) {
    ObjectExplanation e;
    e.object = out.objects[i];
    e.query = FMRS::mcrQuery(e.object, out.objects, instance.start, instance.goal);
    e.blocker = constraints.blockers[i];
    e.mcr = constraints.moves[i];
    e.alone = e.mcr.found;
    if (!e.alone) {
      MoveQuery empty = e.query;
      empty.hard.clear();
      empty.soft.clear();
      empty.strategy = mcr::Strategy::Feasible;
      e.alone = env.space->findMove(empty, Termination::never()).found;
    }
    if (e.mcr.found)
      for (PoseId pose : e.mcr.labels)
        for (ObjectId other = 0; other < count; ++other) {
          if (other == e.object) continue;
          if (instance.start[other] == pose) e.touches.push_back({other, false, pose});
          if (instance.goal[other] == pose) e.touches.push_back({other, true, pose});
        }
    out.perObject.push_back(std::move(e));
  }
  out.allFound = constraints.allFound();
  out.edges = constraints.graph.edges().size();
  for (const std::vector<ObjectId>& component : constraints.graph.components())
    if (component.size() >= 2) out.cycles.push_back(component);
  out.reference = moveReference(constraints);
  return out;
}

}  // namespace rearrange::cli
