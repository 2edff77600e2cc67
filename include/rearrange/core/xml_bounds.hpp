#pragma once
/// @file
/// Bounds on the XML of an input file (URDF, SRDF, package.xml, a COLLADA mesh), checked before
/// any parser sees the text: TinyXML parses and frees nested elements by recursion, and so does
/// assimp's COLLADA reader walk its nodes, so 50 000 nested elements overflow the stack, and the
/// time grows with the depth. A robot description or a mesh nests a handful of levels; a million
/// elements is a chain of 140 000 links, and keeps the parser's memory within bounds. The text
/// must also be what the parsers read: UTF-8 without NUL characters.

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

#include "rearrange/core/error.hpp"
#include "rearrange/core/text_encoding.hpp"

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

/// How TinyXML (the parser of urdfdom and of the URDF checks) reads a text's bytes.
enum class TinyXmlEncoding {
  Utf8,        ///< as UTF-8: a reference is written as its UTF-8 bytes
  Undeclared,  ///< byte by byte until a declaration, which may then switch to UTF-8
  Other,       ///< byte by byte throughout (a declared ISO-8859-1, say)
};

/// How TinyXML reads `xml`: as UTF-8 when the text starts with a UTF-8 byte-order mark, or its
/// first node is a declaration (`<?xml`, any case) whose encoding is absent, empty or starts with
/// "UTF-8" or "UTF8" (any case); as another encoding, for good, when that declaration names
/// another; otherwise undeclared. Read byte by byte, a reference is cast to one byte: `&#256;`
/// became (char)0. The declaration is scanned as TinyXML scans it: up to a '>' outside quotes,
/// the tokens version, encoding and standalone read as attributes, any other skipped to the next
/// blank. A declaration after another node also counts for TinyXML, from there on; here the text
/// is then undeclared, which the checks below treat as the stricter of the two.
inline TinyXmlEncoding tinyXmlEncoding(const std::string& xml) {
  if (xml.compare(0, 3, "\xEF\xBB\xBF") == 0) return TinyXmlEncoding::Utf8;
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  const auto startsWith = [&](std::size_t at, const char* word) {
    for (std::size_t k = 0; word[k]; ++k)
      if (at + k >= xml.size() || std::tolower(static_cast<unsigned char>(xml[at + k])) != word[k])
        return false;
    return true;
  };
  std::size_t i = 0;
  while (i < xml.size() && blank(xml[i])) ++i;
  if (!startsWith(i, "<?xml")) return TinyXmlEncoding::Undeclared;
  std::string encoding;
  for (i += 5; i < xml.size() && xml[i] != '>';) {
    while (i < xml.size() && blank(xml[i])) ++i;
    const bool isEncoding = startsWith(i, "encoding");
    if (isEncoding || startsWith(i, "version") || startsWith(i, "standalone")) {
      while (i < xml.size() && xml[i] != '=' && !blank(xml[i]) && xml[i] != '>') ++i;
      while (i < xml.size() && blank(xml[i])) ++i;
      if (i >= xml.size() || xml[i] != '=') return TinyXmlEncoding::Undeclared;  // a parse error
      ++i;
      while (i < xml.size() && blank(xml[i])) ++i;
      std::string value;
      if (i < xml.size() && (xml[i] == '"' || xml[i] == '\'')) {
        const std::size_t close = xml.find(xml[i], i + 1);
        if (close == std::string::npos) return TinyXmlEncoding::Undeclared;
        value = xml.substr(i + 1, close - i - 1);
        i = close + 1;
      } else {
        for (; i < xml.size() && !blank(xml[i]) && xml[i] != '/' && xml[i] != '>'; ++i)
          value += xml[i];
      }
      if (isEncoding) encoding = value;
    } else {
      while (i < xml.size() && xml[i] != '>' && !blank(xml[i])) ++i;
    }
  }
  std::string lower;
  for (char c : encoding.substr(0, 5))
    lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return encoding.empty() || lower == "utf-8" || lower.compare(0, 4, "utf8") == 0
             ? TinyXmlEncoding::Utf8
             : TinyXmlEncoding::Other;
}

/// The largest code point: a character reference beyond it names no character.
constexpr unsigned long kMaxCodePoint = 0x10FFFF;

/// Refuses XML text the readers would misread: text in UTF-16 or UTF-32 (by its byte-order mark,
/// or by the NUL bytes around its first character: wideEncodingProblem()), a NUL byte, a character
/// reference (`&#N;`, `&#xH;`) without digits or to NUL (which XML forbids), beyond U+10FFFF,
/// or above U+00FF in a document TinyXML does not read as UTF-8 (tinyXmlEncoding()), and bytes
/// that are not UTF-8 unless a declaration names another encoding. The readers take UTF-8 and
/// end a text at a NUL: a UTF-16 URDF was reported as nested more than 100 deep, a mesh file name
/// `base.obj&#0;x` loaded `base.obj`, and so did `base.obj&#x100000000;x` (TinyXML's multiplier
/// is 32 bits: the ninth hex digit weighs 0) and, without a declaration of UTF-8,
/// `base.obj&#256;x` (cast to one byte). Leading zeros are skipped; the value is bounded while
/// the digits are read, so a reference of any length is judged by what it names.
/// @throws Error(ErrorKind::Parse, source, reason) naming the encoding or the line.
inline void checkXmlText(const std::string& xml, const std::string& source,
                         const std::string& what) {
  if (const std::string problem = wideEncodingProblem(xml, what); !problem.empty())
    throw Error(ErrorKind::Parse, source, problem);
  if (const std::size_t nul = xml.find('\0'); nul != std::string::npos)
    throw Error(ErrorKind::Parse, source,
                "a NUL byte (line " + std::to_string(lineAt(xml, nul)) +
                    "): XML text holds none, and the readers would end the text there");
  const TinyXmlEncoding encoding = tinyXmlEncoding(xml);
  // Read as UTF-8, TinyXML steps over a character by its first byte's length, even past the
  // text's end: a truncated sequence in the last bytes made it read beyond the buffer.
  if (encoding != TinyXmlEncoding::Other)
    for (std::size_t i = 0; i < xml.size();) {
      const std::size_t n = utf8SequenceLength(xml, i);
      if (n == 0)
        throw Error(ErrorKind::Parse, source,
                    "bytes that are not UTF-8 (line " + std::to_string(lineAt(xml, i)) + ": '" +
                        utf8Escaped(xml.substr(i, 4)) + "'); " + what +
                        " is read as UTF-8 unless its declaration names another encoding");
      i += n;
    }
  for (std::size_t at = xml.find("&#"); at != std::string::npos; at = xml.find("&#", at + 2)) {
    std::size_t i = at + 2;
    const bool hex = i < xml.size() && xml[i] == 'x';
    i += hex ? 1 : 0;
    const std::size_t digits = i;
    unsigned long value = 0;
    std::uint32_t tinyXmlValue = 0;  // TinyXML computes in 32 bits: the value modulo 2^32
    for (; i < xml.size() && (hex ? std::isxdigit(static_cast<unsigned char>(xml[i]))
                                  : std::isdigit(static_cast<unsigned char>(xml[i])));
         ++i) {
      const int c = std::tolower(static_cast<unsigned char>(xml[i]));
      const unsigned digit = static_cast<unsigned>(c <= '9' ? c - '0' : c - 'a' + 10);
      value = std::min(value * (hex ? 16 : 10) + digit, kMaxCodePoint + 1);
      tinyXmlValue = tinyXmlValue * (hex ? 16u : 10u) + digit;
    }
    if (i >= xml.size() || xml[i] != ';') continue;  // the parser's to report
    const std::string written =
        "'" + xml.substr(at, std::min<std::size_t>(i + 1 - at, 40)) + (i + 1 - at > 40 ? "...'" : "'");
    const std::string reference = written + ", line " + std::to_string(lineAt(xml, at));
    if (i == digits)  // `&#;`, `&#x;`: TinyXML dropped them, and `base.obj&#x;` loaded base.obj
      throw Error(ErrorKind::Parse, source,
                  "a character reference without digits (" + reference +
                      "), which XML forbids: the readers would drop it");
    if (value == 0)
      throw Error(ErrorKind::Parse, source,
                  "a reference to the character NUL (" + reference +
                      "), which XML forbids: the readers would end the text there");
    if (value > kMaxCodePoint) {
      char codePoint[16];
      std::snprintf(codePoint, sizeof codePoint, "U+%04X", static_cast<unsigned>(tinyXmlValue));
      throw Error(ErrorKind::Parse, source,
                  "a character reference beyond U+10FFFF (" + reference +
                      "), which names no character: the readers would take another (TinyXML "
                      "computes it in 32 bits and would read " + written + " as " +
                      (tinyXmlValue == 0 ? std::string("NUL") : std::string(codePoint)) + ")");
    }
    if (value > 0xFF && encoding != TinyXmlEncoding::Utf8)
      throw Error(ErrorKind::Parse, source,
                  "a reference to a character above U+00FF (" + reference +
                      ") in a text not declared UTF-8: the readers would keep one byte of it "
                      "('&#256;' became NUL); begin the file with <?xml version=\"1.0\" "
                      "encoding=\"UTF-8\"?>");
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
      // A DOCTYPE's internal subset (entity definitions) is not read by TinyXML, which then
      // missed the root element: "Could not find the 'robot' element".
      const std::size_t end = past(i + 2, ">");
      if (xml.compare(i, 9, "<!DOCTYPE") == 0 && xml.find('[', i) < end)
        throw Error(ErrorKind::Parse, source,
                    "line " + lineOf(i) +
                        ": a DOCTYPE with definitions ('[...]'), which are not "
                        "read (no entity is expanded); remove it");
      i = end;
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
