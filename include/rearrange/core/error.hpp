#pragma once
/// @file
/// The one exception type of the library. Bad input (files, options, problems) raises Error with
/// the file (or argument) at fault and the reason; the CLI prints what() and exits with code 2.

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

/// `text` safe to print on a terminal: control characters (C0, DEL and C1, which move the
/// cursor, start escape sequences or break lines) are written as escapes ("\n", "\t", "\r",
/// "\x1b", "\u0085"), so text from an input file (an object name, a path) can neither forge a
/// line of output nor drive the terminal. Other bytes, UTF-8 included, are kept.
inline std::string printable(const std::string& text) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c < 0x20 || c == 0x7f) {
      out += {'\\', 'x', digits[c >> 4], digits[c & 15]};
    } else if (c == 0xc2 && i + 1 < text.size() &&
               static_cast<unsigned char>(text[i + 1]) >= 0x80 &&
               static_cast<unsigned char>(text[i + 1]) <= 0x9f) {
      const auto d = static_cast<unsigned char>(text[++i]);
      out += {'\\', 'u', '0', '0', digits[d >> 4], digits[d & 15]};
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

/// Bad input. what() reads "<source>: <reason>"; source is a file path or an argument name.
/// what() is printable(): text of the input it quotes cannot drive the terminal.
class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, std::string source, std::string reason)
      : std::runtime_error(printable(source.empty() ? reason : source + ": " + reason)),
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
