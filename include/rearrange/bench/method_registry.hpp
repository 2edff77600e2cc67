#pragma once
/// @file
/// The seven methods of the paper's benchmark, by name:
///   mrs, fmrs                      a monotone primitive alone (Direct)
///   prm-mrs, prm-fmrs              the arrangement PRM connecting with the complete primitive
///   birrt-pp, birrt-mrs, birrt-fmrs  Bi-RRT (Alg. 3) extending with the partial primitive

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rearrange/planners/task_planner.hpp"
#include "rearrange/space/manipulation_space.hpp"

namespace rearrange::bench {

/// The method names, in the paper's order.
const std::vector<std::string>& methodNames();

/// A new planner for `name` in `space`, its random choices drawn from `seed`.
/// @throws Error (UnknownName, "method") naming the valid methods.
std::unique_ptr<TaskPlanner> makeMethod(const std::string& name, ManipulationSpace& space,
                                        std::uint64_t seed);

/// Parses a comma-separated method list ("all" = every method). @throws Error (UnknownName).
std::vector<std::string> parseMethodList(const std::string& list);

}  // namespace rearrange::bench
