#pragma once
/// @file
/// One CSV field as every CSV the project writes holds it (runs.csv, `rearrange export --format
/// csv`): RFC 4180 quoting, and text a spreadsheet would run as a formula neutralised. Names in
/// those files come from input files (objects, joints, environments), so a comma, a quote or a
/// line break in one must not forge columns or rows.

#include <cstdlib>
#include <string>

namespace rearrange {

/// `text` as a CSV field: quoted ("" for a quote) when it holds a comma, a quote, CR or LF, or
/// when it starts with = + - @ or a tab, after any spaces, and is not a number, in which case a '
/// goes first (what OWASP recommends against formula injection: the cell shows the text, it
/// computes nothing). Spreadsheets skip leading spaces before a formula: " =1+1" computed.
inline std::string csvField(const std::string& text) {
  const auto isNumber = [&] {
    char* end = nullptr;
    std::strtod(text.c_str(), &end);
    return !text.empty() && end == text.c_str() + text.size();
  };
  const std::size_t first = text.find_first_not_of(' ');
  const bool formula = first != std::string::npos &&
                       std::string("=+-@\t").find(text[first]) != std::string::npos && !isNumber();
  if (!formula && text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = formula ? "\"'" : "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

}  // namespace rearrange
