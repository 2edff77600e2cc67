#include "rearrange/bench/runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "rearrange/core/error.hpp"
#include "rearrange/planners/method_factory.hpp"
#include "rearrange/primitives/move_reference.hpp"

namespace rearrange::bench {
namespace {

std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
  // splitmix64 finaliser over the running hash: well-spread seeds from small inputs.
  h ^= v + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
  h ^= h >> 30;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 27;
  h *= 0x94D049BB133111EBull;
  return h ^ (h >> 31);
}

void checkRequest(const Environment& env, const BenchmarkRequest& r) {
  bench::checkRequest(r);
  for (int k : r.objectCounts)
    if (k > env.maxObjects())
      throw Error(ErrorKind::InvalidArgument, "--objects",
                  "k = " + std::to_string(k) + " is out of range for " + env.name() + " (1.." +
                      std::to_string(env.maxObjects()) + ")");
}

// Identifies a plan by its moves and waypoints; equal digests across runs mean identical plans.
std::string planDigest(const Plan& plan) {
  std::uint64_t h = 0x9E3779B97F4A7C15ull;
  for (const Move& m : plan.moves) {
    for (std::int32_t v : {m.object, m.from, m.to, m.grasp, m.placeGrasp})
      h = mix(h, static_cast<std::uint32_t>(v));
    for (const JointPath* segment : {&m.transitIn, &m.transfer, &m.transitOut})
      for (const Eigen::VectorXd& q : *segment)
        for (Eigen::Index i = 0; i < q.size(); ++i) {
          std::uint64_t bits;
          std::memcpy(&bits, &q[i], sizeof bits);
          h = mix(h, bits);
        }
  }
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

}  // namespace

void checkRequest(const BenchmarkRequest& r) {
  if (r.methods.empty()) throw Error(ErrorKind::InvalidArgument, "--methods", "no methods given");
  if (r.objectCounts.empty())
    throw Error(ErrorKind::InvalidArgument, "--objects", "no object counts given");
  for (int k : r.objectCounts)
    if (k < 1)
      throw Error(ErrorKind::InvalidArgument, "--objects",
                  "k = " + std::to_string(k) + " is out of range (at least 1 object)");
  if (r.runs < 1) throw Error(ErrorKind::InvalidArgument, "--runs", "must be at least 1");
  if (std::isnan(r.timeLimit) || r.timeLimit < 0.0)
    throw Error(ErrorKind::InvalidArgument, "--time-limit", "must be >= 0 seconds (0: no limit)");
  if (r.shardCount < 1 || r.shardIndex < 0 || r.shardIndex >= r.shardCount)
    throw Error(ErrorKind::InvalidArgument, "--shard",
                std::to_string(r.shardIndex) + "/" + std::to_string(r.shardCount) +
                    " is not I/N with 0 <= I < N");
}

std::uint64_t instanceSeed(std::uint64_t seed, const std::string& env, int k, int run) {
  std::uint64_t h = mix(0x5EEDull, seed);
  for (char c : env) h = mix(h, static_cast<unsigned char>(c));
  h = mix(h, static_cast<std::uint64_t>(k));
  return mix(h, static_cast<std::uint64_t>(run));
}

std::size_t shardRunCount(const BenchmarkRequest& r) {
  const std::size_t total =
      r.objectCounts.size() * static_cast<std::size_t>(r.runs) * r.methods.size();
  std::size_t n = 0;
  for (std::size_t i = 0; i < total; ++i)
    n += (i % r.shardCount == static_cast<std::size_t>(r.shardIndex));
  return n;
}

std::vector<RunRecord> runBenchmark(
    Environment& env, const BenchmarkRequest& request,
    const std::function<void(const RunRecord&, const BenchmarkProgress&)>& onRun,
    const PlanCallback& onPlan) {
  checkRequest(env, request);
  const auto start = std::chrono::steady_clock::now();
  BenchmarkProgress progress;
  progress.total = shardRunCount(request);
  std::vector<RunRecord> records;
  std::size_t index = 0;
  for (int k : request.objectCounts) {
    for (int run = 0; run < request.runs; ++run) {
      const std::uint64_t seed = instanceSeed(request.seed, env.name(), k, run);
      bool haveInstance = false;
      Instance instance;
      MoveReference reference;
      for (const std::string& method : request.methods) {
        if (index++ % request.shardCount != static_cast<std::size_t>(request.shardIndex)) continue;
        if (request.stop && request.stop()) return records;
        if (!haveInstance) {
          instance = env.makeInstance(k, seed);
          reference =
              moveReference(startConstraints(env.space(), instance, request.methodOptions.mcr));
          haveInstance = true;
        }
        RunRecord rec;
        rec.env = env.name();
        rec.objects = k;
        rec.method = method;
        rec.mcr = usesMcr(method) ? mcr::strategyName(request.methodOptions.mcr) : "";
        rec.run = run;
        rec.seed = seed;
        rec.timeLimit = std::max(0.0, request.timeLimit);

        const Termination termination = Termination::never();  // its work count is the run's
        const MethodRun result =
            runMethod(method, env.space(), instance, seed, request.methodOptions,
                      RunLimits{request.timeLimit, request.workLimit}, termination);
        rec.seconds = result.seconds;
        rec.overrun = request.timeLimit > 0 ? std::max(0.0, rec.seconds - request.timeLimit) : 0.0;
        rec.status = toString(result.status);
        // A run stopped by its work cap is not a timeout: say which limit ended it.
        if (result.status == PlannerStatus::Timeout && request.workLimit > 0 &&
            termination.work() >= request.workLimit)
          rec.status = kWorkLimitStatus;
        rec.planner = result.data;
        rec.movesReference = static_cast<int>(reference.moves());
        rec.movesReferenceExact = reference.buffered.exact;
        if (result.solved()) {
          const auto violation = env.validate(instance, result.plan);
          rec.valid = !violation;
          rec.invalidReason = violation.value_or("");
          rec.solved = rec.valid;
          rec.moves = static_cast<int>(result.plan.moves.size());
          rec.duration = env.planDuration(result.plan);
          rec.planDigest = planDigest(result.plan);
        }
        if (rec.solved && onPlan) onPlan(rec, instance, result.plan);
        records.push_back(rec);
        ++progress.done;
        progress.solved += rec.solved ? 1 : 0;
        progress.elapsedSeconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (onRun) onRun(rec, progress);
      }
    }
  }
  return records;
}

std::vector<std::string> problemFiles(const std::string& env, const BenchmarkRequest& request) {
  std::vector<std::string> files;
  for (int k : request.objectCounts)
    for (int run = 0; run < request.runs; ++run)
      files.push_back(env + "_k" + std::to_string(k) + "_run" + std::to_string(run) + ".json");
  return files;
}

void emitProblems(Environment& env, const BenchmarkRequest& request, const std::string& dir) {
  checkRequest(env, request);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error(ErrorKind::Io, dir, "cannot create directory: " + ec.message());
  const std::vector<std::string> files = problemFiles(env.name(), request);
  std::size_t file = 0;
  for (int k : request.objectCounts)
    for (int run = 0; run < request.runs; ++run) {
      const Instance instance = env.makeInstance(k, instanceSeed(request.seed, env.name(), k, run));
      env.writeProblem(instance, (std::filesystem::path(dir) / files[file++]).string());
    }
}

}  // namespace rearrange::bench
