// `rearrange explain PROBLEM.json`: why a monotone solver does or does not solve a problem. For
// every object that must move it answers, on the problem's environment, with fmRS's query of
// Alg. 2: its minimum-constraint-removal move from start to goal, the objects that stay put being
// obstacles, and which other moving objects' start and goal poses that move touches; if there is
// none, whether the object could move with no other object present. Then the constraint graph of
// those moves and its strongly connected components: a component of two or more objects is a
// cycle no monotone order breaks. The last line of stdout is one JSON object; its "acyclic" is
// true iff every object has a move and the graph has no cycle (fmRS then solves the problem in
// one pass); "moves_reference" is the objects to move plus a minimum feedback vertex set of the
// graph ("buffered"), the fewest moves of a plan made of these moves
// (primitives/move_reference.hpp). Exit codes: 0 acyclic, 1 not, 2 bad input.

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "explanation.hpp"
#include "rearrange/world/json_text.hpp"

namespace rearrange::cli {
namespace {

int run(const ProblemArguments& o) {
  const ProblemEnvironment env = loadProblemEnvironment(o);
  const Explanation explanation = explainProblem(env);
  keepComputedLabels(env);
  const auto name = [&](ObjectId object) { return env.problem.objects[object].name; };
  const auto shown = [&](ObjectId object) { return printable(name(object)); };

  // A move needs a grasp of one class joined to the roadmap at both ends.
  const auto graspKinds = [&](PoseId pose) {
    return nlohmann::json{{"top", env.space->graspCount(pose, world::GraspKind::Top)},
                          {"side", env.space->graspCount(pose, world::GraspKind::Side)}};
  };
  nlohmann::json report = nlohmann::json::array();
  for (const ObjectExplanation& e : explanation.perObject) {
    nlohmann::json touches = nlohmann::json::array();
    for (const TouchedPose& t : e.touches)
      touches.push_back(name(t.object) + (t.goal ? "@goal" : "@start"));
    std::cout << shown(e.object) << ": " << explanationLine(e, shown)
              << '\n';
    report.push_back(
        {{"object", name(e.object)},
         {"move_alone", e.alone},
         {"mcr_found", e.mcr.found},
         {"goal_occupied_by", e.blocker < 0 ? nlohmann::json() : nlohmann::json(name(e.blocker))},
         {"touches", touches},
         {"grasp", e.mcr.found ? e.mcr.move.grasp : -1},
         {"place_grasp", e.mcr.found ? e.mcr.move.placeGrasp : -1},
         {"grasps_at_start", graspKinds(e.query.from)},
         {"grasps_at_goal", graspKinds(e.query.to)},
         {"nodes_expanded", e.mcr.counters.nodesExpanded}});
  }

  nlohmann::json cycles = nlohmann::json::array();
  for (const std::vector<ObjectId>& component : explanation.cycles) {
    nlohmann::json names = nlohmann::json::array();
    for (ObjectId object : component) names.push_back(name(object));
    std::cout << "cycle: " << world::jsonText(names) << '\n';
    cycles.push_back(names);
  }
  const MoveReference& reference = explanation.reference;
  nlohmann::json buffered = nlohmann::json::array();
  for (ObjectId object : reference.buffered.objects) buffered.push_back(name(object));
  std::cout << "moves reference: " << reference.moves() << " (" << reference.displaced
            << " objects to move, " << (reference.buffered.exact ? "" : "at least ")
            << reference.buffered.lowerBound << " of them to a buffer first"
            << (buffered.empty() ? "" : ", e.g. " + printable(world::jsonText(buffered))) << ")\n";
  const bool monotone = explanation.monotone();
  std::cout << (monotone ? "the constraint graph is acyclic: fmRS solves this in one pass"
                         : "fmRS cannot order these moves in one pass")
            << '\n';
  std::cout << world::jsonText(nlohmann::json{{"problem", o.problem},
                                              {"objects", report},
                                              {"cycles", cycles},
                                              {"edges", explanation.edges},
                                              {"moves_reference", reference.moves()},
                                              {"moves_reference_exact", reference.buffered.exact},
                                              {"buffered", buffered},
                                              {"acyclic", monotone}})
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
