#pragma once
/// @file
/// The method factory: the seven task-planning methods of the paper and buffer allocation, alone
/// and in Bi-RRT, built by name for any ManipulationSpace (the CLI's `solve` and the benchmark
/// runner both use it):
///   mrs, fmrs                      a monotone primitive alone (Direct)
///   prm-mrs, prm-fmrs              the arrangement PRM connecting with the complete primitive
///   birrt-pp, birrt-mrs, birrt-fmrs  Bi-RRT (Alg. 3) extending with the partial primitive
///   buffer-alloc                   BufferAllocation alone (the order first, buffers lazily)
///   birrt-buffer-alloc             Bi-RRT extending with partial buffer allocation
/// The methods that make MCR queries (fmRS, buffer allocation) take the MCR strategy (greedy or
/// exact) as an option. Every method may improve its first solution (MethodOptions::improve).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rearrange/planners/plan_improvement.hpp"
#include "rearrange/planners/task_planner.hpp"
#include "rearrange/space/manipulation_space.hpp"

namespace rearrange {

/// Options every method takes (a method ignores those it has no use for).
struct MethodOptions {
  /// How the MCR queries of the methods of mcrMethodNames() and of every improvement treat
  /// label sets; the other methods make feasible queries only.
  mcr::Strategy mcr = mcr::Strategy::Greedy;  ///< Greedy or Exact
  /// After a first solution, its improvement (planners/plan_improvement.hpp) within
  /// improve.seconds (0: the first solution is the plan), its arrangement shortcuts made by
  /// buffer allocation, else fmRS, with the strategy above. Within the solve's own termination
  /// too.
  ImproveOptions improve;
};

/// The method names, in the paper's order.
const std::vector<std::string>& methodNames();

/// True iff `name` is one of methodNames().
bool isMethod(const std::string& name);

/// Refuses a name that is not one of methodNames(): what a caller checks before minutes of
/// environment building. `argument` is what the user gave it as ("--method", "method").
/// @throws Error (UnknownName, argument) naming the valid methods.
void requireMethod(const std::string& name, const std::string& argument = "method");

/// True iff the method makes MCR queries (its primitive is fmRS or buffer allocation), so
/// MethodOptions::mcr changes its first solution.
/// @throws Error (UnknownName, "method") naming the valid methods.
bool usesMcr(const std::string& name);

/// The methods for which usesMcr() is true, in the order of methodNames().
std::vector<std::string> mcrMethodNames();

/// The MCR strategy named "greedy" or "exact" (mcr::strategyName()).
/// @throws Error (InvalidArgument, "--mcr") naming both.
mcr::Strategy parseMcrStrategy(const std::string& name);

/// A new primitive for `name` in `space`: "pp" (PickPlace), "mrs", "fmrs" or "buffer-alloc",
/// with options.mcr where it takes one; what the methods run and improve with.
/// @throws Error (UnknownName, "primitive") naming the valid primitives.
std::unique_ptr<Primitive> makePrimitive(const std::string& name, ManipulationSpace& space,
                                         const MethodOptions& options = {});

/// A new planner for `name` in `space`, its random choices drawn from `seed`.
/// @throws Error (UnknownName, "method") naming the valid methods.
std::unique_ptr<TaskPlanner> makeMethod(const std::string& name, ManipulationSpace& space,
                                        std::uint64_t seed, const MethodOptions& options = {});

/// One run of a method: how it ended, its wall time, its counters and its plan (empty unless
/// status is ExactSolution).
struct MethodRun {
  PlannerStatus status = PlannerStatus::Timeout;
  double seconds = 0.0;  ///< wall time of solve(), improvement included
  PlannerData data;
  Plan plan;
  bool solved() const { return status == PlannerStatus::ExactSolution; }
};

/// The limits of one run, as the CLI's --time-limit and --work-limit give them (0: none).
struct RunLimits {
  double seconds = 0.0;
  std::uint64_t work = 0;
};

/// Builds the method `name` in `space` (makeMethod()) and solves `instance` within `limits`,
/// timed: what `rearrange solve`, the benchmark runner and the Python module run. The deadline
/// starts with the clock, after the method is built, so a run stopped by it took its full time.
/// `stop` ends it early too (a cancellation); its work counter is shared, so after the run
/// stop.work() is the run's work.
/// @throws Error (UnknownName, "method") naming the valid methods.
MethodRun runMethod(const std::string& name, ManipulationSpace& space, const Instance& instance,
                    std::uint64_t seed, const MethodOptions& options, const RunLimits& limits,
                    const Termination& stop = Termination::never());

/// Parses a comma-separated method list ("all" = every method). @throws Error (UnknownName).
std::vector<std::string> parseMethodList(const std::string& list);

}  // namespace rearrange
