#pragma once
/// @file
/// Bounds on the XML of an input file (URDF, SRDF, a COLLADA mesh), checked before any parser sees
/// the text: TinyXML parses and frees nested elements by recursion, and so does assimp's COLLADA
/// reader walk its nodes, so 50 000 nested elements overflow the stack, and the time grows with
/// the depth. A robot description or a mesh nests a handful of levels; a million elements is a
/// chain of 140 000 links, and keeps the parser's memory within bounds.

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

/// Checks `xml` against kMaxXmlDepth and kMaxXmlElements in one pass that does not recurse. It
/// counts at least the elements (and the depth) TinyXML would build: comments, CDATA,
/// declarations and DOCTYPE end where TinyXML ends them; any other '<' not closing an element
/// opens one (one that does not parse is the parser's to report); quoted attribute values may hold
/// '>'. Malformed XML is otherwise left to the parser.
/// `what` names the kind of file in the message ("a robot file", "a mesh file").
/// @throws Error(ErrorKind::Parse, source, reason) naming the bound and the line that exceeds it.
inline void checkXmlBounds(const std::string& xml, const std::string& source,
                           const std::string& what = "a robot file") {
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
