#pragma once
/// @file
/// The one exception type of the library. Bad input (files, options, problems) raises Error with
/// the file (or argument) at fault and the reason; the CLI prints what() and exits with code 2.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace rearrange {

/// What kind of bad input an Error reports; tests assert on it instead of on message text.
enum class ErrorKind {
  Io,               ///< a file is missing, unreadable or cannot be written
  Parse,            ///< malformed JSON, XML or URDF syntax
  Schema,           ///< a required field is missing or has the wrong type or range
  NonFinite,        ///< a NaN or infinite number
  UnknownName,      ///< a reference to an object type, method, link, joint, ... that does not exist
  OffSurface,       ///< a pose that rests on no support surface
  Unreachable,      ///< a pose no grasp reaches with a collision-free IK solution
  Overlap,          ///< objects that overlap each other or a static obstacle
  MissingMesh,      ///< a mesh file that cannot be found or loaded
  Robot,            ///< a robot model that is structurally wrong (broken chain, bad joint)
  Mismatch,         ///< two inputs that do not belong together (a plan for another problem)
  InvalidArgument,  ///< a bad value passed through the API or the command line
};

/// Name of an ErrorKind, e.g. "unknown name".
inline const char* toString(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::Io:
      return "i/o error";
    case ErrorKind::Parse:
      return "parse error";
    case ErrorKind::Schema:
      return "schema error";
    case ErrorKind::NonFinite:
      return "non-finite number";
    case ErrorKind::UnknownName:
      return "unknown name";
    case ErrorKind::OffSurface:
      return "pose off every support surface";
    case ErrorKind::Unreachable:
      return "unreachable pose";
    case ErrorKind::Overlap:
      return "overlap";
    case ErrorKind::MissingMesh:
      return "missing mesh";
    case ErrorKind::Robot:
      return "robot model error";
    case ErrorKind::Mismatch:
      return "mismatch";
    case ErrorKind::InvalidArgument:
      return "invalid argument";
  }
  return "error";
}

/// `names` separated by ", ": the choices an error message or a help text lists.
inline std::string joinedNames(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& name : names) out += (out.empty() ? "" : ", ") + name;
  return out;
}

/// The length of the well-formed UTF-8 sequence (RFC 3629: no overlong form, no surrogate, at
/// most U+10FFFF) starting at text[i], or 0 if the bytes there are not one.
inline std::size_t utf8SequenceLength(const std::string& text, std::size_t i) {
  const auto at = [&](std::size_t k) {
    return i + k < text.size() ? static_cast<unsigned char>(text[i + k]) : 0u;
  };
  const unsigned c = at(0);
  if (c < 0x80) return 1;
  const auto tail = [&](std::size_t k, unsigned lo = 0x80, unsigned hi = 0xbf) {
    return at(k) >= lo && at(k) <= hi;
  };
  if (c >= 0xc2 && c <= 0xdf) return tail(1) ? 2 : 0;
  if (c >= 0xe0 && c <= 0xef) {
    const bool second = c == 0xe0 ? tail(1, 0xa0) : c == 0xed ? tail(1, 0x80, 0x9f) : tail(1);
    return second && tail(2) ? 3 : 0;
  }
  if (c >= 0xf0 && c <= 0xf4) {
    const bool second = c == 0xf0 ? tail(1, 0x90) : c == 0xf4 ? tail(1, 0x80, 0x8f) : tail(1);
    return second && tail(2) && tail(3) ? 4 : 0;
  }
  return 0;
}

/// `text` as valid UTF-8: each byte that is not part of a well-formed sequence is written as
/// "\xNN", the rest kept. A name from the command line or a file may be any bytes; JSON output and
/// the terminal need UTF-8 (nlohmann's dump() throws on anything else).
inline std::string utf8Escaped(const std::string& text) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = utf8SequenceLength(text, i);
    if (n == 0) {
      const auto c = static_cast<unsigned char>(text[i++]);
      out += {'\\', 'x', digits[c >> 4], digits[c & 15]};
    } else {
      out.append(text, i, n);
      i += n;
    }
  }
  return out;
}

/// `utf8` (valid UTF-8) with DEL (U+007F), each C1 control character (U+0080 to U+009F, the
/// bytes C2 80 to C2 9F; U+009B is the 8-bit CSI, which starts an escape sequence) and each
/// invisible format character written as "\uNNNN" (a tag character as its surrogate pair): the
/// bidirectional controls (U+061C, U+200E, U+200F, U+202A to U+202E, U+2066 to U+2069), the
/// zero-width ones (U+200B to U+200D, U+2060 to U+2064, U+FEFF), the line and paragraph
/// separators (U+2028, U+2029), U+206A to U+206F and the tags (U+E0000 to U+E007F). JSON allows
/// them raw; terminals act on them (U+202E, the right-to-left override, showed the rest of a line
/// reversed) or show nothing of them, so that two names that look alike differ. The escape is
/// JSON's, so JSON text stays valid and means the same.
inline std::string controlsEscaped(const std::string& utf8) {
  static const char* digits = "0123456789abcdef";
  const auto at = [&](std::size_t k) {
    return k < utf8.size() ? static_cast<unsigned char>(utf8[k]) : 0u;
  };
  std::string out;
  out.reserve(utf8.size());
  for (std::size_t i = 0; i < utf8.size(); ++i) {
    const unsigned c = at(i), next = at(i + 1), third = at(i + 2), fourth = at(i + 3);
    unsigned codePoint = 0;
    std::size_t bytes = 1;
    if (c == 0x7f) {
      codePoint = 0x7f;
    } else if (c == 0xc2 && next >= 0x80 && next <= 0x9f) {
      codePoint = next, bytes = 2;
    } else if (c == 0xd8 && next == 0x9c) {
      codePoint = 0x061c, bytes = 2;
    } else if (c == 0xe2 && next == 0x80 &&
               ((third >= 0x8b && third <= 0x8f) || (third >= 0xa8 && third <= 0xae))) {
      codePoint = 0x2000 + (third - 0x80), bytes = 3;
    } else if (c == 0xe2 && next == 0x81 && third >= 0xa0 && third <= 0xaf && third != 0xa5) {
      codePoint = 0x2040 + (third - 0x80), bytes = 3;
    } else if (c == 0xef && next == 0xbb && third == 0xbf) {
      codePoint = 0xfeff, bytes = 3;
    } else if (c == 0xf3 && next == 0xa0 && (third == 0x80 || third == 0x81)) {
      codePoint = 0xe0000 + ((third - 0x80) << 6) + (fourth - 0x80), bytes = 4;
    }
    if (codePoint == 0) {
      out += static_cast<char>(c);
      continue;
    }
    const auto escape = [&](unsigned unit) {
      out += {'\\',
              'u',
              digits[unit >> 12],
              digits[(unit >> 8) & 15],
              digits[(unit >> 4) & 15],
              digits[unit & 15]};
    };
    if (codePoint >= 0x10000) {  // JSON writes it as a UTF-16 surrogate pair
      escape(0xd800 + ((codePoint - 0x10000) >> 10));
      escape(0xdc00 + ((codePoint - 0x10000) & 0x3ff));
    } else {
      escape(codePoint);
    }
    i += bytes - 1;
  }
  return out;
}

/// `text` safe to print on a terminal: control characters (C0, DEL and C1, which move the
/// cursor, start escape sequences or break lines) are written as escapes ("\n", "\t", "\r",
/// "\x1b", "\u0085"), and so is each byte that is not valid UTF-8 (a lone 0x9b is the 8-bit
/// CSI), so text from an input file (an object name, a path) can neither forge a line of output
/// nor drive the terminal. Valid UTF-8 is kept.
inline std::string printable(const std::string& text) {
  static const char* digits = "0123456789abcdef";
  const std::string valid = utf8Escaped(text);
  std::string out;
  out.reserve(valid.size());
  for (const char byte : valid) {
    const auto c = static_cast<unsigned char>(byte);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c < 0x20 || c == 0x7f) {
      out += {'\\', 'x', digits[c >> 4], digits[c & 15]};
    } else {
      out += byte;
    }
  }
  return controlsEscaped(out);
}

/// The longest run of text without a blank that an error message quotes whole (far beyond any
/// name a user reads), and the longest message.
constexpr std::size_t kMaxMessageRun = 256;
constexpr std::size_t kMaxMessage = 8192;

/// `text` without its middle when longer than `head` + `tail` bytes (cut between UTF-8
/// sequences), saying how long it was: "abc…(4100 bytes)…xyz". A message quotes names and tokens
/// from input files, which may be millions of characters long; the end of a long path, the file
/// name, stays.
inline std::string withoutMiddle(const std::string& text, std::size_t head, std::size_t tail) {
  if (text.size() <= head + tail) return text;
  const auto continuation = [&](std::size_t i) {
    return (static_cast<unsigned char>(text[i]) & 0xc0) == 0x80;
  };
  while (head > 0 && continuation(head)) --head;
  std::size_t from = text.size() - tail;
  while (from < text.size() && continuation(from)) ++from;
  return text.substr(0, head) + "\u2026(" + std::to_string(text.size()) + " bytes)\u2026" +
         text.substr(from);
}

/// `message` with each run of more than kMaxMessageRun bytes without a blank cut in the middle,
/// and, if still longer than kMaxMessage, the message: a 2 MB SRDF group name was echoed whole,
/// twice, in 6 MB of stderr. Every Error's what() goes through it.
inline std::string boundedMessage(const std::string& message) {
  std::string out;
  for (std::size_t i = 0; i < message.size();) {
    std::size_t end = message.find_first_of(" \n", i);
    if (end == std::string::npos) end = message.size();
    out += withoutMiddle(message.substr(i, end - i), kMaxMessageRun / 2, kMaxMessageRun / 2);
    if (end < message.size()) out += message[end];
    i = end + 1;
  }
  return withoutMiddle(out, kMaxMessage / 2, kMaxMessage / 4);
}

/// Bad input. what() reads "<source>: <reason>"; source is a file path or an argument name.
/// what() is printable() and boundedMessage(): text of the input it quotes can neither drive the
/// terminal nor flood it.
class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, std::string source, std::string reason)
      : std::runtime_error(
            printable(boundedMessage(source.empty() ? reason : source + ": " + reason))),
        kind_(kind),
        source_(std::move(source)),
        reason_(std::move(reason)) {}

  ErrorKind kind() const { return kind_; }
  /// The file or argument at fault (may be empty for API misuse).
  const std::string& source() const { return source_; }
  /// The reason, without the source.
  const std::string& reason() const { return reason_; }

 private:
  ErrorKind kind_;
  std::string source_;
  std::string reason_;
};

}  // namespace rearrange
