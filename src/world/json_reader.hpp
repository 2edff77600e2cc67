#pragma once
/// @file
/// Parsing JSON files and reading them with validation. parseJson() turns syntax errors into
/// Error(Parse, file, "line L column C: ...") and treats an empty file as a parse error;
/// JsonReader reads typed fields and names the JSON path of a bad one ("objects[2].start.x") in
/// the Error it raises. The scene, problem and plan readers are written with it.
///
/// Internal header (src/, not installed): it includes nlohmann/json.hpp, which the public scene,
/// problem and plan headers do not. The world and robot layers' sources include it.

#include <Eigen/Core>
#include <cstdint>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "rearrange/core/error.hpp"

namespace rearrange::world {

/// Parses `text`, the contents of the file `source` (named in messages).
/// Duplicate keys in one object are rejected (a silent "last one wins" hides typos).
/// @throws Error(ErrorKind::Parse, source, "line L column C: <what is wrong>") for malformed JSON,
///         an empty (or whitespace-only) text, or a duplicate key;
///         Error(ErrorKind::NonFinite, source, ...) for a number too large for a double (1e400).
nlohmann::json parseJson(const std::string& text, const std::string& source);

/// The deepest nesting of objects and arrays parseJson() reads: deeper is a Parse error, found
/// when the parser reaches that depth, so a file of millions of '[' costs no more than that.
inline constexpr int kMaxJsonDepth = 256;

/// readTextFile() then parseJson().
/// @throws Error(ErrorKind::Io, path, ...) when the file cannot be read, and the errors of
///         parseJson().
nlohmann::json readJsonFile(const std::string& path);

/// True when `value` is an integer written with a minus sign, "-0" included: nlohmann reads a
/// written minus as a signed integer and keeps no sign of zero. A count or an index takes no
/// sign, as on the command line ("-0" passed for 0).
inline bool hasMinusSign(const nlohmann::json& value) {
  return value.is_number_integer() && !value.is_number_unsigned();
}
/// Why a count or index written "-0" is refused.
inline constexpr const char* kMinusZero =
    "-0 has a sign; a count or an index is written in digits alone";

/// A view of one value of a parsed JSON document, knowing its path in the document and the file
/// it came from, with typed accessors that validate. Every failure raises
/// Error(kind, source(), "<path>: <reason>"). The document must outlive the reader.
class JsonReader {
 public:
  /// Numbers of larger magnitude are rejected as absurd: no length, angle or count in the
  /// library's files comes close (metres, radians).
  static constexpr double kMaxMagnitude = 1e6;

  /// Reads `value`, the root of the document of file `source` (or the value at `path`).
  JsonReader(const nlohmann::json& value, std::string source, std::string path = "");

  const nlohmann::json& json() const { return *value_; }
  /// The file (or other source) of the document.
  const std::string& source() const { return source_; }
  /// JSON path of this value, e.g. "objects[2].start"; empty for the document root.
  const std::string& path() const { return path_; }

  /// True if this is an object with member `key`.
  bool has(const std::string& key) const;
  /// Member `key` of this object.
  /// @throws Error(Schema) if this is not an object or has no such member.
  JsonReader field(const std::string& key) const;
  /// Member `key` if present (and not null).
  /// @throws Error(Schema) if this is not an object.
  std::optional<JsonReader> optionalField(const std::string& key) const;
  /// Rejects members other than `keys` (typos would otherwise be silently ignored).
  /// @throws Error(Schema) naming the first unknown member and listing the known ones.
  void allowOnly(std::initializer_list<const char*> keys) const;

  /// The elements of this array, in order.
  /// @throws Error(Schema) if this is not an array.
  std::vector<JsonReader> elements() const;

  /// A number (not a string, not a boolean).
  /// @throws Error(Schema) for another type or a magnitude above kMaxMagnitude,
  ///         Error(NonFinite) for NaN or infinity.
  double number() const;
  /// A number in [min, max].
  /// @throws as number(), and Error(Schema) when out of range.
  double number(double min, double max) const;
  /// A number > 0.
  double positiveNumber() const;
  /// A number >= 0.
  double nonNegativeNumber() const;
  /// An integer in [min, max] (a number with a fractional part is rejected; for min >= 0, one
  /// written with a minus sign, "-0" too).
  /// @throws Error(Schema) for another type, a fraction, a sign or a value out of range.
  std::int64_t integer(std::int64_t min, std::int64_t max) const;
  /// A non-negative integer of up to 64 bits (seeds).
  /// @throws Error(Schema) for another type or a value written with a minus sign ("-0" too).
  std::uint64_t unsignedInteger() const;
  /// A boolean.
  /// @throws Error(Schema) for another type.
  bool boolean() const;
  /// A non-empty string without a NUL character.
  /// @throws Error(Schema) for another type, an empty string or one holding a NUL.
  std::string string() const;
  /// An array of numbers (each checked as number()); `size` > 0 requires exactly that many.
  /// @throws Error(Schema) for another type or a wrong size, and the errors of number().
  Eigen::VectorXd numbers(std::size_t size = 0) const;

  /// Raises Error(kind, source(), "<path>: <reason>").
  [[noreturn]] void fail(ErrorKind kind, const std::string& reason) const;

 private:
  std::string describe() const;

  const nlohmann::json* value_;
  std::string source_;
  std::string path_;
};

}  // namespace rearrange::world
