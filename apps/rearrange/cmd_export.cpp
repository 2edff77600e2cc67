// `rearrange export PROBLEM.json PLAN.json --format trajectory|csv --out FILE`: a plan as a timed
// joint trajectory of the whole robot (trajectory/joint_trajectory.hpp): every URDF joint by name,
// positions, velocities and accelerations timed time-optimally within the velocity and
// acceleration limits (robot/joint_limits.hpp), attach and detach events with the grasp
// transform. The plan is replayed by the PlanValidator first; an invalid plan is not exported.
// Corners are blended (--blend-deviation), which leaves the validated edges, so the trajectory is
// replayed too (read back as a plan, trajectory::toPlanFile()); a move whose blends make it
// invalid is timed again without them. The last line of stdout is one JSON object. Exit codes: 0
// written, 1 the plan (or, which should never happen, its trajectory without blends) is invalid
// (nothing written), 2 bad input.

#include <chrono>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "numeric_options.hpp"
#include "output_check.hpp"
#include "rearrange/arm/arm_world.hpp"
#include "rearrange/core/file_io.hpp"
#include "rearrange/trajectory/joint_trajectory.hpp"
#include "rearrange/validate/plan_validator.hpp"
#include "rearrange/world/json_text.hpp"
#include "rearrange/world/plan_io.hpp"
#include "rearrange/world/problem.hpp"

namespace rearrange::cli {
namespace {

struct ExportOptions {
  std::string problem;
  std::string plan;
  std::string format = "trajectory";
  std::string out;
  double velocityScale = 1.0;
  double accelerationScale = 1.0;
  double blendDeviation = trajectory::kDefaultBlendDeviation;
};

int run(const ExportOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  checkOutputFile(o.out);
  checkOutputIsNoInput("--out", o.out, {o.problem, o.plan});
  const world::Problem problem = world::Problem::load(o.problem);
  checkOutputIsNoInput("--out", o.out, sceneInputFiles(*problem.scene));
  const world::PlanFile file = world::readPlan(o.plan);
  const std::shared_ptr<const arm::ArmWorld> armWorld = arm::ArmWorld::load(problem.scene->source);
  checkOutputIsNoInput("--out", o.out, robotInputFiles(armWorld->model()));
  const validate::PlanValidator validator(*armWorld);
  trajectory::TrajectoryOptions options;
  options.velocityScale = o.velocityScale;
  options.accelerationScale = o.accelerationScale;
  options.blendDeviation = o.blendDeviation;
  // Each point holds a position, a velocity and an acceleration of every joint, of 2 bytes or
  // more each: more values than this cannot fit the file bound checked below.
  options.maxValues = static_cast<double>(kMaxInputFileBytes) / 6;
  // The text of each trajectory made, written before the validator replays it: one beyond the
  // file bound is refused without that wait (a 4-move plan at slow limits wrote 340 MB after
  // 11 s and 2.2 GB).
  std::string text;
  options.beforeValidation = [&](const trajectory::JointTrajectory& t) {
    text = o.format == "csv" ? trajectory::toCsv(t, kMaxInputFileBytes)
                             : trajectory::toJson(t, kMaxInputFileBytes);
    // An output is a file the project can read back (parseTrajectory(), within the input bound):
    // a plan near the replay bound wrote 73 MB, and slow scales write more.
    if (text.size() > kMaxInputFileBytes)
      throw Error(ErrorKind::InvalidArgument, o.out,
                  "the trajectory of " + o.plan + " (" + std::to_string(t.points.size()) +
                      " points) takes more than the " + std::to_string(kMaxInputFileBytes >> 20) +
                      " MiB a file may have; nothing written (export fewer moves, or at higher "
                      "--velocity-scale and --acceleration-scale)");
  };
  const trajectory::ValidTrajectory made = trajectory::makeValidTrajectory(
      *armWorld, validator, problem, file, options, [&](int move, const std::string& violation) {
        std::cerr << "note: move " << move << " with blends of " << options.blendDeviation
                  << " rad is not valid (" << printable(violation)
                  << "); exporting it without blends, at rest at every corner" << std::endl;
      });
  if (!made.trajectory) {
    // Exit 1, nothing written, saying what is wrong and the validator's violation.
    const std::string what = made.planInvalid
                                 ? printable(o.plan) + " is not a valid plan"
                                 : "the trajectory of " + printable(o.plan) + " is not valid";
    std::cerr << "error: " << what << ", nothing exported: " << printable(made.violation)
              << std::endl;
    std::cout << world::jsonText(nlohmann::json{
                     {"plan", o.plan}, {"valid", false}, {"violation", made.violation}})
              << std::endl;
    return 1;
  }
  const trajectory::JointTrajectory& t = *made.trajectory;  // the last made: `text` is its
  writeFileAtomically(o.out, text);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "wrote " << printable(o.out) << ": " << t.points.size() << " points, "
            << t.jointNames.size() << " joints, " << t.duration() << " s\n";
  std::cout << world::jsonText(nlohmann::json{{"out", o.out},
                                              {"format", o.format},
                                              {"valid", true},
                                              {"moves", file.plan.moves.size()},
                                              {"points", t.points.size()},
                                              {"joints", t.jointNames.size()},
                                              {"events", t.events.size()},
                                              {"duration", t.duration()},
                                              {"blend_deviation", t.blendDeviation},
                                              {"unblended_moves", t.unblendedMoves},
                                              {"blend_violations", made.blendViolations},
                                              {"seconds", seconds}})
            << std::endl;
  return 0;
}

const CommandRegistrar registrar([](CLI::App& app) -> std::function<int()> {
  auto options = std::make_shared<ExportOptions>();
  CLI::App* sub = app.add_subcommand(
      "export",
      "Write a valid plan as a timed joint trajectory of every robot joint (JSON close to ROS "
      "trajectory_msgs/JointTrajectory, or CSV)");
  sub->add_option("problem", options->problem, "Problem file (JSON)")->required();
  sub->add_option("plan", options->plan, "Plan file (JSON), as `rearrange solve --out` writes it")
      ->required();
  sub->add_option("--format", options->format, "trajectory (JSON) or csv")
      ->check(CLI::IsMember({"trajectory", "csv"}));
  sub->add_option("--out", options->out, "Output file")->required();
  addReal(*sub, "--velocity-scale", options->velocityScale,
          "Fraction of the velocity limits to use, in [0.001, 1]", 1e-3, 1.0);
  addReal(*sub, "--acceleration-scale", options->accelerationScale,
          "Fraction of the acceleration limits to use, in [0.001, 1]", 1e-3, 1.0);
  addReal(*sub, "--blend-deviation", options->blendDeviation,
          "How far (rad, joint space) the motion may pass from a corner of the plan's path, "
          "so that the arm need not stop there; 0 stops at every corner",
          0.0, 1.0);
  return [options] { return run(*options); };
});

}  // namespace
}  // namespace rearrange::cli
