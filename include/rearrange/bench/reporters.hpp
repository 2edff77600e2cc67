#pragma once
/// @file
/// Writers of benchmark results. Every file is written atomically (temporary name, then rename).
///  - runs.csv / runs.json: one row per run (every RunRecord field).
///  - summary.md: per cell success ratio, mean time (failures at their stopping time), median
///    time, mean moves over solved runs.
///  - `<env>-k<k>.log`: one OMPL benchmark log per (environment, k), each one experiment
///    (`rearrange_<env>_k<k>`, with the experiment properties `environment` and `objects`), so
///    Planner Arena compares the methods on like instances; `ompl_benchmark_statistics` loads
///    them into its SQLite database (planners = methods, with the MCR strategy as the planner
///    property `mcr` of those that make MCR queries).
///  - a plain-text table for the terminal.

#include <cstdint>
#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

#include "rearrange/bench/run_record.hpp"
#include "rearrange/core/version.hpp"

namespace rearrange::bench {

/// What makes two benchmarks' runs comparable: `bench merge` refuses to mix runs made under
/// different protocols unless told to (--allow-mixed), and the summary states them.
struct BenchmarkProtocol {
  std::string version = kVersion;  ///< rearrange version that made the runs
  /// git commit of the build that made the runs ("unknown": none, or a file from before it was
  /// recorded). Recorded, not compared: runs of one version merge across commits.
  std::string commit = kGitCommit;
  std::uint64_t seed = 0;       ///< the user's seed (instances and methods derive from it)
  double timeLimit = 0.0;       ///< seconds per run (0: none)
  std::uint64_t workLimit = 0;  ///< work units per run (0: none)
  int runsPerCell = 0;          ///< instances per (env, k)
  int roadmapVertices = 0;      ///< arm roadmap samples (0: the environment's default)
  double improveSeconds = 0.0;  ///< plan improvement budget per run (0: none)

  bool operator==(const BenchmarkProtocol& o) const;
  bool operator!=(const BenchmarkProtocol& o) const { return !(*this == o); }
  /// "rearrange 0.1.0 (git 8c14883), seed 1, time limit 10 s per run, no work limit, 15 runs per
  /// cell, ...".
  std::string describe() const;
};

/// Facts about the benchmark as a whole, written into logs and summaries.
struct BenchmarkInfo {
  std::string command;    ///< the command line that produced the results
  std::string host;       ///< machine name
  std::string startedAt;  ///< local date and time, "YYYY-MM-DD HH:MM:SS"
  /// The protocol of the runs: one, or several for a merge made with --allow-mixed (empty: a
  /// merge of results that did not record theirs).
  std::vector<BenchmarkProtocol> protocols;
  double totalSeconds = 0.0;  ///< wall time of the whole benchmark
  std::vector<std::pair<std::string, double>> precomputeSeconds;  ///< per environment
};

/// The runs of a runs.json file with the protocols it records (empty for files written before
/// runs.json recorded them).
struct BenchmarkRuns {
  std::vector<BenchmarkProtocol> protocols;
  std::vector<RunRecord> records;
};

std::string runsToCsv(const std::vector<RunRecord>& records);
std::string runsToJson(const std::vector<RunRecord>& records,
                       const std::vector<BenchmarkProtocol>& protocols);
/// Parses what runsToJson wrote (for `bench merge`); throws Error(Parse/Schema, source, ...).
BenchmarkRuns runsFromJson(const std::string& text, const std::string& source);
std::string summaryMarkdown(const std::vector<RunRecord>& records, const BenchmarkInfo& info);
/// The OMPL benchmark log of the runs of environment `env` with `objects` objects: one
/// experiment.
std::string omplLog(const std::string& env, int objects, const std::vector<RunRecord>& records,
                    const BenchmarkInfo& info);
/// "<env>-k<objects>.log", the file of omplLog(env, objects, ...).
std::string omplLogName(const std::string& env, int objects);
/// A fixed-width table of the cell summaries, for stdout.
void printSummaryTable(std::ostream& out, const std::vector<RunRecord>& records);

/// The files writeReports() writes for runs of these (environment, k) cells: runs.csv, runs.json,
/// summary.md and one omplLogName() per cell (the CLI checks them before the benchmark runs).
std::vector<std::string> reportFiles(const std::vector<std::pair<std::string, int>>& cells);

/// Writes reportFiles() into `dir` (created if missing) as one set (writeFilesAtomically(): a
/// failure leaves every report as it was); a symbolic link where a report goes is replaced,
/// never written through (Links::NoFollow): the folder is named, not the link.
void writeReports(const std::string& dir, const std::vector<RunRecord>& records,
                  const BenchmarkInfo& info);

}  // namespace rearrange::bench
