#pragma once
/// @file
/// Text in UTF-16 or UTF-32, told apart from UTF-8 before a reader sees it: every text file the
/// project reads (robot XML, JSON, OBJ) is UTF-8, and their readers took a UTF-16 file for other
/// errors ("XML elements nested more than 100 deep", "a NUL byte", "holds no triangle").

#include <string>

namespace rearrange {

/// Why `text` cannot be read as UTF-8 when it is in UTF-16 or UTF-32, by its byte-order mark or,
/// without one, by the NUL bytes around its first character (an ASCII one, as every format read
/// starts with): "the text is UTF-16 (little-endian, with a byte-order mark); WHAT is read as
/// UTF-8: convert it (iconv -f UTF-16 -t UTF-8)". Empty when it is neither.
inline std::string wideEncodingProblem(const std::string& text, const std::string& what) {
  struct Encoding {
    const char* start;  ///< 'a' stands for the first character, any ASCII but NUL
    std::size_t bytes;
    const char* name;
    const char* iconvName;
  };
  // UTF-32 first: its little-endian mark begins with UTF-16's.
  static const Encoding encodings[] = {
      {"\x00\x00\xFE\xFF", 4, "UTF-32 (big-endian, with a byte-order mark)", "UTF-32"},
      {"\xFF\xFE\x00\x00", 4, "UTF-32 (little-endian, with a byte-order mark)", "UTF-32"},
      {"\xFE\xFF", 2, "UTF-16 (big-endian, with a byte-order mark)", "UTF-16"},
      {"\xFF\xFE", 2, "UTF-16 (little-endian, with a byte-order mark)", "UTF-16"},
      {"\x00\x00\x00"
       "a",
       4, "UTF-32 (big-endian)", "UTF-32BE"},
      {"a\x00\x00\x00", 4, "UTF-32 (little-endian)", "UTF-32LE"},
      {"\x00"
       "a",
       2, "UTF-16 (big-endian)", "UTF-16BE"},
      {"a\x00", 2, "UTF-16 (little-endian)", "UTF-16LE"}};
  const auto matches = [&](const Encoding& e) {
    if (text.size() < e.bytes) return false;
    for (std::size_t i = 0; i < e.bytes; ++i) {
      const auto byte = static_cast<unsigned char>(text[i]);
      if (e.start[i] == 'a' ? !(byte > 0 && byte < 0x80)
                            : byte != static_cast<unsigned char>(e.start[i]))
        return false;
    }
    return true;
  };
  for (const Encoding& e : encodings)
    if (matches(e))
      return std::string("the text is ") + e.name + "; " + what +
             " is read as UTF-8: convert it (iconv -f " + e.iconvName + " -t UTF-8)";
  return "";
}

}  // namespace rearrange
