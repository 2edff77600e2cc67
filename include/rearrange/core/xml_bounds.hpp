#pragma once
/// @file
/// Bounds on the XML of an input file (URDF, SRDF, package.xml, a COLLADA mesh), checked before
/// any parser sees the text: TinyXML parses and frees nested elements by recursion, and so does
/// assimp's COLLADA reader walk its nodes, so 50 000 nested elements overflow the stack, and the
/// time grows with the depth. A robot description or a mesh nests a handful of levels; a million
/// elements is a chain of 140 000 links, and keeps the parser's memory within bounds. The text
/// must also be what the parsers read: UTF-8 without NUL characters.

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <string>

#include "rearrange/core/error.hpp"

namespace rearrange {

/// Deepest element nesting an XML input file may have.
constexpr int kMaxXmlDepth = 100;
/// Most elements an XML input file may hold.
constexpr std::size_t kMaxXmlElements = 1000000;

/// The line (from 1) of `text` at byte `at`: where a check of an input file's text found its
/// problem.
inline std::size_t lineAt(const std::string& text, std::size_t at) {
  return 1 + static_cast<std::size_t>(
                 std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

/// Refuses XML text the readers would misread: text in UTF-16 or UTF-32 (by its byte-order mark,
/// or by the NUL bytes between the characters of its first '<'), a NUL byte, and a character
/// reference to NUL (`&#0;`, `&#x00;`), which XML forbids. The readers take UTF-8 and end a text
/// at a NUL: a UTF-16 URDF was reported as nested more than 100 deep, and a mesh file name
/// `base.obj&#0;x` loaded `base.obj`.
/// @throws Error(ErrorKind::Parse, source, reason) naming the encoding or the line.
inline void checkXmlText(const std::string& xml, const std::string& source,
                         const std::string& what) {
  struct Encoding {
    const char* start;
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
      {"\x00\x00\x00<", 4, "UTF-32 (big-endian)", "UTF-32BE"},
      {"<\x00\x00\x00", 4, "UTF-32 (little-endian)", "UTF-32LE"},
      {"\x00<", 2, "UTF-16 (big-endian)", "UTF-16BE"},
      {"<\x00", 2, "UTF-16 (little-endian)", "UTF-16LE"}};
  for (const Encoding& e : encodings)
    if (xml.compare(0, e.bytes, e.start, e.bytes) == 0)
      throw Error(ErrorKind::Parse, source,
                  std::string("the text is ") + e.name + "; " + what +
                      " is read as UTF-8: convert it (iconv -f " + e.iconvName + " -t UTF-8)");
  if (const std::size_t nul = xml.find('\0'); nul != std::string::npos)
    throw Error(ErrorKind::Parse, source,
                "a NUL byte (line " + std::to_string(lineAt(xml, nul)) +
                    "): XML text holds none, and the readers would end the text there");
  for (std::size_t at = xml.find("&#"); at != std::string::npos; at = xml.find("&#", at + 2)) {
    std::size_t i = at + 2;
    const bool hex = i < xml.size() && xml[i] == 'x';
    i += hex ? 1 : 0;
    const std::size_t digits = i;
    while (i < xml.size() && xml[i] == '0') ++i;
    if (i > digits && i < xml.size() && xml[i] == ';')
      throw Error(ErrorKind::Parse, source,
                  "a reference to the character NUL ('" + xml.substr(at, i + 1 - at) + "', line " +
                      std::to_string(lineAt(xml, at)) +
                      "), which XML forbids: the readers would end the text there");
  }
}

/// Checks `xml` against kMaxXmlDepth and kMaxXmlElements in one pass that does not recurse. It
/// counts at least the elements (and the depth) TinyXML would build: comments, CDATA,
/// declarations and DOCTYPE end where TinyXML ends them; any other '<' not closing an element
/// opens one (one that does not parse is the parser's to report); quoted attribute values may hold
/// '>'. Malformed XML is otherwise left to the parser.
/// The text is first held to checkXmlText(). `what` names the kind of file in the message ("a
/// robot file", "a mesh file").
/// @throws Error(ErrorKind::Parse, source, reason) naming the bound and the line that exceeds it.
inline void checkXmlBounds(const std::string& xml, const std::string& source,
                           const std::string& what = "a robot file") {
  checkXmlText(xml, source, what);
  const std::size_t n = xml.size();
  const auto past = [&](std::size_t from, const char* end) {
    const std::size_t at = xml.find(end, from);
    return at == std::string::npos ? n : at + std::strlen(end);
  };
  const auto lineOf = [&](std::size_t at) { return std::to_string(lineAt(xml, at)); };
  int depth = 0;
  std::size_t elements = 0;
  for (std::size_t i = xml.find('<'); i < n; i = xml.find('<', i)) {
    const char next = i + 1 < n ? xml[i + 1] : '\0';
    if (xml.compare(i, 4, "<!--") == 0) {
      i = past(i + 4, "-->");
    } else if (xml.compare(i, 9, "<![CDATA[") == 0) {
      i = past(i + 9, "]]>");
    } else if (next == '!' || next == '?') {
      i = past(i + 2, ">");
    } else if (next == '/') {
      depth = std::max(0, depth - 1);
      i = past(i + 2, ">");
    } else {
      std::size_t j = i + 1;
      for (; j < n && xml[j] != '>'; ++j) {
        if (xml[j] != '=') continue;
        const std::size_t value = xml.find_first_not_of(" \t\r\n", j + 1);
        if (value < n && (xml[value] == '"' || xml[value] == '\'')) {
          const std::size_t close = xml.find(xml[value], value + 1);
          j = close == std::string::npos ? n - 1 : close;
        }
      }
      if (++elements > kMaxXmlElements)
        throw Error(ErrorKind::Parse, source,
                    "more than " + std::to_string(kMaxXmlElements) + " XML elements (line " +
                        lineOf(i) + "); " + what + " may hold at most " +
                        std::to_string(kMaxXmlElements));
      if (xml[j - 1] != '/' && ++depth > kMaxXmlDepth)
        throw Error(ErrorKind::Parse, source,
                    "XML elements nested more than " + std::to_string(kMaxXmlDepth) +
                        " deep (line " + lineOf(i) + "); " + what + " may nest at most " +
                        std::to_string(kMaxXmlDepth));
      i = j + 1;
    }
  }
}

}  // namespace rearrange
