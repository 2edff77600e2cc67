// Fuzzes the plan reader (parsePlan, the body of readPlan) and checkPlanMatches() against the
// problem data/problems/grid_tabletop_4.json and its generated pose pool. Every input must either
// be accepted or raise rearrange::Error; any other exception, crash, leak or undefined behaviour
// is a bug.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "rearrange/core/error.hpp"
#include "rearrange/world/plan_io.hpp"
#include "rearrange/world/pose_pool.hpp"
#include "rearrange/world/problem.hpp"

namespace {

struct Reference {
  rearrange::world::Problem problem =
      rearrange::world::Problem::load(REARRANGE_DATA_DIR "/problems/grid_tabletop_4.json");
  rearrange::world::PosePool pool = rearrange::world::PosePool::generate(problem.scene);
  Reference() { problem.toInstance(pool); }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Reference* reference = new Reference;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    rearrange::world::PlanFile file = rearrange::world::parsePlan(text, "fuzz_input.plan.json");
    try {
      rearrange::world::checkPlanMatches(file, reference->problem, reference->pool);
    } catch (const rearrange::Error&) {
    }
    // Past the fingerprint too, so that the per-move checks are reached.
    file.problemFingerprint = reference->problem.fingerprint();
    rearrange::world::checkPlanMatches(file, reference->problem, reference->pool);
  } catch (const rearrange::Error&) {
  }
  return 0;
}
