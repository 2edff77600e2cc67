// The native part of the Python package `rearrange` (python/rearrange/__init__.py re-exports it
// as rearrange._rearrange). It calls the library as the CLI does: a problem file with its arm
// environment (cached on disk, kept by the Problem for later solves), the method factory, the
// PlanValidator, the trajectory export, the viewer page and the benchmark runner. Long calls
// release the GIL and stop on Ctrl-C (interruptible.hpp); the library's Error becomes
// rearrange.Error with its kind, source and reason.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "interruptible.hpp"
#include "rearrange/arm/arm_space.hpp"
#include "rearrange/arm/arm_world.hpp"
#include "rearrange/arm/problem_space.hpp"
#include "rearrange/bench/environments.hpp"
#include "rearrange/bench/reporters.hpp"
#include "rearrange/bench/runner.hpp"
#include "rearrange/bench/solve_problem.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/core/file_io.hpp"
#include "rearrange/core/termination.hpp"
#include "rearrange/core/version.hpp"
#include "rearrange/mcr/layered_query.hpp"
#include "rearrange/planners/method_factory.hpp"
#include "rearrange/trajectory/joint_trajectory.hpp"
#include "rearrange/validate/plan_validator.hpp"
#include "rearrange/viz/viewer_page.hpp"
#include "rearrange/world/plan_io.hpp"
#include "rearrange/world/problem.hpp"

namespace py = pybind11;

namespace rearrange::python {
namespace {

void progressToStderr(const std::string& line) { std::cerr << printable(line) << std::endl; }

/// A placement as Python sees it: x, y, z (m) and yaw (rad); z unset in a pose given to a
/// Problem means "on the support surface below (x, y)".
struct Pose {
  double x = 0.0, y = 0.0;
  std::optional<double> z;
  double yaw = 0.0;

  static Pose of(const Eigen::Isometry3d& X_WO) {
    const Eigen::Vector3d p = X_WO.translation();
    return {p.x(), p.y(), p.z(), world::placementYaw(X_WO)};
  }
  nlohmann::json json() const {
    nlohmann::json j = {{"x", x}, {"y", y}, {"yaw", yaw}};
    if (z) j["z"] = *z;
    return j;
  }
};

/// A pose given as a Pose, an (x, y[, z[, yaw]]) sequence or a {"x", "y"[, "z"][, "yaw"]} dict.
Pose poseFrom(const py::handle& value, const std::string& where) {
  if (py::isinstance<Pose>(value)) return value.cast<Pose>();
  Pose pose;
  if (py::isinstance<py::dict>(value)) {
    const py::dict d = value.cast<py::dict>();
    for (const auto& item : d) {
      const std::string key = py::str(item.first);
      if (key != "x" && key != "y" && key != "z" && key != "yaw")
        throw Error(ErrorKind::Schema, where, "unknown field '" + key + "' (x, y, z, yaw)");
    }
    if (!d.contains("x") || !d.contains("y"))
      throw Error(ErrorKind::Schema, where, "a pose needs x and y");
    pose.x = d["x"].cast<double>();
    pose.y = d["y"].cast<double>();
    if (d.contains("z") && !d["z"].is_none()) pose.z = d["z"].cast<double>();
    if (d.contains("yaw")) pose.yaw = d["yaw"].cast<double>();
    return pose;
  }
  if (py::isinstance<py::sequence>(value) && !py::isinstance<py::str>(value)) {
    const py::sequence s = value.cast<py::sequence>();
    if (s.size() < 2 || s.size() > 4)
      throw Error(ErrorKind::Schema, where,
                  "a pose is (x, y), (x, y, z) or (x, y, z, yaw), not " + std::to_string(s.size()) +
                      " numbers");
    pose.x = s[0].cast<double>();
    pose.y = s[1].cast<double>();
    if (s.size() > 2 && !s[2].is_none()) pose.z = s[2].cast<double>();
    if (s.size() > 3) pose.yaw = s[3].cast<double>();
    return pose;
  }
  throw Error(ErrorKind::Schema, where,
              "a pose is a rearrange.Pose, an (x, y[, z[, yaw]]) tuple or a dict, not " +
                  std::string(py::str(py::type::of(value).attr("__name__"))));
}

/// One object of a problem as given from Python or read.
struct ObjectSpec {
  std::string name, type;
  Pose start, goal;
};

/// The arm environment of a problem's scene with the problem's poses added: built (or loaded
/// from the disk cache) on first use, then kept for every later solve.
struct Environment {
  std::unique_ptr<ArmSpace> space;
  Instance instance;
  std::mutex mutex;  ///< an ArmSpace serves one search at a time
};

/// What the environment is built with (the CLI's --cache-dir, --vertices and --precompute).
struct EnvironmentOptions {
  std::string cacheDir;
  int vertices = arm::ArmRoadmapOptions().vertices;
  bool precompute = false;
};

EnvironmentOptions environmentOptions(const std::optional<std::string>& cacheDir,
                                      std::optional<int> vertices, bool precompute) {
  EnvironmentOptions options;
  options.cacheDir = cacheDir.value_or("");
  if (vertices) {
    if (*vertices < 1)
      throw Error(ErrorKind::InvalidArgument, "vertices",
                  "a roadmap needs at least 1 sample, not " + std::to_string(*vertices));
    options.vertices = *vertices;
  }
  options.precompute = precompute;
  return options;
}

/// rearrange.Problem: a loaded or built problem, with its environment and its robot, each made
/// on first need.
class ProblemHandle {
 public:
  ProblemHandle(world::Problem problem, EnvironmentOptions options)
      : problem_(std::make_shared<const world::Problem>(std::move(problem))),
        options_(std::move(options)) {}

  const world::Problem& problem() const { return *problem_; }

  /// The environment, built the first time. Callers run without the GIL, so two threads may
  /// ask at once: the build is guarded.
  Environment& environment() {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (environment_) return *environment_;
    ArmSpaceOptions options;
    options.cacheDirectory = options_.cacheDir;
    options.roadmap.vertices = options_.vertices;
    options.log = progressToStderr;
    ProblemSpace loaded = loadProblemSpace(
        *problem_, options,
        options_.precompute ? ArmSpace::LabelPolicy::Everything : ArmSpace::LabelPolicy::Automatic);
    auto env = std::make_unique<Environment>();
    env->space = std::move(loaded.space);
    env->instance = std::move(loaded.instance);
    environment_ = std::move(env);
    armWorld_ = environment_->space->armWorldPtr();
    return *environment_;
  }

  /// The robot and scene (no roadmap): what validation, export and pages need.
  std::shared_ptr<const arm::ArmWorld> armWorld() {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!armWorld_) armWorld_ = arm::ArmWorld::load(problem_->scene->source);
    return armWorld_;
  }

  /// The pose pool a plan file's pose ids refer to: the scene's, then the problem's poses.
  world::PosePool planPool() const {
    world::PosePool pool = world::PosePool::generate(problem_->scene);
    problem_->toInstance(pool);
    return pool;
  }

 private:
  std::shared_ptr<const world::Problem> problem_;
  EnvironmentOptions options_;
  std::mutex mutex_;
  std::unique_ptr<Environment> environment_;
  std::shared_ptr<const arm::ArmWorld> armWorld_;
};

using ProblemPtr = std::shared_ptr<ProblemHandle>;

/// rearrange.Plan: a plan file's contents, read or made from a solve. Functions given a plan and
/// a problem check that they belong together (the validator and the trajectory check the
/// problem's fingerprint the plan records).
struct PlanHandle {
  world::PlanFile file;
};

/// rearrange.Move: a move of a plan with what its file records of it.
struct MoveView {
  Move move;
  std::string objectName;
  Pose from, to;
  Eigen::Index dof = 0;
};

/// An (m, dof) float64 array of `path`'s waypoints.
py::array_t<double> waypointArray(const JointPath& path, Eigen::Index dof) {
  py::array_t<double> out({static_cast<py::ssize_t>(path.size()), static_cast<py::ssize_t>(dof)});
  auto view = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < path.size(); ++i)
    for (Eigen::Index j = 0; j < dof; ++j) view(static_cast<py::ssize_t>(i), j) = path[i][j];
  return out;
}

/// The planning group's dimension of a plan (0 for a plan without waypoints).
Eigen::Index planDimension(const Plan& plan) {
  for (const Move& m : plan.moves)
    for (const JointPath* path : {&m.transitIn, &m.transfer, &m.transitOut})
      if (!path->empty()) return path->front().size();
  return 0;
}

/// A JSON text as Python objects (json.loads), so a dict has the file's layout exactly.
py::object fromJson(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

/// rearrange.ValidationReport.
struct Report {
  bool valid = false;
  std::optional<validate::Violation> violation;
  std::size_t statesChecked = 0;
  std::size_t movesChecked = 0;
};

Report reportOf(const validate::ValidationReport& r) {
  return {r.valid(), r.violation, r.statesChecked, r.movesChecked};
}

/// rearrange.SolveResult.
struct SolveResult {
  std::string method;
  std::optional<std::string> mcr;
  std::uint64_t seed = 0;
  bool solved = false;
  std::optional<bool> valid;
  std::string status;
  std::size_t moves = 0;
  double seconds = 0.0;
  std::uint64_t firstMoves = 0;
  double firstSeconds = 0.0;
  std::optional<double> duration;
  std::optional<std::string> violation;
  std::size_t labelsComputed = 0;
  double precomputeSeconds = 0.0;
  bool fromCache = false;
  std::optional<PlanHandle> plan;
};

/// A time limit as the CLI's --time-limit takes it: None, 0 or inf for none.
std::optional<double> timeLimitOf(const std::optional<double>& seconds, const char* name) {
  if (!seconds || *seconds == 0.0 || std::isinf(*seconds)) return std::nullopt;
  if (!(*seconds > 0.0))
    throw Error(ErrorKind::InvalidArgument, name,
                "must be a positive number of seconds, 0 or None (no limit)");
  return seconds;
}

/// The options of every method: the MCR strategy named `mcr` and `improve` seconds of plan
/// improvement (inf: until nothing shortens the plan).
MethodOptions methodOptions(const std::string& mcr, double improve) {
  MethodOptions options;
  options.mcr = parseMcrStrategy(mcr);
  if (std::isnan(improve) || improve < 0.0)
    throw Error(ErrorKind::InvalidArgument, "improve",
                "must be >= 0 seconds (0: keep the first solution, inf: until nothing shortens "
                "it)");
  options.improve.seconds = improve;
  return options;
}

SolveResult solve(const ProblemPtr& handle, const std::string& method,
                  std::optional<double> timeLimit, std::uint64_t seed, const std::string& mcr,
                  std::uint64_t workLimit, double improve) {
  // Checked before the environment is built, which may take minutes.
  requireMethod(method, "method");
  const MethodOptions options = methodOptions(mcr, improve);
  const std::optional<double> limit = timeLimitOf(timeLimit, "time_limit");

  SolveResult result;
  result.method = method;
  if (usesMcr(method)) result.mcr = mcr;
  result.seed = seed;
  const Termination cancellation = Termination::never();
  runInterruptibly(cancellation, [&] {
    Environment& env = handle->environment();
    const std::lock_guard<std::mutex> lock(env.mutex);
    ArmSpace& space = *env.space;
    const std::size_t labelledBefore = space.labels().labelsComputed();
    // A Ctrl-C stops it (the cancellation), then the limits.
    const bench::ProblemSolution solution = bench::solveProblem(
        space, handle->problem(), env.instance, method, seed, options,
        RunLimits{limit.value_or(0.0), workLimit}, cancellation);
    const MethodRun& run = solution.run;
    result.seconds = run.seconds;
    result.solved = run.solved();
    result.status = toString(run.status);
    result.firstMoves = run.data.firstSolutionMoves;
    result.firstSeconds = run.data.firstSolutionSeconds;
    result.labelsComputed = space.labels().labelsComputed() - labelledBefore;
    result.precomputeSeconds = space.info().seconds;
    result.fromCache = space.info().fromCache;
    // What this solve's searches labelled goes to the cache, as after `rearrange solve`.
    if (result.labelsComputed > 0) space.saveComputedLabels(progressToStderr);
    if (!solution.validation) return;
    result.moves = run.plan.moves.size();
    result.valid = solution.valid();
    if (!result.valid) result.violation = solution.validation->violation->message();
    result.duration = solution.duration;
    result.plan =
        PlanHandle{world::makePlanFile(run.plan, handle->problem(), space.posePool())};
  });
  return result;
}

PlanHandle loadPlan(const ProblemPtr& problem, const std::string& path) {
  PlanHandle plan{world::readPlan(path)};
  world::checkPlanMatches(plan.file, problem->problem(), problem->planPool());
  return plan;
}

Report validatePlan(const ProblemPtr& problem, const PlanHandle& plan,
                    std::optional<double> maxJointStep) {
  Report report;
  runWithoutGil([&] {
    const std::shared_ptr<const arm::ArmWorld> armWorld = problem->armWorld();
    validate::ValidatorOptions options;
    if (maxJointStep) options.maxJointStep = *maxJointStep;
    const validate::PlanValidator validator(*armWorld, options);
    report = reportOf(validator.validate(problem->problem(), plan.file));
  });
  return report;
}

trajectory::TrajectoryOptions trajectoryOptions(double velocityScale, double accelerationScale,
                                                double blendDeviation) {
  trajectory::TrajectoryOptions options;
  options.velocityScale = velocityScale;
  options.accelerationScale = accelerationScale;
  options.blendDeviation = blendDeviation;
  return options;
}

py::object exportTrajectory(const ProblemPtr& problem, const PlanHandle& plan, double velocityScale,
                            double accelerationScale, double blendDeviation) {
  std::optional<trajectory::ValidTrajectory> made;
  runWithoutGil([&] {
    const std::shared_ptr<const arm::ArmWorld> armWorld = problem->armWorld();
    const validate::PlanValidator validator(*armWorld);
    made = trajectory::makeValidTrajectory(
        *armWorld, validator, problem->problem(), plan.file,
        trajectoryOptions(velocityScale, accelerationScale, blendDeviation));
  });
  if (!made->trajectory) {
    const std::string source = plan.file.source.empty() ? "plan" : plan.file.source;
    throw Error(
        ErrorKind::InvalidArgument, source,
        std::string(made->planInvalid ? "not a valid plan" : "its trajectory is not valid") +
            ", nothing exported: " + made->violation);
  }
  return fromJson(trajectory::toJson(*made->trajectory));
}

py::object view(const ProblemPtr& problem, const std::optional<PlanHandle>& plan,
                const std::string& path, double fps, double velocityScale,
                double accelerationScale) {
  std::string summary;
  runWithoutGil([&] {
    const std::shared_ptr<const arm::ArmWorld> armWorld = problem->armWorld();
    const world::Problem& p = problem->problem();
    const auto titleOf = [](const std::string& file) {
      return std::filesystem::path(file).filename().string();
    };
    viz::ViewerInput input;
    input.title = titleOf(p.source.empty() ? "problem" : p.source);
    input.fps = fps;
    input.armWorld = armWorld.get();
    input.problem = &p;
    nlohmann::json data;
    if (plan) {
      if (!plan->file.source.empty()) input.title += " + " + titleOf(plan->file.source);
      const validate::PlanValidator validator(*armWorld);
      data = viz::planViewerData(
          input, plan->file, validator,
          trajectoryOptions(velocityScale, accelerationScale, trajectory::kDefaultBlendDeviation));
    } else {
      data = viz::viewerData(input);
    }
    const std::string page = viz::viewerPage(data);
    writeFileAtomically(path, page);
    const bool valid = !data.contains("violation");
    summary = nlohmann::json{{"out", path},
                             {"mode", data.at("mode")},
                             {"valid", plan ? nlohmann::json(valid) : nlohmann::json()},
                             {"frames", data.at("frames").at("count")},
                             {"duration", data.at("frames").at("duration")},
                             {"bytes", page.size()}}
                  .dump();
  });
  return fromJson(summary);
}

py::object benchmark(const std::string& env, const std::vector<std::string>& methods,
                     const std::vector<int>& objects, int runs, std::optional<double> timeLimit,
                     std::uint64_t seed, const std::string& mcr, std::uint64_t workLimit,
                     double improve, const std::string& dataDir, const std::string& cacheDir) {
  bench::BenchmarkRequest request;
  request.objectCounts = objects.empty() ? bench::defaultObjectCounts(env) : objects;
  request.methods = methods.empty() ? methodNames() : methods;
  for (const std::string& method : request.methods) requireMethod(method, "methods");
  request.methodOptions = methodOptions(mcr, improve);
  request.runs = runs;
  request.timeLimit = timeLimitOf(timeLimit, "time_limit").value_or(0.0);
  request.workLimit = workLimit;
  request.seed = seed;
  bench::checkRequest(request);
  bench::checkObjectCounts(env, request.objectCounts);
  // The runner asks before each run; the run under way ends within its own limits.
  const Termination cancellation = Termination::never();
  request.stop = [cancellation] { return cancellation.cancelled(); };
  std::string records;
  runInterruptibly(cancellation, [&] {
    bench::EnvironmentOptions options;
    options.dataDir = dataDir;
    options.cacheDir = cacheDir;
    const std::unique_ptr<bench::Environment> environment = bench::makeEnvironment(env, options);
    records = bench::runsToJson(bench::runBenchmark(*environment, request), {});
  });
  return fromJson(records)["runs"];
}

/// The Python exception type of rearrange::Error (set once the module is initialised).
py::handle errorType;

void raiseError(const Error& e) {
  py::object instance = errorType(e.what());
  instance.attr("kind") = py::cast(e.kind());
  instance.attr("source") = e.source();
  instance.attr("reason") = e.reason();
  PyErr_SetObject(errorType.ptr(), instance.ptr());
}

}  // namespace
}  // namespace rearrange::python

PYBIND11_MODULE(_rearrange, m) {
  using namespace rearrange;
  using namespace rearrange::python;
  // Types and signatures name the package users import (rearrange.Problem), not this module.
  const py::object nativeName = m.attr("__name__");
  m.attr("__name__") = "rearrange";
  m.doc() = "Native part of the rearrange package: use `import rearrange`.";
  m.attr("__version__") = kVersion;
  m.attr("git_commit") = kGitCommit;

  py::enum_<ErrorKind>(m, "ErrorKind", "What kind of bad input a rearrange.Error reports.")
      .value("io", ErrorKind::Io, "a file is missing, unreadable or cannot be written")
      .value("parse", ErrorKind::Parse, "malformed JSON, XML or URDF syntax")
      .value("schema", ErrorKind::Schema, "a required field is missing or has the wrong type")
      .value("non_finite", ErrorKind::NonFinite, "a NaN or infinite number")
      .value("unknown_name", ErrorKind::UnknownName,
             "a name (type, method, ...) that does not exist")
      .value("off_surface", ErrorKind::OffSurface, "a pose that rests on no support surface")
      .value("unreachable", ErrorKind::Unreachable, "a pose no grasp reaches")
      .value("overlap", ErrorKind::Overlap, "objects that overlap each other or an obstacle")
      .value("missing_mesh", ErrorKind::MissingMesh, "a mesh file that cannot be loaded")
      .value("robot", ErrorKind::Robot, "a robot model that is structurally wrong")
      .value("mismatch", ErrorKind::Mismatch, "two inputs that do not belong together")
      .value("invalid_argument", ErrorKind::InvalidArgument, "a bad value passed to a function");

  static py::exception<Error> error(m, "Error", PyExc_Exception);
  error.doc() =
      "Bad input: str(e) is '<file or argument>: <reason>'; e.kind (ErrorKind), e.source (the file "
      "or argument at fault) and e.reason say the same in parts.";
  errorType = error;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      raiseError(e);
    }
  });

  py::class_<Pose>(m, "Pose", "A placement: x, y, z (m) and yaw about z (rad) of an object frame.")
      .def(py::init([](double x, double y, std::optional<double> z, double yaw) {
             return Pose{x, y, z, yaw};
           }),
           py::arg("x"), py::arg("y"), py::arg("z") = py::none(), py::arg("yaw") = 0.0,
           "z None: the height of the support surface under (x, y), when given to a Problem.")
      .def_readonly("x", &Pose::x)
      .def_readonly("y", &Pose::y)
      .def_readonly("z", &Pose::z)
      .def_readonly("yaw", &Pose::yaw)
      .def_property_readonly(
          "matrix",
          [](const Pose& p) {
            if (!p.z) throw Error(ErrorKind::InvalidArgument, "pose", "z is not known");
            const Eigen::Isometry3d X = world::makePlacement(p.x, p.y, *p.z, p.yaw);
            py::array_t<double> out({4, 4});
            auto view = out.mutable_unchecked<2>();
            for (int i = 0; i < 4; ++i)
              for (int j = 0; j < 4; ++j) view(i, j) = X.matrix()(i, j);
            return out;
          },
          "The 4x4 float64 homogeneous transform X_WO.")
      .def("__repr__", [](const Pose& p) {
        return "Pose(x=" + std::to_string(p.x) + ", y=" + std::to_string(p.y) +
               ", z=" + (p.z ? std::to_string(*p.z) : "None") + ", yaw=" + std::to_string(p.yaw) +
               ")";
      });

  py::class_<ObjectSpec>(m, "Object", "A movable object of a problem: name, type, start, goal.")
      .def(py::init([](std::string name, std::string type, const py::object& start,
                       const py::object& goal) {
             return ObjectSpec{name, type, poseFrom(start, name + ".start"),
                               poseFrom(goal, name + ".goal")};
           }),
           py::arg("name"), py::arg("type"), py::arg("start"), py::arg("goal"),
           "start and goal: a Pose, an (x, y[, z[, yaw]]) tuple or a dict of those keys.")
      .def_readonly("name", &ObjectSpec::name)
      .def_readonly("type", &ObjectSpec::type, "the object type's name in the scene")
      .def_readonly("start", &ObjectSpec::start)
      .def_readonly("goal", &ObjectSpec::goal)
      .def("__repr__", [](const ObjectSpec& o) {
        return "Object(name='" + o.name + "', type='" + o.type + "')";
      });

  py::class_<ProblemHandle, ProblemPtr>(
      m, "Problem",
      "A rearrangement problem: a scene and movable objects with start and goal poses. Its arm "
      "environment (roadmap, grasps, labels; cached on disk) is built on the first solve() and "
      "kept for the next ones.")
      .def(py::init([](const std::string& scene, const py::iterable& objects,
                       const std::string& name, const std::optional<std::string>& cacheDir,
                       std::optional<int> vertices, bool precompute) {
             nlohmann::json list = nlohmann::json::array();
             std::size_t i = 0;
             for (const py::handle& item : objects) {
               const std::string where = "objects[" + std::to_string(i++) + "]";
               ObjectSpec o;
               if (py::isinstance<ObjectSpec>(item)) {
                 o = item.cast<ObjectSpec>();
               } else if (py::isinstance<py::dict>(item)) {
                 const py::dict d = item.cast<py::dict>();
                 for (const char* key : {"name", "type", "start", "goal"})
                   if (!d.contains(key))
                     throw Error(ErrorKind::Schema, name,
                                 where + ": missing '" + std::string(key) + "'");
                 o = {d["name"].cast<std::string>(), d["type"].cast<std::string>(),
                      poseFrom(d["start"], name + ": " + where + ".start"),
                      poseFrom(d["goal"], name + ": " + where + ".goal")};
               } else {
                 throw Error(ErrorKind::Schema, name,
                             where + ": an object is a rearrange.Object or a dict");
               }
               list.push_back({{"name", o.name},
                               {"type", o.type},
                               {"start", o.start.json()},
                               {"goal", o.goal.json()}});
             }
             // Through the problem file's reader: the same checks, the same messages.
             const nlohmann::json document = {
                 {"scene", std::filesystem::absolute(scene).lexically_normal().string()},
                 {"objects", list}};
             return std::make_shared<ProblemHandle>(
                 world::Problem::parse(document.dump(), name),
                 environmentOptions(cacheDir, vertices, precompute));
           }),
           py::arg("scene"), py::arg("objects"), py::kw_only(), py::arg("name") = "problem",
           py::arg("cache_dir") = py::none(), py::arg("vertices") = py::none(),
           py::arg("precompute") = false,
           "A problem in the scene file `scene` with `objects` (rearrange.Object or dicts with "
           "name, type, start, goal), checked as a problem file is; `name` names it in "
           "messages.")
      .def_static(
          "load",
          [](const std::string& path, const std::optional<std::string>& cacheDir,
             std::optional<int> vertices, bool precompute) {
            // The options are checked first: a bad one is reported before the files are read.
            EnvironmentOptions options = environmentOptions(cacheDir, vertices, precompute);
            return std::make_shared<ProblemHandle>(world::Problem::load(path), std::move(options));
          },
          py::arg("path"), py::kw_only(), py::arg("cache_dir") = py::none(),
          py::arg("vertices") = py::none(), py::arg("precompute") = false,
          "Loads a problem file and its scene (rearrange.Error naming the file on bad input). "
          "cache_dir: the environment cache (default $XDG_CACHE_HOME/rearrange); vertices: "
          "roadmap samples; precompute: label every roadmap edge before the first solve.")
      .def_property_readonly(
          "source", [](const ProblemHandle& p) { return p.problem().source; },
          "The problem file (or the name of a problem built in Python).")
      .def_property_readonly(
          "scene", [](const ProblemHandle& p) { return p.problem().scene->source; },
          "The scene file.")
      .def_property_readonly(
          "objects",
          [](const ProblemHandle& p) {
            std::vector<ObjectSpec> out;
            for (const world::ProblemObject& o : p.problem().objects)
              out.push_back({o.name, p.problem().scene->type(o.type).name, Pose::of(o.start),
                             Pose::of(o.goal)});
            return out;
          },
          "The movable objects with their start and goal poses (z filled in).")
      .def_property_readonly(
          "fingerprint", [](const ProblemHandle& p) { return p.problem().fingerprint(); },
          "What plan files record to name the problem they solve.")
      .def(
          "prepare", [](const ProblemPtr& p) { runWithoutGil([&] { p->environment(); }); },
          "Builds (or loads from the cache) the arm environment now; solve() does it first "
          "otherwise.")
      .def(
          "save", [](const ProblemHandle& p, const std::string& path) { p.problem().save(path); },
          py::arg("path"), "Writes the problem file, its scene referenced relative to it.")
      .def("__repr__", [](const ProblemHandle& p) {
        return "<rearrange.Problem '" + p.problem().source + "', " +
               std::to_string(p.problem().objects.size()) + " objects>";
      });

  py::class_<validate::Violation>(m, "Violation", "The first thing wrong with a plan.")
      .def_readonly("move", &validate::Violation::move, "the move, or -1 after the last move")
      .def_property_readonly(
          "segment",
          [](const validate::Violation& v) -> std::optional<std::string> {
            if (v.segment == validate::Segment::None) return std::nullopt;
            return std::string(validate::toString(v.segment));
          },
          "'transit_in', 'transfer', 'transit_out', or None")
      .def_readonly("waypoint", &validate::Violation::waypoint)
      .def_readonly("step", &validate::Violation::step)
      .def_readonly("reason", &validate::Violation::reason)
      .def_property_readonly("message", &validate::Violation::message)
      .def("__str__", &validate::Violation::message)
      .def("__repr__", [](const validate::Violation& v) {
        return "<rearrange.Violation " + v.message() + ">";
      });

  py::class_<Report>(m, "ValidationReport", "The outcome of replaying a plan.")
      .def_readonly("valid", &Report::valid)
      .def_readonly("violation", &Report::violation, "the first violation, None if valid")
      .def_readonly("states_checked", &Report::statesChecked)
      .def_readonly("moves_checked", &Report::movesChecked)
      .def("__bool__", [](const Report& r) { return r.valid; })
      .def("__repr__", [](const Report& r) {
        return r.valid ? std::string("<rearrange.ValidationReport valid>")
                       : "<rearrange.ValidationReport invalid: " + r.violation->message() + ">";
      });

  py::class_<MoveView>(m, "Move", "One transfer of one object with the arm motions that do it.")
      .def_property_readonly(
          "object", [](const MoveView& v) { return v.objectName; }, "the object's name")
      .def_property_readonly("object_index", [](const MoveView& v) { return v.move.object; })
      .def_readonly("from_pose", &MoveView::from)
      .def_readonly("to_pose", &MoveView::to)
      .def_property_readonly(
          "grasp", [](const MoveView& v) { return v.move.grasp; },
          "the grasp id at from_pose, holding the object in transfer")
      .def_property_readonly(
          "place_grasp", [](const MoveView& v) { return v.move.placeGrasp; },
          "the grasp id at to_pose (differs only for a regrasp)")
      .def_property_readonly(
          "transit_in", [](const MoveView& v) { return waypointArray(v.move.transitIn, v.dof); },
          "(m, dof) float64: the arm empty, to the pick")
      .def_property_readonly(
          "transfer", [](const MoveView& v) { return waypointArray(v.move.transfer, v.dof); },
          "(m, dof) float64: holding the object, pick to place")
      .def_property_readonly(
          "transit_out", [](const MoveView& v) { return waypointArray(v.move.transitOut, v.dof); },
          "(m, dof) float64: the arm empty, from the place")
      .def_property_readonly(
          "waypoints",
          [](const MoveView& v) {
            JointPath all = v.move.transitIn;
            all.insert(all.end(), v.move.transfer.begin(), v.move.transfer.end());
            all.insert(all.end(), v.move.transitOut.begin(), v.move.transitOut.end());
            return waypointArray(all, v.dof);
          },
          "(m, dof) float64: transit_in, transfer and transit_out one after the other (each "
          "segment starts where the one before ends, so joins appear twice), rad in the "
          "planning group's joint order")
      .def("__repr__", [](const MoveView& v) {
        return "<rearrange.Move " + v.objectName + " " + std::to_string(v.move.from) + " -> " +
               std::to_string(v.move.to) + ">";
      });

  py::class_<PlanHandle>(m, "Plan", "The moves of a plan, in execution order, for its problem.")
      .def_static("load", &loadPlan, py::arg("problem"), py::arg("path"),
                  "Reads a plan file of `problem` (rearrange.Error: unreadable or malformed, "
                  "kind mismatch for a plan of another problem).")
      .def_property_readonly("moves",
                             [](const PlanHandle& p) {
                               const Eigen::Index dof = planDimension(p.file.plan);
                               std::vector<MoveView> out;
                               for (std::size_t i = 0; i < p.file.plan.moves.size(); ++i) {
                                 const world::PlanFile::MoveRecord& r = p.file.records[i];
                                 out.push_back({p.file.plan.moves[i], r.objectName,
                                                Pose::of(r.X_WFrom), Pose::of(r.X_WTo), dof});
                               }
                               return out;
                             })
      .def_property_readonly(
          "source", [](const PlanHandle& p) { return p.file.source; },
          "the file it was read from ('' for a plan from solve())")
      .def_property_readonly(
          "dof", [](const PlanHandle& p) { return planDimension(p.file.plan); },
          "joints per waypoint (0 for a plan without moves)")
      .def(
          "save",
          [](const PlanHandle& p, const std::string& path) { world::writePlan(path, p.file); },
          py::arg("path"), "Writes the plan file (atomically), as `rearrange solve --out`.")
      .def("__len__", [](const PlanHandle& p) { return p.file.plan.moves.size(); })
      .def("__repr__", [](const PlanHandle& p) {
        return "<rearrange.Plan " + std::to_string(p.file.plan.moves.size()) + " moves>";
      });

  py::class_<SolveResult>(m, "SolveResult", "What solve() did, as `rearrange solve` reports it.")
      .def_readonly("method", &SolveResult::method)
      .def_readonly("mcr", &SolveResult::mcr, "the MCR strategy, None for a method without")
      .def_readonly("seed", &SolveResult::seed)
      .def_readonly("solved", &SolveResult::solved, "the method returned a plan")
      .def_readonly("valid", &SolveResult::valid,
                    "the validator accepted the plan (None when not solved)")
      .def_readonly("status", &SolveResult::status, "'exact solution', 'timeout', ...")
      .def_readonly("moves", &SolveResult::moves, "object moves of the plan (0 if not solved)")
      .def_readonly("seconds", &SolveResult::seconds, "wall time of the solve (s)")
      .def_readonly("first_moves", &SolveResult::firstMoves,
                    "moves of the first solution, before the improvement")
      .def_readonly("first_seconds", &SolveResult::firstSeconds)
      .def_readonly("duration", &SolveResult::duration,
                    "seconds of arm motion, timed as export_trajectory() does")
      .def_readonly("violation", &SolveResult::violation, "why the plan is invalid, or None")
      .def_readonly("labels_computed", &SolveResult::labelsComputed,
                    "edge labels this solve's searches computed (then saved to the cache)")
      .def_readonly("precompute_seconds", &SolveResult::precomputeSeconds)
      .def_readonly("from_cache", &SolveResult::fromCache)
      .def_readonly("plan", &SolveResult::plan, "the plan (None if not solved)")
      .def("__repr__", [](const SolveResult& r) {
        return "<rearrange.SolveResult " + r.method + " " + r.status + ", " +
               std::to_string(r.moves) + " moves, " + std::to_string(r.seconds) + " s>";
      });

  m.def("methods", &methodNames, "The method names solve() takes, in the paper's order.");
  m.def("mcr_methods", &mcrMethodNames, "The methods whose first solution the mcr option changes.");
  m.def(
      "mcr_strategies",
      [] {
        return std::vector<std::string>{mcr::strategyName(mcr::Strategy::Greedy),
                                        mcr::strategyName(mcr::Strategy::Exact)};
      },
      "The MCR strategies the mcr option takes.");
  m.def("environments", &bench::environmentNames, "The benchmark environments benchmark() takes.");

  m.def("solve", &solve, py::arg("problem"), py::arg("method") = "birrt-fmrs",
        py::arg("time_limit") = 10.0, py::arg("seed") = 1, py::arg("mcr") = "greedy", py::kw_only(),
        py::arg("work_limit") = 0, py::arg("improve") = kDefaultImproveSeconds,
        R"(Solves `problem` with one method, as `rearrange solve` does, and validates the plan.

method: one of methods(); time_limit: seconds (None, 0 or inf: no limit); seed: of the
method's random choices; mcr: 'greedy' or 'exact', for mcr_methods() and every improvement;
work_limit: counted work units (0: none; deterministic); improve: seconds to shorten the first
solution within the time limit (0: keep it). The first call builds the problem's environment
(cached on disk). Releases the GIL; Ctrl-C stops the search (KeyboardInterrupt).)");
  m.def("validate", &validatePlan, py::arg("problem"), py::arg("plan"), py::kw_only(),
        py::arg("max_joint_step") = py::none(),
        "Replays `plan` against `problem` with the PlanValidator (no planner state), as "
        "`rearrange validate`; the report's violation is the first one.");
  m.def("export_trajectory", &exportTrajectory, py::arg("problem"), py::arg("plan"), py::kw_only(),
        py::arg("velocity_scale") = 1.0, py::arg("acceleration_scale") = 1.0,
        py::arg("blend_deviation") = trajectory::kDefaultBlendDeviation,
        "The timed joint trajectory of a valid plan as a dict, the JSON layout `rearrange export "
        "--format trajectory` writes (rearrange.Error for an invalid plan).");
  m.def("view", &view, py::arg("problem"), py::arg("plan"), py::arg("path"), py::kw_only(),
        py::arg("fps") = viz::ViewerInput().fps, py::arg("velocity_scale") = 1.0,
        py::arg("acceleration_scale") = 1.0,
        "Writes the self-contained HTML page of `problem` with `plan` animated (plan None: the "
        "problem alone), as `rearrange view`; an invalid plan is shown as it is, its page naming "
        "the first violation. Returns a summary dict (out, mode, valid, frames, duration, bytes).");
  m.def("_benchmark", &benchmark, py::arg("env"), py::arg("methods"), py::arg("objects"),
        py::arg("runs"), py::arg("time_limit"), py::arg("seed"), py::arg("mcr"),
        py::arg("work_limit"), py::arg("improve"), py::arg("data_dir"), py::arg("cache_dir"));
  m.attr("__name__") = nativeName;
}
