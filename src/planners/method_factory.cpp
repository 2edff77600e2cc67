#include "rearrange/planners/method_factory.hpp"

#include <chrono>
#include <functional>
#include <optional>
#include <stdexcept>
#include <utility>

#include "rearrange/core/error.hpp"
#include "rearrange/planners/arrangement_prm.hpp"
#include "rearrange/planners/birrt.hpp"
#include "rearrange/planners/direct.hpp"
#include "rearrange/primitives/buffer_allocation.hpp"
#include "rearrange/primitives/fmrs.hpp"
#include "rearrange/primitives/move_check.hpp"
#include "rearrange/primitives/mrs.hpp"
#include "rearrange/primitives/pick_place.hpp"

namespace rearrange {
namespace {

// A planner of the primitive, drawing from the seed if it draws at all.
using PlannerMaker = std::function<std::unique_ptr<TaskPlanner>(Primitive&, std::uint64_t seed)>;

// A task planner together with the primitive it calls, so that one object owns both; it
// improves the planner's first solution (MethodOptions::improve) with a buffer allocation of its
// own, restarting from the solutions of planners of other seeds if the planner is randomized.
class ComposedPlanner final : public TaskPlanner {
 public:
  ComposedPlanner(ManipulationSpace& space, std::unique_ptr<Primitive> primitive,
                  PlannerMaker makePlanner, bool randomized, std::uint64_t seed,
                  const MethodOptions& options)
      : space_(space),
        primitive_(std::move(primitive)),
        makePlanner_(std::move(makePlanner)),
        planner_(makePlanner_(*primitive_, seed)),
        randomized_(randomized),
        shortcut_(space, BufferAllocationOptions{options.mcr}),
        seed_(seed),
        improve_(options.improve) {}

  std::string name() const override { return planner_->name(); }
  PlannerStatus solve(const Instance& instance, const Termination& termination) override {
    const auto begin = std::chrono::steady_clock::now();
    const PlannerStatus status = planner_->solve(instance, termination);
    const auto first = std::chrono::steady_clock::now();
    plan_ = planner_->plan();
    data_ = planner_->data();
    data_.firstSolutionSeconds = std::chrono::duration<double>(first - begin).count();
    data_.firstSolutionMoves = plan_.moves.size();
    if (status != PlannerStatus::ExactSolution) return status;
    // A seed of its own, so that improving does not change what the planner draws.
    Rng rng(seed_ ^ 0x1A9B0F3C5D7E2B61ull);
    ImproveReport report;
    DrawSolution draw;
    if (randomized_)
      draw = [&](const Arrangement& from, const Arrangement& to,
                 const Termination& within) -> std::optional<Plan> {
        const std::unique_ptr<TaskPlanner> other = makePlanner_(*primitive_, rng.fork());
        if (other->solve(Instance{instance.objectTypes, from, to}, within) !=
            PlannerStatus::ExactSolution)
          return std::nullopt;
        const PlannerData drawn = other->data();
        data_.queries += drawn.queries;
        data_.nodesExpanded += drawn.nodesExpanded;
        return other->plan();
      };
    plan_ = improvePlan(space_, shortcut_, instance.start, plan_, rng, improve_, termination,
                        report, draw);
    if (replayMoves(space_, instance.start, plan_.moves, "plan improvement") != instance.goal)
      throw std::logic_error("plan improvement: the plan does not reach the goal");
    data_.improveSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - first).count();
    data_.queries += report.counters.queries;
    data_.nodesExpanded += report.counters.nodesExpanded;
    data_.shortcutsTaken = report.shortcutsTaken;
    data_.waypointsRemoved = report.waypointsRemoved;
    return status;
  }
  void clear() override {
    planner_->clear();
    plan_ = Plan{};
    data_ = PlannerData{};
  }
  const Plan& plan() const override { return plan_; }
  PlannerData data() const override { return data_; }

 private:
  ManipulationSpace& space_;
  std::unique_ptr<Primitive> primitive_;
  PlannerMaker makePlanner_;
  std::unique_ptr<TaskPlanner> planner_;
  bool randomized_;
  BufferAllocation shortcut_;
  std::uint64_t seed_;
  ImproveOptions improve_;
  Plan plan_;
  PlannerData data_;
};

// The (planner, primitive) of a method name: "birrt-fmrs" is ("birrt", "fmrs"), "mrs" is
// ("direct", "mrs"), "buffer-alloc" ("direct", "buffer-alloc").
std::pair<std::string, std::string> partsOf(const std::string& name) {
  for (const char* planner : {"prm", "birrt"}) {
    const std::string prefix = std::string(planner) + "-";
    if (name.compare(0, prefix.size(), prefix) == 0) return {planner, name.substr(prefix.size())};
  }
  return {"direct", name};
}

}  // namespace

void requireMethod(const std::string& name, const std::string& argument) {
  if (!isMethod(name))
    throw Error(ErrorKind::UnknownName, argument,
                "'" + name + "' is not a method; choose one of: " + joinedNames(methodNames()));
}

std::unique_ptr<Primitive> makePrimitive(const std::string& name, ManipulationSpace& space,
                                         const MethodOptions& options) {
  if (name == "pp") return std::make_unique<PickPlace>(space);
  if (name == "mrs") return std::make_unique<MRS>(space);
  if (name == "buffer-alloc") {
    BufferAllocationOptions buffer;
    buffer.mcr = options.mcr;
    return std::make_unique<BufferAllocation>(space, buffer);
  }
  if (name == "fmrs") {
    FmrsOptions fmrs;
    fmrs.mcr = options.mcr;
    return std::make_unique<FMRS>(space, fmrs);
  }
  throw Error(ErrorKind::UnknownName, "primitive",
              "'" + name + "' is not a primitive; choose one of: pp, mrs, fmrs, buffer-alloc");
}

const std::vector<std::string>& methodNames() {
  static const std::vector<std::string> names = {"mrs",      "fmrs",      "prm-mrs",   "prm-fmrs",
                                                 "birrt-pp", "birrt-mrs", "birrt-fmrs",
                                                 "buffer-alloc", "birrt-buffer-alloc"};
  return names;
}

bool isMethod(const std::string& name) {
  for (const auto& n : methodNames())
    if (n == name) return true;
  return false;
}

bool usesMcr(const std::string& name) {
  requireMethod(name);
  const std::string primitive = partsOf(name).second;
  return primitive == "fmrs" || primitive == "buffer-alloc";
}

std::vector<std::string> mcrMethodNames() {
  std::vector<std::string> out;
  for (const std::string& name : methodNames())
    if (usesMcr(name)) out.push_back(name);
  return out;
}

mcr::Strategy parseMcrStrategy(const std::string& name) {
  for (mcr::Strategy strategy : {mcr::Strategy::Greedy, mcr::Strategy::Exact})
    if (name == mcr::strategyName(strategy)) return strategy;
  throw Error(ErrorKind::InvalidArgument, "--mcr",
              "'" + name + "' is not an MCR strategy; choose greedy or exact");
}

std::unique_ptr<TaskPlanner> makeMethod(const std::string& name, ManipulationSpace& space,
                                        std::uint64_t seed, const MethodOptions& options) {
  requireMethod(name);
  const std::pair<std::string, std::string> parts = partsOf(name);
  const std::string& planner = parts.first;
  std::unique_ptr<Primitive> primitive = makePrimitive(parts.second, space, options);
  PlannerMaker make = [planner, &space](Primitive& p,
                                        std::uint64_t seed) -> std::unique_ptr<TaskPlanner> {
    if (planner == "prm") return std::make_unique<ArrangementPRM>(space, p, seed);
    if (planner == "birrt") return std::make_unique<BiRRT>(space, p, seed);
    return std::make_unique<Direct>(space, p);
  };
  return std::make_unique<ComposedPlanner>(space, std::move(primitive), std::move(make),
                                           planner != "direct", seed, options);
}

MethodRun runMethod(const std::string& name, ManipulationSpace& space, const Instance& instance,
                    std::uint64_t seed, const MethodOptions& options, const RunLimits& limits,
                    const Termination& stop) {
  const std::unique_ptr<TaskPlanner> planner = makeMethod(name, space, seed, options);
  MethodRun run;
  const auto start = std::chrono::steady_clock::now();
  run.status = planner->solve(instance, stop.withLimits(limits.seconds, limits.work));
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.data = planner->data();
  if (run.solved()) run.plan = planner->plan();
  return run;
}

std::vector<std::string> parseMethodList(const std::string& list) {
  if (list == "all") return methodNames();
  std::vector<std::string> out;
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (item.empty()) continue;
    if (item == "all")
      throw Error(ErrorKind::InvalidArgument, "--methods",
                  "'all' (every method) stands alone; give it or a list of methods");
    if (!isMethod(item))
      throw Error(
          ErrorKind::UnknownName, "--methods",
          "'" + item + "' is not a method; choose from: all, " + joinedNames(methodNames()));
    out.push_back(item);
  }
  if (out.empty()) throw Error(ErrorKind::InvalidArgument, "--methods", "no methods given");
  return out;
}

}  // namespace rearrange
