#pragma once
/// @file
/// One CSV field as every CSV the project writes holds it (runs.csv, `rearrange export --format
/// csv`): RFC 4180 quoting, and text a spreadsheet would run as a formula neutralised. Names in
/// those files come from input files (objects, joints, environments), so a comma, a quote or a
/// line break in one must not forge columns or rows.

#include <cstdlib>
#include <string>

namespace rearrange {

/// Where the text of a CSV field starts for a spreadsheet, past the blanks it skips before a
/// formula: spaces, and the Unicode ones (U+00A0 no-break space, U+2000 to U+200B, U+3000
/// ideographic space, U+FEFF): a field "<U+00A0>=1+1" was written as it was.
inline std::size_t csvTextStart(const std::string& text) {
  const auto at = [&](std::size_t i, const char* bytes) { return text.compare(i, 3, bytes) == 0; };
  std::size_t i = 0;
  while (i < text.size()) {
    if (text[i] == ' ') {
      i += 1;
    } else if (text.compare(i, 2, "\xc2\xa0") == 0) {
      i += 2;
    } else if (i + 2 < text.size() && text.compare(i, 2, "\xe2\x80") == 0 &&
               static_cast<unsigned char>(text[i + 2]) <= 0x8b) {
      i += 3;
    } else if (at(i, "\xe3\x80\x80") || at(i, "\xef\xbb\xbf")) {
      i += 3;
    } else {
      break;
    }
  }
  return i;
}

/// `text` as a CSV field: quoted ("" for a quote) when it holds a comma, a quote, CR or LF, or
/// when it starts with = + - @, a tab or CR, or their fullwidth forms (U+FF1D, U+FF0B, U+FF0D,
/// U+FF20), after any blanks (csvTextStart()), and is not a number, in which case a ' goes first
/// (what OWASP recommends against formula injection: the cell shows the text, it computes
/// nothing). Spreadsheets skip leading spaces before a formula: " =1+1" computed.
inline std::string csvField(const std::string& text) {
  const auto isNumber = [&] {
    char* end = nullptr;
    std::strtod(text.c_str(), &end);
    return !text.empty() && end == text.c_str() + text.size();
  };
  const std::size_t first = csvTextStart(text);
  const auto fullwidth = [&](const char* bytes) { return text.compare(first, 3, bytes) == 0; };
  const bool formula = first < text.size() &&
                       (std::string("=+-@\t\r").find(text[first]) != std::string::npos ||
                        fullwidth("\xef\xbc\x9d") || fullwidth("\xef\xbc\x8b") ||
                        fullwidth("\xef\xbc\x8d") || fullwidth("\xef\xbc\xa0")) &&
                       !isNumber();
  if (!formula && text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = formula ? "\"'" : "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

}  // namespace rearrange
