// `rearrange explain PROBLEM.json`: why a monotone solver does or does not solve a problem. For
// every object that must move it answers, on the problem's environment, with fmRS's query of
// Alg. 2: its minimum-constraint-removal move from start to goal, the objects that stay put being
// obstacles, and which other moving objects' start and goal poses that move touches; if there is
// none, whether the object could move with no other object present. Then the constraint graph of
// those moves and its strongly connected components: a component of two or more objects is a
// cycle no monotone order breaks. The last line of stdout is one JSON object; its "acyclic" is
// true iff every object has a move and the graph has no cycle (fmRS then solves the problem in
// one pass). Exit codes: 0 acyclic, 1 not, 2 bad input.

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "problem_environment.hpp"
#include "rearrange/primitives/constraint_graph.hpp"
#include "rearrange/primitives/fmrs.hpp"

namespace rearrange::cli {
namespace {

int run(const ProblemArguments& o) {
  const ProblemEnvironment env = loadProblemEnvironment(o);
  const Instance& instance = env.instance;
  const std::vector<ObjectId> objects = instance.start.differingObjects(instance.goal);
  const auto name = [&](ObjectId object) { return env.problem.objects[object].name; };
  const auto shown = [&](ObjectId object) { return printable(name(object)); };

  // A move needs a grasp of one class joined to the roadmap at both ends.
  const auto graspKinds = [&](PoseId pose) {
    return nlohmann::json{{"top", env.space->graspCount(pose, world::GraspKind::Top)},
                          {"side", env.space->graspCount(pose, world::GraspKind::Side)}};
  };
  std::vector<std::vector<PoseId>> labels(objects.size());
  nlohmann::json report = nlohmann::json::array();
  bool allFound = true;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const ObjectId object = objects[i];
    const MoveQuery query = FMRS::mcrQuery(object, objects, instance.start, instance.goal);
    ObjectId blocker = -1;  // an object that stays put on the goal (fmRS's target check)
    for (ObjectId other = 0; other < static_cast<ObjectId>(instance.objectCount()); ++other)
      if (other != object && instance.goal[other] == instance.start[other] &&
          env.space->posesOverlap(query.to, instance.start[other]))
        blocker = other;
    const MoveResult mcr = blocker < 0
                               ? env.space->mcrMove(query, McrMode::Greedy, Termination::never())
                               : MoveResult{};
    bool alone = mcr.found;
    if (!alone) {
      MoveQuery empty = query;
      empty.hard.clear();
      empty.soft.clear();
      alone = env.space->feasibleMove(empty, Termination::never()).found;
    }
    allFound = allFound && mcr.found;
    nlohmann::json touches = nlohmann::json::array();
    if (mcr.found) {
      labels[i] = mcr.labels;
      for (PoseId pose : mcr.labels)
        for (ObjectId other = 0; other < static_cast<ObjectId>(instance.objectCount()); ++other) {
          if (other == object) continue;
          if (instance.start[other] == pose) touches.push_back(name(other) + "@start");
          if (instance.goal[other] == pose) touches.push_back(name(other) + "@goal");
        }
    }
    std::cout << shown(object) << ": "
              << (!alone         ? "no move from start to goal even alone"
                  : blocker >= 0 ? "its goal is occupied by '" + shown(blocker) + "', which stays"
                  : mcr.found    ? "move touches " +
                                    (touches.empty() ? std::string("nothing") : touches.dump())
                              : "no move past the objects that stay put")
              << '\n';
    report.push_back(
        {{"object", name(object)},
         {"move_alone", alone},
         {"mcr_found", mcr.found},
         {"goal_occupied_by", blocker < 0 ? nlohmann::json() : nlohmann::json(name(blocker))},
         {"touches", touches},
         {"grasp", mcr.found ? mcr.move.grasp : -1},
         {"place_grasp", mcr.found ? mcr.move.placeGrasp : -1},
         {"grasps_at_start", graspKinds(query.from)},
         {"grasps_at_goal", graspKinds(query.to)},
         {"nodes_expanded", mcr.counters.nodesExpanded}});
  }

  const ConstraintGraph graph =
      ConstraintGraph::fromLabels(objects, labels, instance.start, instance.goal);
  nlohmann::json cycles = nlohmann::json::array();
  for (const std::vector<ObjectId>& component : graph.components()) {
    if (component.size() < 2) continue;
    nlohmann::json names = nlohmann::json::array();
    for (ObjectId object : component) names.push_back(name(object));
    std::cout << "cycle: " << names.dump() << '\n';
    cycles.push_back(names);
  }
  const bool monotone = allFound && cycles.empty();
  std::cout << (monotone ? "the constraint graph is acyclic: fmRS solves this in one pass"
                         : "fmRS cannot order these moves in one pass")
            << '\n';
  std::cout << nlohmann::json{{"problem", o.problem},
                              {"objects", report},
                              {"cycles", cycles},
                              {"edges", graph.edges().size()},
                              {"acyclic", monotone}}
                   .dump()
            << std::endl;
  return monotone ? 0 : 1;
}

const CommandRegistrar registrar([](CLI::App& app) -> std::function<int()> {
  auto options = std::make_shared<ProblemArguments>();
  CLI::App* sub = app.add_subcommand(
      "explain",
      "Per object: its move from start to goal and the objects it touches; the constraint "
      "graph's cycles (exit 0 acyclic, 1 not)");
  options->addTo(*sub);
  return [options] { return run(*options); };
});

}  // namespace
}  // namespace rearrange::cli
