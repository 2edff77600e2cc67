#pragma once
/// @file
/// Writers of benchmark results. Every file is written atomically (temporary name, then rename).
///  - runs.csv / runs.json: one row per run (every RunRecord field).
///  - summary.md: per cell success ratio, mean time (failures at their stopping time), median
///    time, mean moves over solved runs.
///  - <env>.log: an OMPL benchmark log that `ompl_benchmark_statistics` loads into its SQLite
///    database (planners = methods, with the MCR mode as the planner property `mcr` of those that
///    make MCR queries; k is the run property `objects`).
///  - a plain-text table for the terminal.

#include <iosfwd>
#include <string>
#include <vector>

#include "rearrange/bench/run_record.hpp"

namespace rearrange::bench {

/// Facts about the benchmark as a whole, written into logs and summaries.
struct BenchmarkInfo {
  std::string command;    ///< the command line that produced the results
  std::string host;       ///< machine name
  std::string startedAt;  ///< local date and time, "YYYY-MM-DD HH:MM:SS"
  std::uint64_t seed = 0;
  double timeLimit = 0.0;  ///< seconds per run
  std::string mcr;         ///< MCR mode given to the methods ("" if not one: bench merge)
  int runsPerCell = 0;
  double totalSeconds = 0.0;  ///< wall time of the whole benchmark
  std::vector<std::pair<std::string, double>> precomputeSeconds;  ///< per environment
};

std::string runsToCsv(const std::vector<RunRecord>& records);
std::string runsToJson(const std::vector<RunRecord>& records);
/// Parses what runsToJson wrote (for `bench merge`); throws Error(Parse/Schema, source, ...).
std::vector<RunRecord> runsFromJson(const std::string& text, const std::string& source);
std::string summaryMarkdown(const std::vector<RunRecord>& records, const BenchmarkInfo& info);
/// The OMPL benchmark log of one environment's runs.
std::string omplLog(const std::string& env, const std::vector<RunRecord>& records,
                    const BenchmarkInfo& info);
/// A fixed-width table of the cell summaries, for stdout.
void printSummaryTable(std::ostream& out, const std::vector<RunRecord>& records);

/// Writes runs.csv, runs.json, summary.md and one <env>.log per environment into `dir`
/// (created if missing).
void writeReports(const std::string& dir, const std::vector<RunRecord>& records,
                  const BenchmarkInfo& info);

}  // namespace rearrange::bench
