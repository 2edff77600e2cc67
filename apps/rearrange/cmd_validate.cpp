// `rearrange validate PROBLEM.json PLAN.json`: replays a plan file against its problem with the
// PlanValidator (no roadmap: the robot, the scene and the placements the plan records). Prints
// "valid" or "invalid: <first violation>", then one JSON line. Exit codes: 0 valid, 1 invalid,
// 2 bad input (an unreadable or malformed file, a plan for another problem).

#include <chrono>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "numeric_options.hpp"
#include "rearrange/arm/arm_world.hpp"
#include "rearrange/validate/plan_validator.hpp"
#include "rearrange/world/json_text.hpp"
#include "rearrange/world/plan_io.hpp"
#include "rearrange/world/problem.hpp"

namespace rearrange::cli {
namespace {

struct ValidateOptions {
  std::string problem;
  std::string plan;
  double maxJointStep = validate::ValidatorOptions().maxJointStep;
};

int run(const ValidateOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const world::Problem problem = world::Problem::load(o.problem);
  const world::PlanFile file = world::readPlan(o.plan);
  const std::shared_ptr<const arm::ArmWorld> armWorld = arm::ArmWorld::load(problem.scene->source);
  validate::ValidatorOptions options;
  options.maxJointStep = o.maxJointStep;
  const validate::PlanValidator validator(*armWorld, options);
  const validate::ValidationReport report = validator.validate(problem, file);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  nlohmann::json out = {{"problem", o.problem},
                        {"plan", o.plan},
                        {"valid", report.valid()},
                        {"moves", file.plan.moves.size()},
                        {"states_checked", report.statesChecked},
                        {"seconds", seconds}};
  if (report.valid()) {
    std::cout << "valid" << std::endl;
  } else {
    const validate::Violation& v = *report.violation;
    std::cout << "invalid: " << printable(v.message()) << std::endl;
    out["violation"] = v.message();
    out["move"] = v.move;
    out["segment"] = validate::toString(v.segment);
    out["waypoint"] = v.waypoint;
    out["step"] = v.step;
  }
  std::cout << world::jsonText(out) << std::endl;
  return report.valid() ? 0 : 1;
}

const CommandRegistrar registrar([](CLI::App& app) -> std::function<int()> {
  auto options = std::make_shared<ValidateOptions>();
  CLI::App* sub = app.add_subcommand(
      "validate", "Replay a plan file against its problem (exit 0 valid, 1 invalid)");
  sub->add_option("problem", options->problem, "Problem file (JSON)")->required();
  sub->add_option("plan", options->plan, "Plan file (JSON), as `rearrange solve --out` writes it")
      ->required();
  addReal(*sub, "--max-joint-step", options->maxJointStep,
          "Largest change of any joint between two checked states (rad)",
          validate::ValidatorOptions::kMinJointStep, validate::ValidatorOptions::kMaxJointStep);
  return [options] { return run(*options); };
});

}  // namespace
}  // namespace rearrange::cli
