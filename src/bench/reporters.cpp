#include "rearrange/bench/reporters.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "rearrange/core/csv.hpp"
#include "rearrange/core/decimal.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/core/file_io.hpp"
#include "rearrange/planners/method_factory.hpp"
#include "rearrange/world/json_text.hpp"
#include "world/json_reader.hpp"

namespace rearrange::bench {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string fixed(double x, int digits) {
  if (!std::isfinite(x)) return "nan";
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << x;
  return s.str();
}

std::vector<std::string> orderedUnique(const std::vector<RunRecord>& records,
                                       std::string RunRecord::*field) {
  std::vector<std::string> out;
  for (const auto& r : records)
    if (std::find(out.begin(), out.end(), r.*field) == out.end()) out.push_back(r.*field);
  return out;
}

// A method and its MCR strategy: what a summary cell and an OMPL planner block are of.
using Configuration = std::pair<std::string, std::string>;

std::vector<Configuration> configurations(const std::vector<RunRecord>& records) {
  std::vector<Configuration> out;
  for (const auto& r : records)
    if (std::find(out.begin(), out.end(), Configuration(r.method, r.mcr)) == out.end())
      out.emplace_back(r.method, r.mcr);
  return out;
}

bool isOf(const RunRecord& r, const Configuration& c) {
  return r.method == c.first && r.mcr == c.second;
}

// Every per-run column, in one place, so CSV, JSON and the OMPL log agree.
struct Column {
  const char* name;
  const char* omplType;
  std::function<std::string(const RunRecord&)> text;
};

const std::vector<Column>& columns() {
  static const std::vector<Column> list = [] {
    std::vector<Column> out = {
      {"env", "STRING", [](const RunRecord& r) { return r.env; }},
      {"objects", "INTEGER", [](const RunRecord& r) { return std::to_string(r.objects); }},
      {"method", "STRING", [](const RunRecord& r) { return r.method; }},
      {"mcr", "STRING", [](const RunRecord& r) { return r.mcr; }},
      {"run", "INTEGER", [](const RunRecord& r) { return std::to_string(r.run); }},
      {"seed", "INTEGER", [](const RunRecord& r) { return std::to_string(r.seed); }},
      {"solved", "BOOLEAN", [](const RunRecord& r) { return std::string(r.solved ? "1" : "0"); }},
      {"valid", "BOOLEAN", [](const RunRecord& r) { return std::string(r.valid ? "1" : "0"); }},
      {"status", "STRING", [](const RunRecord& r) { return r.status; }},
      {"time", "REAL", [](const RunRecord& r) { return fixed(r.seconds, 6); }},
      {"time_limit", "REAL", [](const RunRecord& r) { return fixed(r.timeLimit, 3); }},
      {"overrun", "REAL", [](const RunRecord& r) { return fixed(r.overrun, 6); }},
      {"moves", "INTEGER", [](const RunRecord& r) { return std::to_string(r.moves); }},
      {"first_time", "REAL",
       [](const RunRecord& r) { return fixed(r.planner.firstSolutionSeconds, 6); }},
      {"first_moves", "INTEGER",
       [](const RunRecord& r) { return std::to_string(r.planner.firstSolutionMoves); }},
      {"moves_reference", "INTEGER",
       [](const RunRecord& r) { return std::to_string(r.movesReference); }},
      {"moves_reference_exact", "BOOLEAN",
       [](const RunRecord& r) { return std::string(r.movesReferenceExact ? "1" : "0"); }},
      {"duration", "REAL", [](const RunRecord& r) { return fixed(r.duration, 3); }},
      {"primitive_time", "REAL",
       [](const RunRecord& r) { return fixed(r.planner.primitiveSeconds, 6); }},
    };
    // The planner's counters, after the seconds inside primitive calls.
    for (const PlannerCounter& counter : plannerCounters())
      out.push_back(Column{counter.name, "INTEGER", [value = counter.value](const RunRecord& r) {
                             return std::to_string(r.planner.*value);
                           }});
    out.insert(out.end(), {
      {"plan_digest", "STRING", [](const RunRecord& r) { return r.planDigest; }},
      {"invalid_reason", "STRING", [](const RunRecord& r) { return r.invalidReason; }},
    });
    return out;
  }();
  return list;
}

// OMPL log values are separated by "; ", so strings must not contain it or newlines.
std::string omplField(std::string s) {
  for (char& c : s)
    if (c == ';' || c == '\n' || c == '\r') c = ',';
  return s;
}

}  // namespace

std::vector<CellSummary> summarize(const std::vector<RunRecord>& records) {
  std::vector<CellSummary> cells;
  for (const std::string& env : orderedUnique(records, &RunRecord::env)) {
    for (const Configuration& config : configurations(records)) {
      std::set<int> ks;
      for (const auto& r : records)
        if (r.env == env && isOf(r, config)) ks.insert(r.objects);
      for (int k : ks) {
        CellSummary c;
        c.env = env;
        c.method = config.first;
        c.mcr = config.second;
        c.objects = k;
        std::vector<double> times;
        double movesSum = 0.0, firstMovesSum = 0.0, referenceSum = 0.0, durationSum = 0.0;
        for (const auto& r : records) {
          if (r.env != env || !isOf(r, config) || r.objects != k) continue;
          ++c.runs;
          times.push_back(r.seconds);
          c.maxOverrun = std::max(c.maxOverrun, r.overrun);
          if (r.solved) {
            ++c.solved;
            movesSum += r.moves;
            firstMovesSum += static_cast<double>(r.planner.firstSolutionMoves);
            referenceSum += r.movesReference;
            durationSum += r.duration;
          }
        }
        c.successRatio = static_cast<double>(c.solved) / c.runs;
        double sum = 0.0;
        for (double t : times) sum += t;
        c.meanSeconds = sum / c.runs;
        c.medianSeconds = median(times);
        const auto mean = [&](double sum) {
          return c.solved ? sum / c.solved : std::numeric_limits<double>::quiet_NaN();
        };
        c.meanMoves = mean(movesSum);
        c.meanFirstMoves = mean(firstMovesSum);
        c.meanReference = mean(referenceSum);
        c.meanDuration = mean(durationSum);
        cells.push_back(c);
      }
    }
  }
  return cells;
}

std::string runsToCsv(const std::vector<RunRecord>& records) {
  std::ostringstream out;
  const auto& cols = columns();
  for (std::size_t i = 0; i < cols.size(); ++i) out << (i ? "," : "") << cols[i].name;
  out << "\n";
  for (const auto& r : records) {
    for (std::size_t i = 0; i < cols.size(); ++i)
      out << (i ? "," : "") << csvField(cols[i].text(r));
    out << "\n";
  }
  return out.str();
}

bool BenchmarkProtocol::operator==(const BenchmarkProtocol& o) const {
  return std::tie(version, seed, timeLimit, workLimit, runsPerCell, roadmapVertices,
                  improveSeconds) == std::tie(o.version, o.seed, o.timeLimit, o.workLimit,
                                              o.runsPerCell, o.roadmapVertices, o.improveSeconds);
}

std::string BenchmarkProtocol::describe() const {
  std::ostringstream out;
  out << "rearrange " << version << " (git " << commit << "), seed " << seed << ", "
      << (timeLimit > 0.0 ? "time limit " + fixed(timeLimit, 1) + " s per run"
                          : std::string("no time limit"))
      << ", "
      << (workLimit > 0 ? "work limit " + std::to_string(workLimit) + " units per run"
                        : std::string("no work limit"))
      << ", " << runsPerCell << " runs per cell, "
      << (roadmapVertices > 0 ? std::to_string(roadmapVertices) + " roadmap vertices"
                              : std::string("default roadmap"))
      << ", "
      << (std::isinf(improveSeconds) ? std::string("improvement until nothing shortens the plan")
          : improveSeconds > 0.0     ? "improvement up to " + fixed(improveSeconds, 1) + " s"
                                     : std::string("no improvement"));
  return out.str();
}

std::string runsToJson(const std::vector<RunRecord>& records,
                       const std::vector<BenchmarkProtocol>& protocols) {
  nlohmann::json described = nlohmann::json::array();
  for (const BenchmarkProtocol& p : protocols)
    described.push_back(
        {{"version", p.version},
         {"git_commit", p.commit},
         {"seed", p.seed},
         {"time_limit", p.timeLimit},
         {"work_limit", p.workLimit},
         {"runs_per_cell", p.runsPerCell},
         {"roadmap_vertices", p.roadmapVertices},
         // JSON has no infinity: an unbounded improvement is "inf".
         {"improve_seconds", std::isinf(p.improveSeconds) ? nlohmann::json("inf")
                                                          : nlohmann::json(p.improveSeconds)}});
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& r : records) {
    rows.push_back({{"env", r.env},
                    {"objects", r.objects},
                    {"method", r.method},
                    {"mcr", r.mcr},
                    {"run", r.run},
                    {"seed", r.seed},
                    {"solved", r.solved},
                    {"valid", r.valid},
                    {"status", r.status},
                    {"invalid_reason", r.invalidReason},
                    {"seconds", r.seconds},
                    {"time_limit", r.timeLimit},
                    {"overrun", r.overrun},
                    {"moves", r.moves},
                    {"first_seconds", r.planner.firstSolutionSeconds},
                    {"first_moves", r.planner.firstSolutionMoves},
                    {"moves_reference", r.movesReference},
                    {"moves_reference_exact", r.movesReferenceExact},
                    {"duration", r.duration},
                    {"primitive_seconds", r.planner.primitiveSeconds},
                    {"plan_digest", r.planDigest}});
    for (const PlannerCounter& counter : plannerCounters())
      rows.back()[counter.name] = r.planner.*counter.value;
  }
  return world::jsonText(nlohmann::json{{"protocols", described}, {"runs", rows}}, 1) + "\n";
}

namespace {

// A member that must be there (nlohmann's at() would say "[json.exception.out_of_range.403]").
const nlohmann::json& member(const nlohmann::json& object, const char* key) {
  if (!object.contains(key)) throw std::domain_error(std::string(key) + ": missing");
  return object.at(key);
}

// Checked fields of runs.json: nlohmann's get<int>() reads 4294967298 as 2 and 2.7 as 2, and
// get<std::uint64_t>() reads -1 as 2^64 - 1, so a count must be an integer in its type's range
// (at least `minimum`) and a time a finite number of seconds >= 0.
template <typename T>
T integerField(const nlohmann::json& object, const char* key, T minimum = 0) {
  const nlohmann::json& value = member(object, key);
  const auto bad = [&](const std::string& why) {
    return std::domain_error(std::string(key) + ": " + world::jsonText(value) + " " + why);
  };
  if (!value.is_number_integer()) throw bad("is not an integer");
  const bool negative = world::hasMinusSign(value);
  if (negative && value.get<std::int64_t>() == 0)
    throw std::domain_error(std::string(key) + ": " + world::kMinusZero);
  if (negative || value.get<std::uint64_t>() < static_cast<std::uint64_t>(minimum) ||
      value.get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<T>::max()))
    throw bad("is out of range");
  return value.get<T>();
}

double secondsField(const nlohmann::json& object, const char* key) {
  const nlohmann::json& value = member(object, key);
  // A bound far beyond any run (a time limit of 1e10 s is "none", and recorded so), so that sums
  // and means over a merge stay finite.
  constexpr double kMaxSeconds = 1e15;
  if (!value.is_number() || !(value.get<double>() >= 0.0 && value.get<double>() <= kMaxSeconds))
    throw std::domain_error(std::string(key) + ": " + world::jsonText(value) +
                            " is not a number of seconds in [0, 1e15]");
  return value.get<double>();
}

bool booleanField(const nlohmann::json& object, const char* key) {
  const nlohmann::json& value = member(object, key);
  if (!value.is_boolean())
    throw std::domain_error(std::string(key) + ": " + world::jsonText(value) + " is not a boolean");
  return value.get<bool>();
}

// Text of the file that ends up in the reports (summary.md, runs.csv, the OMPL logs) and on the
// terminal: it may be empty, but never hold a control character or bytes that are not UTF-8, nor
// be longer than kMaxRunText (a runs.json this program wrote never does; a forged one could drive
// the terminal, break a report's lines, or give runs.csv a field that Python's csv module, and so
// the plot script, refuses: its limit is 131 072 characters).
constexpr std::size_t kMaxRunText = 4096;

std::string textField(const nlohmann::json& object, const char* key) {
  const nlohmann::json& value = member(object, key);
  if (!value.is_string())
    throw std::domain_error(std::string(key) + ": " + world::jsonText(value) + " is not a string");
  const std::string text = value.get<std::string>();
  if (text.size() > kMaxRunText)
    throw std::domain_error(std::string(key) + ": a text of " + std::to_string(text.size()) +
                            " bytes, more than the " + std::to_string(kMaxRunText) +
                            " a run's text may hold");
  if (printable(text) != text)
    throw std::domain_error(std::string(key) + ": '" + printable(text) +
                            "' holds a control character or bytes that are not UTF-8");
  return text;
}

// One of `names` (a label the reports print as it is).
std::string nameField(const nlohmann::json& object, const char* key,
                      const std::vector<std::string>& names) {
  const std::string text = textField(object, key);
  if (std::find(names.begin(), names.end(), text) != names.end()) return text;
  std::vector<std::string> quoted;  // statuses hold spaces ("exact solution")
  for (const std::string& n : names) quoted.push_back("'" + n + "'");
  throw std::domain_error(std::string(key) + ": '" + text + "' is not one of " +
                          joinedNames(quoted));
}

// Every member of `object` is one of `known` (a misspelt field was taken as missing, and its
// value lost without a word).
void knownFieldsOnly(const nlohmann::json& object, const std::vector<std::string>& known) {
  for (const auto& item : object.items())
    if (std::find(known.begin(), known.end(), item.key()) == known.end())
      throw std::domain_error("'" + item.key() + "' is not a field (fields: " + joinedNames(known) +
                              ")");
}

const std::vector<std::string>& runFields() {
  static const std::vector<std::string> fields = [] {
    std::vector<std::string> out = {"env",
                                    "objects",
                                    "method",
                                    "mcr",
                                    "run",
                                    "seed",
                                    "solved",
                                    "valid",
                                    "status",
                                    "invalid_reason",
                                    "seconds",
                                    "time_limit",
                                    "overrun",
                                    "moves",
                                    "first_seconds",
                                    "first_moves",
                                    "moves_reference",
                                    "moves_reference_exact",
                                    "duration",
                                    "primitive_seconds",
                                    "plan_digest"};
    for (const PlannerCounter& counter : plannerCounters()) out.push_back(counter.name);
    return out;
  }();
  return fields;
}

// A run's fields agree with each other as the runner writes them (runner.cpp): a forged or
// edited run that contradicts itself (first_moves 50 of a 2-move plan, a first solution after
// the run's end, a time far past its limit without an overrun) made the summary's means wrong.
void checkRunIsConsistent(const RunRecord& r) {
  const auto contradiction = [](const std::string& what) { throw std::domain_error(what); };
  if (r.planner.firstSolutionSeconds > r.seconds)
    contradiction("first_seconds " + decimalText(r.planner.firstSolutionSeconds) +
                  " is after the run's end (seconds " + decimalText(r.seconds) + ")");
  if (r.planner.primitiveSeconds > r.seconds)
    contradiction("primitive_seconds " + decimalText(r.planner.primitiveSeconds) +
                  " is more than the run's seconds " + decimalText(r.seconds));
  const double overrun = r.timeLimit > 0 ? std::max(0.0, r.seconds - r.timeLimit) : 0.0;
  if (std::abs(r.overrun - overrun) > 1e-9 * std::max(1.0, r.seconds))
    contradiction("overrun " + decimalText(r.overrun) + " is not seconds - time_limit (" +
                  decimalText(overrun) + ")");
  if (r.solved && r.planner.firstSolutionMoves < static_cast<std::uint64_t>(r.moves))
    contradiction("first_moves " + std::to_string(r.planner.firstSolutionMoves) +
                  " is fewer than the improved plan's moves " + std::to_string(r.moves));
  if (r.solved && r.planDigest.empty()) contradiction("a solved run has an empty plan_digest");
  // The runner writes a digest of 16 hexadecimal digits (runner.cpp, planDigest()).
  if (!r.planDigest.empty() && r.planDigest.size() != 16)
    contradiction("plan_digest has " + std::to_string(r.planDigest.size()) +
                  " digits; the runner writes 16");
  // A reference above 0 means an object is away from its goal, so a plan moves it. A reference
  // above the moves is no contradiction (move_reference.hpp: other paths may beat it).
  if (r.solved && r.moves == 0 && r.movesReference > 0)
    contradiction("a solved run of 0 moves, though moves_reference " +
                  std::to_string(r.movesReference) +
                  " says objects are away from their goals (each must move)");
  if (r.valid && !r.invalidReason.empty()) contradiction("a valid run has an invalid_reason");
}

}  // namespace

BenchmarkRuns runsFromJson(const std::string& text, const std::string& source) {
  const nlohmann::json doc = world::parseJson(text, source);
  if (!doc.is_object() || !doc.contains("runs") || !doc["runs"].is_array())
    throw Error(ErrorKind::Schema, source, "expected an object with a \"runs\" array");
  BenchmarkRuns out;
  try {
    knownFieldsOnly(doc, {"protocols", "runs"});
  } catch (const std::exception& e) {
    throw Error(ErrorKind::Schema, source, e.what());
  }
  if (doc.contains("protocols")) {
    try {
      for (const auto& p : doc.at("protocols")) {
        knownFieldsOnly(p, {"version", "git_commit", "seed", "time_limit", "work_limit",
                            "runs_per_cell", "roadmap_vertices", "improve_seconds"});
        BenchmarkProtocol protocol;
        protocol.version = textField(p, "version");
        protocol.commit = p.contains("git_commit") ? textField(p, "git_commit") : "unknown";
        protocol.seed = integerField<std::uint64_t>(p, "seed");
        protocol.timeLimit = secondsField(p, "time_limit");
        protocol.workLimit = integerField<std::uint64_t>(p, "work_limit");
        protocol.runsPerCell = integerField<int>(p, "runs_per_cell", 1);
        protocol.roadmapVertices = integerField<int>(p, "roadmap_vertices");
        // Files from before plan improvement: the first solution was the plan.
        protocol.improveSeconds = !p.contains("improve_seconds") ? 0.0
                                  : member(p, "improve_seconds") == "inf"
                                      ? std::numeric_limits<double>::infinity()
                                      : secondsField(p, "improve_seconds");
        out.protocols.push_back(protocol);
      }
    } catch (const std::exception& e) {  // nlohmann's errors and the checks above
      throw Error(ErrorKind::Schema, source, std::string("protocols: ") + e.what());
    }
  }
  std::size_t index = 0;
  for (const auto& row : doc["runs"]) {
    try {
      knownFieldsOnly(row, runFields());
      RunRecord r;
      r.env = textField(row, "env");
      r.objects = integerField<int>(row, "objects", 1);
      r.method = textField(row, "method");
      // Files from before the option existed: every MCR query was greedy.
      r.mcr = row.contains("mcr")
                  ? textField(row, "mcr")
                  : (usesMcr(r.method) ? mcr::strategyName(mcr::Strategy::Greedy) : "");
      r.run = integerField<int>(row, "run");
      r.seed = integerField<std::uint64_t>(row, "seed");
      r.solved = booleanField(row, "solved");
      r.valid = booleanField(row, "valid");
      r.status = nameField(row, "status", runStatusNames());
      r.invalidReason = textField(row, "invalid_reason");
      r.seconds = secondsField(row, "seconds");
      r.timeLimit = secondsField(row, "time_limit");
      r.overrun = secondsField(row, "overrun");
      r.moves = integerField<int>(row, "moves");
      // Files from before plan improvement: the first solution was the plan, nothing timed.
      r.planner.firstSolutionSeconds =
          row.contains("first_seconds") ? secondsField(row, "first_seconds") : r.seconds;
      r.planner.firstSolutionMoves = row.contains("first_moves")
                                         ? integerField<std::uint64_t>(row, "first_moves")
                                         : static_cast<std::uint64_t>(r.moves);
      r.movesReference = row.contains("moves_reference") ? integerField<int>(row, "moves_reference") : 0;
      r.movesReferenceExact = !row.contains("moves_reference_exact") ||
                              booleanField(row, "moves_reference_exact");
      r.duration = row.contains("duration") ? secondsField(row, "duration") : 0.0;
      r.planner.primitiveSeconds = secondsField(row, "primitive_seconds");
      for (const PlannerCounter& counter : plannerCounters())
        r.planner.*counter.value = integerField<std::uint64_t>(row, counter.name);
      // What the runner writes: a run is solved exactly when its plan is valid, and only an
      // exact solution has a plan to be valid.
      if (r.solved != r.valid)
        throw std::domain_error(std::string("solved is ") + (r.solved ? "true" : "false") +
                                " but valid is " + (r.valid ? "true" : "false"));
      if (r.valid && r.status != toString(PlannerStatus::ExactSolution))
        throw std::domain_error("valid is true but status is '" + r.status + "'");
      r.planDigest = textField(row, "plan_digest");
      if (r.planDigest.find_first_not_of("0123456789abcdef") != std::string::npos)
        throw std::domain_error("plan_digest: '" + r.planDigest + "' is not hexadecimal");
      checkRunIsConsistent(r);
      out.records.push_back(std::move(r));
    } catch (const std::exception& e) {  // nlohmann's errors and the checks above
      throw Error(ErrorKind::Schema, source, "runs[" + std::to_string(index) + "]: " + e.what());
    }
    ++index;
  }
  return out;
}

std::string summaryMarkdown(const std::vector<RunRecord>& records, const BenchmarkInfo& info) {
  std::ostringstream out;
  out << "# Benchmark summary\n\n";
  if (!info.command.empty()) out << "Command: `" << info.command << "`\n\n";
  out << "Machine: " << info.host << "; started " << info.startedAt << "; total wall time "
      << fixed(info.totalSeconds, 1) << " s.\n\n";
  if (info.protocols.size() == 1) {
    out << "Protocol: " << info.protocols.front().describe() << ".\n\n";
  } else if (info.protocols.empty()) {
    out << "Protocol: unknown (merged from results that do not record theirs).\n\n";
  } else {
    out << "Protocols: MIXED (merged with --allow-mixed); these runs are not comparable as one "
           "benchmark:\n\n";
    for (const BenchmarkProtocol& p : info.protocols) out << "- " << p.describe() << "\n";
    out << "\n";
  }
  if (!info.precomputeSeconds.empty()) {
    out << "Environment precomputation (roadmap, grasps, labels), excluded from run times:\n\n";
    for (const auto& [env, s] : info.precomputeSeconds)
      out << "- " << env << ": " << fixed(s, 2) << " s\n";
    out << "\n";
  }
  int invalid = 0;
  for (const auto& r : records) invalid += r.invalidPlan() ? 1 : 0;
  out << "Invalid plans (returned but rejected by the validator): " << invalid << "\n\n";
  std::string env;
  for (const CellSummary& c : summarize(records)) {
    if (c.env != env) {
      env = c.env;
      out << "\n## " << env << "\n\n"
          << "| method | k | runs | success | mean time (s) | median time (s) | mean moves | "
             "first moves | reference | moves / reference | motion (s) | max overrun (s) |\n"
          << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    }
    out << "| " << c.label() << " | " << c.objects << " | " << c.runs << " | "
        << fixed(100.0 * c.successRatio, 0) << " % | " << fixed(c.meanSeconds, 3) << " | "
        << fixed(c.medianSeconds, 3) << " | " << (c.solved ? fixed(c.meanMoves, 1) : "-") << " | "
        << (c.solved ? fixed(c.meanFirstMoves, 1) : "-") << " | "
        << (c.solved ? fixed(c.meanReference, 1) : "-") << " | "
        << (c.solved && c.meanReference > 0 ? fixed(c.meanMoves / c.meanReference, 2) : "-")
        << " | " << (c.solved ? fixed(c.meanDuration, 1) : "-") << " | "
        << fixed(c.maxOverrun, 3) << " |\n";
  }
  return out.str();
}

std::string omplLog(const std::string& env, int objects, const std::vector<RunRecord>& records,
                    const BenchmarkInfo& info) {
  std::vector<RunRecord> mine;
  for (const auto& r : records)
    if (r.env == env && r.objects == objects) mine.push_back(r);
  const std::vector<Configuration> planners = configurations(mine);
  std::size_t maxRuns = 0;
  for (const auto& p : planners)
    maxRuns = std::max<std::size_t>(
        maxRuns,
        std::count_if(mine.begin(), mine.end(), [&](const RunRecord& r) { return isOf(r, p); }));
  // Columns that identify the experiment or the planner rather than the run.
  const auto perRun = [](const Column& c) {
    const std::string name = c.name;
    return name != "env" && name != "objects" && name != "method" && name != "mcr";
  };

  std::ostringstream out;
  const BenchmarkProtocol protocol =
      info.protocols.empty() ? BenchmarkProtocol() : info.protocols.front();
  // The version is one token (the statistics script keeps the line's last): 0.1.0+<commit>.
  out << "rearrange version " << kVersion
      << (std::string(kGitCommit) == "unknown" ? std::string() : std::string("+") + kGitCommit)
      << "\n";
  // One experiment per (environment, k): Planner Arena compares the planners of one experiment.
  out << "Experiment rearrange_" << env << "_k" << objects << "\n";
  out << "2 experiment properties\n";
  out << "environment STRING = " << env << "\n";
  out << "objects INTEGER = " << objects << "\n";
  out << "Running on " << (info.host.empty() ? "unknown" : info.host) << "\n";
  out << "Starting at " << info.startedAt << "\n";
  out << "<<<|\n" << omplField(info.command) << "\n|>>>\n";
  out << protocol.seed << " is the random seed\n";
  out << fixed(protocol.timeLimit, 3) << " seconds per run\n";
  out << "0 MB per run\n";
  out << maxRuns << " runs per planner\n";
  out << fixed(info.totalSeconds, 3) << " seconds spent to collect the data\n";
  out << "0 enum types\n";
  out << planners.size() << " planners\n";
  const auto& cols = columns();
  for (const auto& planner : planners) {
    out << planner.first << "\n";
    // The MCR strategy is a setting of the planner: ompl_benchmark_statistics keeps one planner
    // configuration per (name, settings).
    if (planner.second.empty()) {
      out << "0 common properties\n";
    } else {
      out << "1 common properties\n";
      out << "mcr STRING = " << planner.second << "\n";
    }
    out << std::count_if(cols.begin(), cols.end(), perRun) << " properties for each run\n";
    for (const auto& c : cols)
      if (perRun(c)) out << c.name << " " << c.omplType << "\n";
    std::vector<const RunRecord*> runs;
    for (const auto& r : mine)
      if (isOf(r, planner)) runs.push_back(&r);
    out << runs.size() << " runs\n";
    for (const RunRecord* r : runs) {
      for (const auto& c : cols)
        if (perRun(c)) out << omplField(c.text(*r)) << "; ";
      out << "\n";
    }
    out << ".\n";
  }
  return out.str();
}

void printSummaryTable(std::ostream& out, const std::vector<RunRecord>& records) {
  const std::vector<CellSummary> cells = summarize(records);
  int width = 12, envWidth = 10;  // the longest entry and a space
  for (const CellSummary& c : cells) {
    width = std::max(width, static_cast<int>(c.label().size()) + 1);
    envWidth = std::max(envWidth, static_cast<int>(c.env.size()) + 1);
  }
  out << std::left << std::setw(envWidth) << "env" << std::setw(width) << "method" << std::right
      << std::setw(4) << "k" << std::setw(6) << "runs" << std::setw(9) << "success" << std::setw(11)
      << "mean s" << std::setw(11) << "median s" << std::setw(8) << "moves" << std::setw(8)
      << "first" << std::setw(6) << "ref" << std::setw(10) << "motion s"
      << "\n";
  for (const CellSummary& c : cells) {
    out << std::left << std::setw(envWidth) << c.env << std::setw(width) << c.label() << std::right
        << std::setw(4) << c.objects << std::setw(6) << c.runs << std::setw(8)
        << fixed(100.0 * c.successRatio, 0) << "%" << std::setw(11) << fixed(c.meanSeconds, 3)
        << std::setw(11) << fixed(c.medianSeconds, 3) << std::setw(8)
        << (c.solved ? fixed(c.meanMoves, 1) : "-") << std::setw(8)
        << (c.solved ? fixed(c.meanFirstMoves, 1) : "-") << std::setw(6)
        << (c.solved ? fixed(c.meanReference, 1) : "-") << std::setw(10)
        << (c.solved ? fixed(c.meanDuration, 1) : "-") << "\n";
  }
}

void writeReports(const std::string& dir, const std::vector<RunRecord>& records,
                  const BenchmarkInfo& info) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error(ErrorKind::Io, dir, "cannot create directory: " + ec.message());
  const std::filesystem::path base(dir);
  std::vector<std::pair<std::string, int>> cells;
  for (const RunRecord& r : records)
    if (std::find(cells.begin(), cells.end(), std::make_pair(r.env, r.objects)) == cells.end())
      cells.emplace_back(r.env, r.objects);
  const std::vector<std::string> files = reportFiles(cells);
  std::vector<std::pair<std::string, std::string>> reports = {
      {files[0], runsToCsv(records)},
      {files[1], runsToJson(records, info.protocols)},
      {files[2], summaryMarkdown(records, info)}};
  for (std::size_t i = 0; i < cells.size(); ++i)
    reports.emplace_back(files[3 + i], omplLog(cells[i].first, cells[i].second, records, info));
  for (auto& report : reports) report.first = (base / report.first).string();
  // One set: a full disk left the new runs.csv beside an earlier bench's runs.json. The user
  // named the folder, not a link someone put in it: a link is replaced, not followed.
  writeFilesAtomically(reports, Links::NoFollow);
}

std::string omplLogName(const std::string& env, int objects) {
  return env + "-k" + std::to_string(objects) + ".log";
}

std::vector<std::string> reportFiles(const std::vector<std::pair<std::string, int>>& cells) {
  std::vector<std::string> files = {"runs.csv", "runs.json", "summary.md"};
  for (const auto& [env, objects] : cells) files.push_back(omplLogName(env, objects));
  return files;
}

}  // namespace rearrange::bench
