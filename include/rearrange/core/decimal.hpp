#pragma once
/// @file
/// Numbers in plain decimal notation: the one rule for every number a user writes outside JSON
/// (command-line options, SRDF attributes), and how messages print numbers back. strtod() alone
/// would also take hex ("0x1p3"), "inf", "nan" and leading spaces.

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

namespace rearrange {

/// True when `text` is a number in plain decimal notation: an optional sign, digits with an
/// optional fraction of digits after the point, an optional exponent ("12", "-0.5", "1e-5"), as
/// JSON writes numbers: ".5" and "5." are not ("5." was taken by a real option and refused by an
/// integer one).
inline bool isDecimal(const std::string& text) {
  std::size_t i = !text.empty() && (text[0] == '+' || text[0] == '-') ? 1 : 0;
  const auto digits = [&] {
    const std::size_t from = i;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) ++i;
    return i - from;
  };
  if (digits() == 0) return false;
  if (i < text.size() && text[i] == '.') {
    ++i;
    if (digits() == 0) return false;
  }
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
    if (digits() == 0) return false;
  }
  return i == text.size();
}

/// `text` as a number, the whole text in plain decimal notation (isDecimal()); NaN if it is not
/// one. A decimal beyond the range of double is infinite.
inline double decimalValue(const std::string& text) {
  if (!isDecimal(text)) return std::nan("");
  char* stop = nullptr;
  const double value = std::strtod(text.c_str(), &stop);
  return stop == text.c_str() + text.size() ? value : std::nan("");
}

/// True when the decimal `text`, read as `value`, is not zero but lies below the smallest normal
/// double (about 2.2e-308) in magnitude: strtod then gives a subnormal of fewer digits, or 0, not
/// the number written ("1e-320" was taken as a time limit, and "1e-400" would be none).
inline bool underflows(const std::string& text, double value) {
  if (value != 0.0) return std::fpclassify(value) == FP_SUBNORMAL;
  const std::size_t exponent = text.find_first_of("eE");
  return text.substr(0, exponent).find_first_of("123456789") != std::string::npos;
}

/// True when `text` is how tools write a non-finite number: "nan", "inf" or "infinity" in any
/// case, with an optional sign. Readers say "not finite" for these rather than "not a number".
inline bool namesNonFinite(const std::string& text) {
  std::string word = text.substr(!text.empty() && (text[0] == '+' || text[0] == '-') ? 1 : 0);
  for (char& c : word) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return word == "nan" || word == "inf" || word == "infinity";
}

/// `value` as a message prints it: in the shortest of printf's "%g" forms of 6 or more
/// significant digits that reads back as `value`, so a user's own number reads as written ("60",
/// "0.1", "1e+300", "1000000.0000001") and a count up to 10^15 is exact.
inline std::string decimalText(double value) {
  char text[32];
  for (int digits = 6;; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, value);
    if (digits >= 17 || std::strtod(text, nullptr) == value) return text;
  }
}

/// Why a decimal that underflows() is refused: one text for the command line and the SRDF.
inline std::string underflowReason() {
  return "not 0 and below the smallest normal double (" +
         decimalText(std::numeric_limits<double>::min()) + "), it would not be read as written";
}

/// "V is out of range [MIN, MAX]": how a message says a number was refused for its range, every
/// number by decimalText(), so a value refused never prints as a bound it lies beyond
/// (1000000.0000001 was "1e+06 is out of range [1e-06, 1e+06]").
inline std::string outOfRange(double value, double min, double max) {
  return decimalText(value) + " is out of range [" + decimalText(min) + ", " + decimalText(max) +
         "]";
}

}  // namespace rearrange
