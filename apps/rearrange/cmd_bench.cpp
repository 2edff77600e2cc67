// `rearrange bench`: the paper's benchmark protocol over environments, object counts and methods,
// with progress on stderr, a summary on stdout and reports (CSV, JSON, summary, OMPL logs, plots)
// in the output folder. `--jobs J` runs J shard processes and merges them; `bench merge` combines
// shard folders made by hand (`--shard I/N` on several machines).

#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

#include "bench_shards.hpp"
#include "command.hpp"
#include "numeric_options.hpp"
#include "folder_lock.hpp"
#include "output_check.hpp"
#include "process.hpp"
#include "rearrange/arm/arm_world.hpp"
#include "rearrange/bench/arm_benchmark_environment.hpp"
#include "rearrange/bench/environments.hpp"
#include "rearrange/bench/reporters.hpp"
#include "rearrange/bench/runner.hpp"
#include "rearrange/core/decimal.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/core/file_io.hpp"
#include "rearrange/planners/method_factory.hpp"
#include "rearrange/trajectory/joint_trajectory.hpp"
#include "rearrange/viz/viewer_page.hpp"
#include "rearrange/world/plan_io.hpp"

namespace rearrange::cli {
namespace {

namespace fs = std::filesystem;
using bench::RunRecord;

struct BenchOptions {
  bool quick = false;
  std::string envs;
  std::string objects;
  std::string methods = "all";
  std::string mcr = "greedy";
  const CLI::Option* mcrOption = nullptr;  ///< to tell a given --mcr from the default
  double improveSeconds = kDefaultImproveSeconds;
  int runs = 15;
  double timeLimit = 10.0;
  std::uint64_t workLimit = 0;
  std::uint64_t seed = 1;
  int jobs = 0;  // 0: 2 for --quick, else 1
  std::string shard;
  std::string out;
  std::string emitProblems;
  std::string cacheDir;
  int vertices = 0;
  bool noPlots = false;
  bool view = false;
  std::vector<std::string> mergeDirs;
  std::string mergeOut;
  bool allowMixed = false;
};

// The stem of a cell's --view files, DIR/views/<env>_k<k>, and their suffixes.
std::string viewStem(const std::string& dir, const std::string& env, int k) {
  return (fs::path(dir) / "views" / (env + "_k" + std::to_string(k))).string();
}
constexpr std::array<const char*, 3> kViewSuffixes = {".problem.json", ".plan.json", ".html"};

// The plots scripts/plot_bench.py draws into a folder of runs of `cells`:
// <env>_{success,time,moves}.{png,pdf} per environment.
std::vector<std::string> plotFiles(const std::vector<std::pair<std::string, int>>& cells) {
  std::vector<std::string> files;
  for (const auto& [env, k] : cells)
    for (const char* what : {"success", "time", "moves"})
      for (const char* extension : {"png", "pdf"}) {
        const std::string file = env + "_" + what + "." + extension;
        if (std::find(files.begin(), files.end(), file) == files.end()) files.push_back(file);
      }
  return files;
}

// A file can be written at `path` (checkOutputFile()); in a folder still to be made, which holds
// no file yet, its name is checked all the same.
void checkFileToWrite(const std::string& path, Links links) {
  std::error_code ec;
  fs::is_directory(fs::path(path).parent_path(), ec) ? checkOutputFile(path, links)
                                                     : checkOutputName(path);
}

// The output folder can be made and every report in it written (a FIFO or a device where a report
// goes, or a name too long, is refused now, not after the benchmark), with the view files and the
// plots when they are asked for. A link where a report goes is replaced (Links::NoFollow).
void checkReportFolder(const std::string& dir,
                       const std::vector<std::pair<std::string, int>>& cells, bool views = false,
                       bool plots = false) {
  checkOutputDirectory(dir);
  const auto check = [](const std::string& path) { checkFileToWrite(path, Links::NoFollow); };
  for (const std::string& file : bench::reportFiles(cells)) check((fs::path(dir) / file).string());
  if (views)
    for (const auto& [env, k] : cells)
      for (const char* suffix : kViewSuffixes) check(viewStem(dir, env, k) + suffix);
  if (plots)
    for (const std::string& file : plotFiles(cells)) check((fs::path(dir) / file).string());
}

std::string localTime() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  std::ostringstream s;
  s << std::put_time(&tm, "%Y-%m-%d %H:%M:%S");
  return s.str();
}

std::string hostName() {
  char name[256] = {0};
  return gethostname(name, sizeof name - 1) == 0 ? std::string(name) : std::string("unknown");
}

// Orders records as a single process enumerates them: environment, k, run, method. The labels of
// scene files, which the list does not hold, follow the named environments by name.
void sortRecords(std::vector<RunRecord>& records) {
  const auto& envs = bench::environmentNames();
  const auto& methods = rearrange::methodNames();
  auto position = [](const std::vector<std::string>& list, const std::string& s) {
    return std::find(list.begin(), list.end(), s) - list.begin();
  };
  std::stable_sort(records.begin(), records.end(), [&](const RunRecord& a, const RunRecord& b) {
    return std::make_tuple(position(envs, a.env), a.env, a.objects, a.run,
                           position(methods, a.method)) <
           std::make_tuple(position(envs, b.env), b.env, b.objects, b.run,
                           position(methods, b.method));
  });
}

// The runs of DIR/runs.json. Report and plot files are named after a run's environment, so
// every environment a run names is one this program knows or a scene file's label
// (bench::isSceneLabel()): a name from a file is a label, never a path ("../x" or "/x" would
// write outside --out). A scene file's runs are merged without the file.
bench::BenchmarkRuns readRuns(const std::string& dir) {
  const std::string path = (fs::path(dir) / "runs.json").string();
  bench::BenchmarkRuns runs = bench::runsFromJson(readTextFile(path), path);
  const std::vector<std::string>& envs = bench::environmentNames();
  bench::EnvironmentOptions scenes;
  for (std::size_t i = 0; i < runs.records.size(); ++i) {
    const RunRecord& r = runs.records[i];
    const std::string at = "runs[" + std::to_string(i) + "].";
    if (std::find(envs.begin(), envs.end(), r.env) == envs.end()) {
      if (!bench::isSceneLabel(r.env))
        throw Error(ErrorKind::UnknownName, path,
                    at + "env: '" + r.env + "' is not an environment (" + joinedNames(envs) +
                        ") nor a scene file's label (letters, digits, '-' and '_')");
      scenes.sceneFiles.emplace(r.env, std::string());
    }
    try {
      bench::checkObjectCounts(r.env, {r.objects}, scenes);
    } catch (const Error& e) {
      throw Error(ErrorKind::Schema, path, at + "objects: " + e.reason());
    }
    if (!rearrange::isMethod(r.method))
      throw Error(ErrorKind::UnknownName, path,
                  at + "method: '" + r.method + "' is not a method; choose " +
                      joinedNames(rearrange::methodNames()));
    const bool strategy = r.mcr == mcr::strategyName(mcr::Strategy::Greedy) ||
                          r.mcr == mcr::strategyName(mcr::Strategy::Exact);
    if (rearrange::usesMcr(r.method) ? !strategy : !r.mcr.empty())
      throw Error(ErrorKind::Schema, path,
                  at + "mcr: '" + r.mcr + "' is not " +
                      (rearrange::usesMcr(r.method) ? "greedy or exact" : "empty") + " for " +
                      r.method);
    // A run is the instance its protocol gives its index (bench::instanceSeed()): a run of
    // another seed passed for another instance, and a run 0 present twice counted twice.
    if (runs.protocols.empty()) continue;  // an older report: merged with --allow-mixed only
    const auto madeBy = [&](const bench::BenchmarkProtocol& p) {
      return r.run < p.runsPerCell &&
             r.seed == bench::instanceSeed(p.seed, r.env, r.objects, r.run);
    };
    if (std::none_of(runs.protocols.begin(), runs.protocols.end(), madeBy)) {
      const bench::BenchmarkProtocol& p = runs.protocols.front();
      throw Error(ErrorKind::Mismatch, path,
                  at + (r.run < p.runsPerCell ? "seed" : "run") + ": run " +
                      std::to_string(r.run) + " of " + r.env + " k=" +
                      std::to_string(r.objects) + " has seed " + std::to_string(r.seed) +
                      (r.run < p.runsPerCell
                           ? ", not " +
                                 std::to_string(
                                     bench::instanceSeed(p.seed, r.env, r.objects, r.run)) +
                                 ", the instance seed its protocol (seed " +
                                 std::to_string(p.seed) + ") gives it"
                           : ", beyond the " + std::to_string(p.runsPerCell) +
                                 " runs per cell of its protocol") +
                      (runs.protocols.size() > 1 ? " (nor does any other protocol of the file)"
                                                 : ""));
    }
    // A run's limit is its protocol's (the runner records it): another made its time a
    // different measure than the summary states.
    const auto ownLimit = [&](const bench::BenchmarkProtocol& p) {
      return madeBy(p) && r.timeLimit == std::max(0.0, p.timeLimit);
    };
    if (std::none_of(runs.protocols.begin(), runs.protocols.end(), ownLimit))
      throw Error(ErrorKind::Mismatch, path,
                  at + "time_limit: " + decimalText(r.timeLimit) +
                      " s is not the time limit of its protocol (" +
                      decimalText(std::max(0.0, std::find_if(runs.protocols.begin(),
                                                             runs.protocols.end(), madeBy)
                                                    ->timeLimit)) +
                      " s)");
    // Without plan improvement the first solution is the plan.
    const auto improvedIfShorter = [&](const bench::BenchmarkProtocol& p) {
      return ownLimit(p) && (p.improveSeconds > 0.0 || !r.solved ||
                             r.planner.firstSolutionMoves == static_cast<std::uint64_t>(r.moves));
    };
    if (std::none_of(runs.protocols.begin(), runs.protocols.end(), improvedIfShorter))
      throw Error(ErrorKind::Mismatch, path,
                  at + "first_moves: " + std::to_string(r.planner.firstSolutionMoves) +
                      " is not the plan's " + std::to_string(r.moves) +
                      " moves, and its protocol improves no plan");
  }
  return runs;
}

void plot(const std::string& dir) {
  const fs::path script = fs::path(dataDir()).parent_path() / "scripts" / "plot_bench.py";
  if (!fs::exists(script)) {
    std::cerr << "note: " << script.string() << " not found; no plots\n";
    return;
  }
  // Debian's interpreter has Debian's matplotlib; a python3 earlier on PATH may not. The folder
  // is an argument of its own (absolute: it cannot pass for an option), never shell text.
  const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  int code = 127;
  try {
    code = waitForProcess(
        startProcess({python, script.string(), fs::absolute(dir).string()}, ChildStdout::ToStderr));
  } catch (const Error& e) {
    std::cerr << "note: " << e.what() << "\n";
  }
  if (code != 0)
    std::cerr << "note: plotting failed (" << script.string() << " exited " << code
              << "); the reports are written, the plots are not\n";
}

// Writes the reports, prints the summary, and returns the exit code (3 if any plan was invalid).
int finish(const std::string& dir, std::vector<RunRecord> records, bench::BenchmarkInfo info,
           bool plots) {
  sortRecords(records);
  bench::writeReports(dir, records, info);
  if (plots) plot(dir);
  bench::printSummaryTable(std::cout, records);
  int invalid = 0;
  for (const RunRecord& r : records)
    if (r.invalidPlan()) {
      ++invalid;
      std::cerr << "INVALID PLAN: " << r.env << " k=" << r.objects << " run " << r.run << " "
                << r.method << ": " << r.invalidReason << "\n";
    }
  std::cout << "reports written to " << printable(dir) << "\n";
  if (invalid) {
    std::cerr << invalid << " returned plan(s) failed validation\n";
    return 3;
  }
  return 0;
}

// finish(), then the end of a run stopped early: `late` (a failure after the runs began, exit 2)
// or the signal that interrupted it (exit 128 + the signal). The finished runs are written
// either way.
int finishOrStop(const std::string& dir, std::vector<RunRecord> records,
                 const bench::BenchmarkInfo& info, bool plots, const std::optional<Error>& late) {
  const std::size_t finished = records.size();
  const int code = finish(dir, std::move(records), info, plots);
  if (late) throw *late;
  if (stopSignal == 0) return code;
  std::cerr << "interrupted (signal " << stopSignal << "): the reports hold the " << finished
            << " runs finished\n";
  return 128 + stopSignal;
}

// Removes the view files of `cells` from DIR/views (each a file or a link; nothing else is there
// to remove once checkReportFolder() passed).
void removeViews(const std::string& dir, const std::vector<std::pair<std::string, int>>& cells) {
  for (const auto& [env, k] : cells)
    for (const char* suffix : kViewSuffixes) removeEarlierOutput(viewStem(dir, env, k) + suffix);
}

// --view: the first solved run of each (environment, k) cell this process runs keeps its
// problem, plan and viewer page in DIR/views/<env>_k<k>.{problem.json,plan.json,html}. Only the
// arm environments have a robot to draw.
void writeCellView(bench::Environment& env, const RunRecord& record, const Instance& instance,
                   const Plan& plan, const std::string& dir) {
  auto* arm = dynamic_cast<bench::ArmBenchmarkEnvironment*>(&env);
  if (!arm) return;
  const std::string stem = viewStem(dir, record.env, record.objects);
  if (fs::exists(stem + ".html")) return;
  makeFolderInside(fs::path(dir) / "views");
  arm->problemOf(instance).save(stem + ".problem.json", Links::NoFollow);
  const world::Problem problem = world::Problem::load(stem + ".problem.json");
  world::writePlan(stem + ".plan.json", plan, problem, arm->armSpace().posePool(), Links::NoFollow);
  const world::PlanFile file = world::readPlan(stem + ".plan.json");
  const trajectory::JointTrajectory timed =
      trajectory::makeTrajectory(arm->armSpace().armWorld(), problem, file);
  viz::ViewerInput input;
  input.title = record.env + " k=" + std::to_string(record.objects) + " run " +
                std::to_string(record.run) + " " + record.method;
  input.armWorld = &arm->armSpace().armWorld();
  input.problem = &problem;
  input.trajectory = &timed;
  writeFileAtomically(stem + ".html", viz::viewerPage(viz::viewerData(input)), Links::NoFollow);
}

// Gathers the shards' views into DIR/views: per cell, the files of the first shard that has its
// page, copied as every report is written (atomically; a link is neither read nor written
// through).
void gatherViews(const std::string& dir, int shards) {
  const fs::path out = fs::path(dir) / "views";
  for (int i = 0; i < shards; ++i) {
    const fs::path views = fs::path(shardFolder(dir, i)) / "views";
    if (!fs::is_directory(fs::symlink_status(views))) continue;
    makeFolderInside(out);
    for (const auto& entry : fs::directory_iterator(views)) {
      if (entry.path().extension() != ".html") continue;
      const std::string stem = entry.path().stem().string();
      if (fs::exists(out / (stem + ".html"))) continue;
      for (const char* suffix : kViewSuffixes)
        writeFileAtomically((out / (stem + suffix)).string(),
                            readTextFile((views / (stem + suffix)).string(), Links::NoFollow),
                            Links::NoFollow);
    }
  }
}

int runBench(const BenchOptions& o, const std::vector<std::string>& argv) {
  const auto started = std::chrono::steady_clock::now();
  std::vector<std::string> envs = splitList(o.envs);
  BenchOptions opt = o;
  if (o.quick) {
    if (envs.empty()) envs = {"tabletop", "shelf", "beer"};
    opt.runs = 2;
    opt.timeLimit = 4.0;
    if (opt.out.empty()) opt.out = "bench-quick";
  }
  if (opt.jobs == 0) opt.jobs = o.quick ? 2 : 1;
  if (envs.empty()) envs = {"tabletop", "shelf", "beer"};

  // A scene file runs under its label; it is read now with its robot (its files, joint limits,
  // home), as every argument is checked first: a second scene's robot was found after the first
  // environment was built.
  bench::EnvironmentOptions envOptions;
  envOptions.dataDir = dataDir();
  envOptions.cacheDir = opt.cacheDir;
  envOptions.roadmapVertices = opt.vertices;
  for (std::string& env : envs) {
    if (!bench::isSceneFile(env)) continue;
    const std::string label = bench::sceneEnvironmentLabel(env);
    arm::ArmWorld::load(env);
    if (!envOptions.sceneFiles.emplace(label, env).second)
      throw Error(ErrorKind::InvalidArgument, "--env",
                  "scene files '" + envOptions.sceneFiles[label] + "' and '" + env +
                      "' would both run under the name '" + label + "'");
    env = label;
  }

  // Every argument is checked before the first environment is built (which takes minutes).
  if (opt.out.empty() && opt.emitProblems.empty())
    throw Error(ErrorKind::InvalidArgument, "--out", "an output folder is required");
  if (!opt.out.empty()) checkReportFolder(opt.out, {});
  if (opt.view && opt.out.empty())
    throw Error(ErrorKind::InvalidArgument, "--view", "needs an output folder (--out)");
  if (opt.view) checkOutputDirectory((fs::path(opt.out) / "views").string());
  if (!opt.emitProblems.empty()) checkOutputDirectory(opt.emitProblems);
  // Planar instances have no scene, hence no problem file and no view
  // (PlanarBenchmarkEnvironment).
  if (!opt.emitProblems.empty() && std::find(envs.begin(), envs.end(), "planar") != envs.end())
    throw Error(ErrorKind::InvalidArgument, "--emit-problems",
                "the planar environment has no problem-file format; choose arm environments");
  if (opt.view &&
      std::all_of(envs.begin(), envs.end(), [](const auto& e) { return e == "planar"; }))
    throw Error(ErrorKind::InvalidArgument, "--view",
                "the planar environment has no view; choose arm environments beside it");
  const std::vector<std::string> methods = rearrange::parseMethodList(opt.methods);
  rearrange::MethodOptions methodOptions;
  methodOptions.mcr = rearrange::parseMcrStrategy(opt.mcr);
  methodOptions.improve.seconds = opt.improveSeconds;
  checkMcrTakesEffect(*opt.mcrOption, methods, opt.improveSeconds);
  const auto shard = opt.shard.empty() ? std::make_pair(0, 1) : parseShard(opt.shard);
  // A shard is one process: --jobs would be ignored (it ran the shard alone, silently).
  if (!opt.shard.empty() && o.jobs > 1)
    throw Error(ErrorKind::InvalidArgument, "--jobs",
                "a shard (--shard " + opt.shard +
                    ") runs in one process; --jobs J runs J shards itself (without --shard), or "
                    "run each --shard I/N as a process of its own");
  std::vector<bench::BenchmarkRequest> requests;
  for (const std::string& name : envs) {
    bench::BenchmarkRequest request;
    request.objectCounts = opt.objects.empty() ? bench::defaultObjectCounts(name, envOptions)
                                               : parseObjectCounts(opt.objects);
    if (o.quick && opt.objects.empty() && name != "beer") request.objectCounts = {2, 4};
    request.methods = methods;
    request.methodOptions = methodOptions;
    request.runs = opt.runs;
    request.timeLimit = opt.timeLimit;
    request.workLimit = opt.workLimit;
    request.seed = opt.seed;
    request.shardIndex = shard.first;
    request.shardCount = shard.second;
    bench::checkRequest(request);
    bench::checkObjectCounts(name, request.objectCounts, envOptions);
    requests.push_back(request);
  }
  // From the lock on, a stop removes what the bench made (its empty folder, the lock file).
  stopOnSignals(") while preparing the environments: no run was made\n");
  std::optional<FolderLock> outLock;
  if (!opt.out.empty()) {
    std::vector<std::pair<std::string, int>> cells;
    for (std::size_t i = 0; i < envs.size(); ++i)
      for (int k : requests[i].objectCounts) cells.emplace_back(envs[i], k);
    checkReportFolder(opt.out, cells, opt.view, !opt.noPlots);
    // Held before anything in it is removed (the views below): a second bench is refused first.
    outLock.emplace(opt.out);
    opt.out = outLock->path().string();  // the folder held, whatever the links do from here on
    if (opt.jobs > 1 && opt.shard.empty())
      for (int i = 0; i < opt.jobs; ++i)
        checkReportFolder(shardFolder(opt.out, i), cells, opt.view);
    // A cell's view is its first solved run in this bench: one an earlier bench left is not.
    if (opt.view) removeViews(opt.out, cells);
  }
  if (!opt.emitProblems.empty())
    for (std::size_t i = 0; i < envs.size(); ++i)
      for (const std::string& file : bench::problemFiles(envs[i], requests[i]))
        checkFileToWrite((fs::path(opt.emitProblems) / file).string(), Links::NoFollow);
  for (bench::BenchmarkRequest& request : requests)
    request.stop = [] { return stopRequested.load(); };

  bench::BenchmarkInfo info;
  for (const auto& a : argv) info.command += (info.command.empty() ? "" : " ") + a;
  info.host = hostName();
  info.startedAt = localTime();
  bench::BenchmarkProtocol protocol;
  protocol.seed = opt.seed;
  protocol.timeLimit = opt.timeLimit;
  protocol.workLimit = opt.workLimit;
  protocol.runsPerCell = opt.runs;
  protocol.roadmapVertices = opt.vertices;
  protocol.improveSeconds = opt.improveSeconds;
  info.protocols = {protocol};
  std::cerr << "MCR queries (" << rearrange::joinedNames(rearrange::mcrMethodNames()) << "): "
            << rearrange::mcr::strategyName(methodOptions.mcr) << "\n";

  // Build (or load) every environment first: the precomputation is timed on its own, and shard
  // processes then find the roadmap in the cache.
  std::vector<std::unique_ptr<bench::Environment>> built;
  for (const std::string& name : envs) {
    std::cerr << "[" << name << "] preparing environment...\n";
    built.push_back(bench::makeEnvironment(name, envOptions));
    info.precomputeSeconds.emplace_back(name, built.back()->precomputeSeconds());
    std::cerr << "[" << name << "] ready in " << std::fixed << std::setprecision(2)
              << built.back()->precomputeSeconds() << " s\n";
  }
  stopEndsAtOnceSaying = nullptr;  // a stop from here on writes the reports of the runs finished

  if (!opt.emitProblems.empty()) {
    for (std::size_t i = 0; i < built.size(); ++i)
      bench::emitProblems(*built[i], requests[i], opt.emitProblems);
    std::cerr << "problem files written to " << opt.emitProblems << "\n";
    if (opt.out.empty()) return 0;
  }

  if (opt.jobs > 1 && opt.shard.empty()) {
    built.clear();  // the shard processes load their own copies from the cache
    std::vector<std::string> childArgs;
    for (std::size_t i = 0; i < argv.size(); ++i) {
      if (argv[i] == "--jobs" || argv[i] == "--out" || argv[i] == "--emit-problems") {
        ++i;
        continue;
      }
      if (argv[i].rfind("--jobs=", 0) == 0 || argv[i].rfind("--out=", 0) == 0 ||
          argv[i].rfind("--emit-problems=", 0) == 0)
        continue;
      childArgs.push_back(argv[i]);
    }
    const std::vector<int> statuses = runShards(childArgs, opt.jobs, opt.out);
    if (opt.view) gatherViews(opt.out, opt.jobs);
    // The runs of every shard that wrote its report are written, whichever ended badly (one
    // killed by the OOM killer lost the runs of all the others); then each that did is named.
    std::vector<RunRecord> records;
    std::string failed;
    for (int i = 0; i < opt.jobs; ++i) {
      const std::string shardDir = shardFolder(opt.out, i);
      const int status = statuses[static_cast<std::size_t>(i)];
      std::string why = shardEndedWell(status) ? "" : describeStatus(status);
      bool merged = false;
      if (fs::exists(fs::symlink_status(fs::path(shardDir) / "runs.json"))) {
        try {
          auto part = readRuns(shardDir).records;
          records.insert(records.end(), part.begin(), part.end());
          merged = true;
        } catch (const Error& e) {
          why += (why.empty() ? "" : "; ") + std::string(e.what());
        }
      } else if (why.empty() && !stopRequested) {
        why = "wrote no report";
      }
      if (why.empty()) continue;
      failed += (failed.empty() ? "" : "; ") + std::string("shard ") + std::to_string(i) + " (" +
                shardDir + ") " + why + (merged ? "" : ", its runs are not in the report");
    }
    info.totalSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    std::optional<Error> late;
    if (!failed.empty() && !stopRequested)
      late = Error(ErrorKind::InvalidArgument, "--jobs",
                   "a shard process failed: " + failed +
                       " (the reports hold the runs of the shards that finished)");
    else if (!failed.empty())
      std::cerr << "note: " << printable(failed) << "\n";
    return finishOrStop(opt.out, std::move(records), info, !opt.noPlots, late);
  }

  std::vector<RunRecord> records;
  std::optional<Error> late;  // a failure after the runs began: it stops them
  for (std::size_t i = 0; i < built.size(); ++i) {
    const std::string name = built[i]->name();
    const std::string prefix =
        opt.shard.empty() ? "[" + name + "] " : "[" + name + " shard " + opt.shard + "] ";
    auto part = bench::runBenchmark(
        *built[i], requests[i],
        [&](const RunRecord& r, const bench::BenchmarkProgress& p) {
          const double eta = p.done ? p.elapsedSeconds / p.done * (p.total - p.done) : 0.0;
          // One write per line: the shards of --jobs share stderr, and lines written piece by
          // piece interleaved.
          std::ostringstream line;
          line << prefix << p.done << "/" << p.total << " runs, " << p.solved << " solved, "
               << std::fixed << std::setprecision(1) << p.elapsedSeconds << " s elapsed, ETA "
               << eta << " s  (k=" << r.objects << " " << r.method << ": "
               << (r.solved ? "solved" : r.status) << " in " << std::setprecision(3) << r.seconds
               << " s)\n";
          if (r.invalidPlan())
            line << prefix << "INVALID PLAN: " << printable(r.invalidReason) << "\n";
          std::cerr << line.str();
        },
        [&](const RunRecord& r, const Instance& instance, const Plan& plan) {
          if (!opt.view || opt.out.empty()) return;
          try {
            writeCellView(*built[i], r, instance, plan, opt.out);
          } catch (const Error& e) {  // checked up front; the disk can still change or fill up
            if (!late) late = e;
            stopRequested = true;
          }
        });
    records.insert(records.end(), part.begin(), part.end());
  }
  info.totalSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return finishOrStop(opt.out, std::move(records), info, !opt.noPlots, late);
}

// Each folder `bench merge` reads is a bench's output folder: CLI11's check said "dirs: Directory
// is actually a file" of the runs.json given in its place.
void checkMergeInput(const std::string& dir) {
  try {
    checkInputDirectory(dir);
  } catch (const Error& e) {
    throw Error(e.kind(), dir,
                e.reason() +
                    "; a merge input is the output folder of a bench (its --out), which holds its "
                    "runs.json");
  }
}

// Merges the runs of several output folders. A run (environment, k, method, run index and
// instance seed) found twice would be counted twice: an error. Runs made under different
// protocols (or whose folder does not record its protocol) are refused unless --allow-mixed;
// the summary then lists every protocol merged.
int runMerge(const BenchOptions& o, const std::vector<std::string>& argv) {
  for (const std::string& dir : o.mergeDirs) checkMergeInput(dir);
  // The reports would replace an input folder's runs.json and summary.md.
  checkOutputIsNoInput("--out", o.mergeOut, o.mergeDirs);
  // The OMPL logs are checked once the runs, hence their (environment, k) cells, are known.
  checkReportFolder(o.mergeOut, {});
  // Until its reports are written a merge has nothing to finish: a stop ends it at once, as a
  // failure does.
  stopOnSignals(") before the merge ended\n");
  const FolderLock outLock(o.mergeOut);
  const std::string out = outLock.path().string();  // the folder held
  std::vector<RunRecord> records;
  std::vector<bench::BenchmarkProtocol> protocols;
  // The MCR strategy is part of a run: greedy and exact runs of one method are different runs.
  std::map<std::tuple<std::string, int, std::string, std::string, int, std::uint64_t>, std::string>
      seen;
  for (const std::string& dir : o.mergeDirs) {
    bench::BenchmarkRuns part = readRuns(dir);
    if (part.protocols.empty() && !o.allowMixed)
      throw Error(ErrorKind::Mismatch, (fs::path(dir) / "runs.json").string(),
                  "records no protocol (made by an older version); merging it needs --allow-mixed");
    for (const bench::BenchmarkProtocol& p : part.protocols) {
      if (std::find(protocols.begin(), protocols.end(), p) != protocols.end()) continue;
      if (!protocols.empty() && !o.allowMixed)
        throw Error(ErrorKind::Mismatch, dir,
                    "its runs were made with another protocol (" + p.describe() +
                        ") than those of '" + o.mergeDirs.front() + "' (" +
                        protocols.front().describe() +
                        "); merge them with --allow-mixed to mix them anyway");
      protocols.push_back(p);
    }
    for (const RunRecord& r : part.records) {
      const auto [it, added] =
          seen.emplace(std::make_tuple(r.env, r.objects, r.method, r.mcr, r.run, r.seed), dir);
      if (!added)
        throw Error(ErrorKind::Mismatch, dir,
                    "holds run " + std::to_string(r.run) + " of " + r.env +
                        " k=" + std::to_string(r.objects) + " " + r.method +
                        (r.mcr.empty() ? "" : " (MCR " + r.mcr + ")") + ", which '" + it->second +
                        "' holds too (a run merged twice would count twice)");
    }
    records.insert(records.end(), part.records.begin(), part.records.end());
  }
  // Reports of no run say nothing; they replaced the folder's earlier reports with empty ones.
  if (records.empty())
    throw Error(ErrorKind::Schema, o.mergeDirs.front(),
                "the folders merged hold no run (each runs.json has \"runs\": []): nothing to "
                "report");
  std::vector<std::pair<std::string, int>> cells;
  for (const RunRecord& r : records) cells.emplace_back(r.env, r.objects);
  checkReportFolder(out, cells, false, true);
  bench::BenchmarkInfo info;
  for (const auto& a : argv) info.command += (info.command.empty() ? "" : " ") + a;
  info.host = hostName();
  info.startedAt = localTime();
  info.protocols = protocols;
  if (protocols.size() > 1)
    std::cerr << "warning: merged runs of " << protocols.size()
              << " different protocols (--allow-mixed)\n";
  // The reports and plots are written from here, as a bench's after its runs, then a stop is said.
  stopEndsAtOnceSaying = nullptr;
  return finishOrStop(out, std::move(records), info, !o.noPlots, std::nullopt);
}

const CommandRegistrar registrar([](CLI::App& app) -> std::function<int()> {
  auto options = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand(
      "bench",
      "Run the paper's benchmarks (grid@tabletop, grid@shelf, beer) with the paper's seven "
      "methods and buffer allocation");
  cmd->add_flag("--quick", options->quick,
                "A small suite of every method and environment (minutes)");
  cmd->add_option("--env", options->envs,
                  "Environments, comma-separated: " + joinedNames(bench::environmentNames()) +
                      ", or scene files (path/to/scene.json: goals and starts drawn from the "
                      "reachable poses of its first object type)")
      ->check(listOfDistinctItems());
  cmd->add_option("--objects", options->objects,
                  "Object counts k, comma-separated (default: the paper's)")
      ->check(listOfDistinctItems());
  cmd->add_option("--methods", options->methods,
                  "Methods, comma-separated, or 'all': " + joinedNames(methodNames()))
      ->capture_default_str()
      ->check(listOfDistinctItems());
  options->mcrOption = addMcrOption(*cmd, options->mcr);
  addImproveOption(*cmd, options->improveSeconds);
  addInteger(*cmd, "--runs", options->runs, "Runs (instances) per k", 1, 1000000);
  addSeconds(*cmd, "--time-limit", options->timeLimit, "Seconds per run (0 or inf: no limit)");
  addInteger(*cmd, "--work-limit", options->workLimit,
             "Work units per run (0 = none); with it runs are deterministic");
  addInteger(*cmd, "--seed", options->seed, "Seed of instances and methods");
  addInteger(*cmd, "--jobs", options->jobs, "Parallel shard processes (default 1; 2 with --quick)",
             1, 64);
  cmd->add_option("--shard", options->shard, "Run only shard I of N (I/N)");
  cmd->add_option("--out", options->out, "Output folder");
  cmd->add_option("--emit-problems", options->emitProblems,
                  "Write every instance as a problem file into this folder");
  addCacheDirOption(*cmd, options->cacheDir);
  addInteger(*cmd, "--vertices", options->vertices, "Roadmap vertices (0 = environment default)", 0,
             kMaxRoadmapVertices);
  cmd->add_flag("--no-plots", options->noPlots, "Do not draw the plots (PNG and PDF)");
  cmd->add_flag("--view", options->view,
                "Keep the first solved run of every (environment, k) cell: its problem, plan and "
                "viewer page in OUT/views/");
  cmd->require_subcommand(0, 1);
  CLI::App* merge = cmd->add_subcommand("merge", "Combine shard output folders into one report");
  merge->add_option("dirs", options->mergeDirs, "Shard output folders")->required();
  merge->add_option("--out", options->mergeOut, "Output folder")->required();
  merge->add_flag("--allow-mixed", options->allowMixed,
                  "Merge runs made with different protocols (seed, limits, version)");
  merge->add_flag("--no-plots", options->noPlots, "Do not draw the plots (PNG and PDF)");
  return [options, cmd, merge]() {
    const std::vector<std::string>& args = commandLine();
    if (merge->parsed()) {
      // `bench --env X merge ...` parsed --env and dropped it: say so, as for every option that
      // changes nothing.
      std::string ignored;
      for (const CLI::Option* option : cmd->get_options())
        if (option->count() > 0 && option->get_name() != "--help")
          ignored += (ignored.empty() ? "" : ", ") + option->get_name();
      if (!ignored.empty())
        throw Error(ErrorKind::InvalidArgument, ignored,
                    "bench options given before 'merge' change nothing a merge does; give "
                    "merge its own options after it (bench merge DIRS --out OUT [--allow-mixed] "
                    "[--no-plots])");
      return runMerge(*options, args);
    }
    return runBench(*options, args);
  };
});

}  // namespace
}  // namespace rearrange::cli
