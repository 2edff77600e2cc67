#pragma once
// The one parser of the CLI's numeric and list options. Every number on the command line either
// means what it says or the command exits 2 naming the option: the whole text must be the number in
// plain decimal notation (no "10s", no empty value, no hex: "0x10" and "0x1p3" are refused by
// integer and real options alike), an integer must be in its range (an unsigned option refuses
// "-1" instead of wrapping it to 2^64 - 1), a number of either kind takes no sign where it
// cannot be negative ("-0", "+2"), a real has digits before and after any point ("5.", ".5e1"
// are refused, as in JSON), is finite, in its range and not so small that it reads as another
// number ("1e-320"), and a time limit is >= 0 seconds where 0, "inf" and anything too large for
// the clock mean no limit.
// The add*() functions parse while CLI11 reads the command line; the Error they raise exits 2
// before the command starts.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "rearrange/core/decimal.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/planners/method_factory.hpp"

namespace rearrange::cli {

/// Most roadmap vertices an option may ask for: far beyond any benchmark's 3000; 100 000 take a
/// roadmap build about 26 s on two cores, and their labels grow with them (1 000 000, the bound
/// before, took minutes).
constexpr int kMaxRoadmapVertices = 100000;

/// Refuses the sign of a number that cannot be negative, integer or real (as in JSON files):
/// "+2" and "-0" have one ("-0/2" ran shard 0, a time limit of "-0" was none); "-1" is left to
/// the caller's range check. `range` ends the message.
/// @throws Error(InvalidArgument, name).
inline void refuseSign(const std::string& name, const std::string& text, const std::string& range) {
  if (text.size() < 2 || (text[0] != '+' && text[0] != '-') || !isDecimal(text.substr(1))) return;
  if (text[0] == '-' && decimalValue(text) != 0.0) return;
  throw Error(ErrorKind::InvalidArgument, name,
              "'" + text + "' has a sign; the option takes digits alone" + range);
}

/// The refusal of a nonzero decimal that strtod cannot read as written (underflows()).
inline Error underflowError(const std::string& name, const std::string& text,
                            const std::string& range) {
  return Error(ErrorKind::InvalidArgument, name,
               "'" + text + "' is out of range: " + underflowReason() + range);
}

/// `text` as an integer of type T in [min, max].
/// @throws Error(InvalidArgument, name) otherwise.
template <typename T>
T parseInteger(const std::string& name, const std::string& text, T min, T max) {
  static_assert(std::is_integral<T>::value, "integers only");
  const auto range = [&] {
    return " (an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "])";
  };
  const bool sign = !text.empty() && (text[0] == '+' || text[0] == '-');
  bool nonNegative = true;
  if constexpr (std::is_signed<T>::value) nonNegative = min >= 0;
  if (nonNegative) {
    refuseSign(name, text, range());
    // "-1" of an unsigned option wrapped to 2^64 - 1.
    if (sign && text.size() > 1 && text.find_first_not_of("0123456789", 1) == std::string::npos)
      throw Error(ErrorKind::InvalidArgument, name, "'" + text + "' is out of range" + range());
  }
  T value{};
  const char* begin = text.data() + (sign && text[0] == '+' ? 1 : 0);
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(begin, end, value);
  if (begin == end || stop != end ||
      (error != std::errc() && error != std::errc::result_out_of_range))
    throw Error(ErrorKind::InvalidArgument, name, "'" + text + "' is not an integer" + range());
  if (error == std::errc::result_out_of_range || value < min || value > max)
    throw Error(ErrorKind::InvalidArgument, name, "'" + text + "' is out of range" + range());
  return value;
}

/// `text` as a finite real in [min, max].
/// @throws Error(InvalidArgument, name) otherwise.
inline double parseReal(const std::string& name, const std::string& text, double min, double max) {
  const double value = decimalValue(text);
  const std::string range =
      " (a decimal number in [" + decimalText(min) + ", " + decimalText(max) + "])";
  if (min >= 0.0) refuseSign(name, text, range);
  if (std::isnan(value))
    throw Error(ErrorKind::InvalidArgument, name, "'" + text + "' is not a number" + range);
  if (underflows(text, value)) throw underflowError(name, text, range);
  if (!std::isfinite(value) || !(value >= min && value <= max))
    throw Error(ErrorKind::InvalidArgument, name, "'" + text + "' is out of range" + range);
  return value;
}

/// `text` as seconds: a decimal >= 0 or "inf" (infinity); NaN and negative values are refused
/// with `meaning` (what 0 and inf mean for the option) in the message.
/// @throws Error(InvalidArgument, name) otherwise.
inline double parseSecondsOrInfinity(const std::string& name, const std::string& text,
                                     const std::string& meaning) {
  const double seconds = text == "inf" ? std::numeric_limits<double>::infinity() : decimalValue(text);
  const std::string range = " (seconds >= 0; " + meaning + ")";
  refuseSign(name, text, range);
  if (std::isnan(seconds))
    throw Error(
        ErrorKind::InvalidArgument, name,
        "'" + text + "' is not a number of seconds in decimal notation (>= 0; " + meaning + ")");
  if (underflows(text, seconds)) throw underflowError(name, text, range);
  if (seconds < 0.0)
    throw Error(ErrorKind::InvalidArgument, name, "'" + text + "' is negative" + range);
  return seconds;
}

/// `text` as a time limit in seconds: a decimal >= 0 or "inf"; 0 and infinity (or any limit too
/// large for the clock, which Termination treats as none) mean no limit, returned as 0.
/// @throws Error(InvalidArgument, name) otherwise.
inline double parseSeconds(const std::string& name, const std::string& text) {
  const double seconds = parseSecondsOrInfinity(name, text, "0 or inf: no limit");
  return std::isinf(seconds) ? 0.0 : seconds;
}

/// Adds `name`, an integer option of type T in [min, max], storing into `target`.
template <typename T>
CLI::Option* addInteger(CLI::App& app, const std::string& name, T& target, const std::string& help,
                        T min = std::numeric_limits<T>::min(),
                        T max = std::numeric_limits<T>::max()) {
  return app
      .add_option_function<std::string>(
          name,
          [&target, name, min, max](const std::string& text) {
            target = parseInteger<T>(name, text, min, max);
          },
          help)
      ->default_str(std::to_string(target));
}

/// Adds `name`, a real option read from its text by `parse`, storing into `target`; the help
/// shows target's value as the default.
inline CLI::Option* addParsedReal(CLI::App& app, const std::string& name, double& target,
                                  const std::string& help,
                                  std::function<double(const std::string&)> parse) {
  std::ostringstream shown;
  shown << target;
  return app
      .add_option_function<std::string>(
          name, [&target, parse](const std::string& text) { target = parse(text); }, help)
      ->default_str(shown.str());
}

/// Adds `name`, a finite real option in [min, max], storing into `target`.
inline CLI::Option* addReal(CLI::App& app, const std::string& name, double& target,
                            const std::string& help, double min, double max) {
  return addParsedReal(app, name, target, help, [name, min, max](const std::string& text) {
    return parseReal(name, text, min, max);
  });
}

/// Adds `name`, a time limit in seconds (see parseSeconds()), storing into `target`.
inline CLI::Option* addSeconds(CLI::App& app, const std::string& name, double& target,
                               const std::string& help) {
  return addParsedReal(app, name, target, help,
                       [name](const std::string& text) { return parseSeconds(name, text); });
}

/// `--improve SEC`: the time the method may spend improving its first solution
/// (planners/plan_improvement.hpp), within its time limit.
inline CLI::Option* addImproveOption(CLI::App& app, double& target) {
  // inf stays infinite here: no deadline, the improvement runs until nothing shortens the plan
  // (a time limit still ends it).
  return addParsedReal(
      app, "--improve", target,
      "Seconds to shorten the first solution (fewer object moves, shorter arm motions) within the "
      "time limit; 0: keep the first solution, inf: until nothing shortens it",
      [](const std::string& text) {
        return parseSecondsOrInfinity("--improve", text,
                                      "0: keep the first solution, inf: no bound");
      });
}

/// `--mcr NAME`: the MCR strategy of the methods that make MCR queries and of every improvement.
inline CLI::Option* addMcrOption(CLI::App& app, std::string& target) {
  return app
      .add_option("--mcr", target,
                  "MCR queries of " + joinedNames(mcrMethodNames()) +
                      " and of every improvement: greedy or exact")
      ->capture_default_str();
}

/// Refuses an `--mcr` given on the command line (`option` counted it) that would change nothing:
/// none of `methods` makes MCR queries and `improveSeconds` (0) turns off the improvement, whose
/// arrangement shortcuts make them.
/// @throws Error (InvalidArgument, "--mcr").
inline void checkMcrTakesEffect(const CLI::Option& option, const std::vector<std::string>& methods,
                                double improveSeconds) {
  if (option.count() == 0 || improveSeconds > 0.0) return;
  for (const std::string& method : methods)
    if (usesMcr(method)) return;
  throw Error(ErrorKind::InvalidArgument, "--mcr",
              "it changes nothing here: " + joinedNames(methods) +
                  " make no MCR queries and --improve 0 turns off the improvement, which would");
}

/// The non-empty items of a comma-separated list.
inline std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

/// The check of every comma-separated list option (--env, --objects, --methods): no empty item
/// (`--env ''` would silently mean the defaults, `a,,b` is a typo) and no item twice (it would run
/// everything twice).
inline CLI::Validator listOfDistinctItems() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::vector<std::string> seen;
        std::stringstream in(text + ",");  // a trailing comma leaves an empty last item
        for (std::string item; std::getline(in, item, ',');) {
          if (item.empty()) return "'" + text + "' has an empty item; give values comma-separated";
          if (std::find(seen.begin(), seen.end(), item) != seen.end())
            return "'" + item + "' is given twice";
          seen.push_back(item);
        }
        return "";
      },
      "LIST");
}

/// The object counts of `--objects` (1..100000); a count given twice ("2,02") is refused, as
/// listOfDistinctItems() refuses a repeated item.
inline std::vector<int> parseObjectCounts(const std::string& text) {
  std::vector<int> out;
  for (const std::string& item : splitList(text)) {
    const int k = parseInteger("--objects", item, 1, 100000);
    if (std::find(out.begin(), out.end(), k) != out.end())
      throw Error(ErrorKind::InvalidArgument, "--objects",
                  "'" + item + "' is " + std::to_string(k) + ", given already");
    out.push_back(k);
  }
  return out;
}

/// `--shard I/N`: shard I (0 <= I < N) of N.
inline std::pair<int, int> parseShard(const std::string& text) {
  const auto slash = text.find('/');
  if (slash == std::string::npos)
    throw Error(ErrorKind::InvalidArgument, "--shard", "'" + text + "' is not I/N with 0 <= I < N");
  const int n = parseInteger("--shard", text.substr(slash + 1), 1, 1000000);
  const int i = parseInteger("--shard", text.substr(0, slash), 0, n - 1);
  return {i, n};
}

}  // namespace rearrange::cli
