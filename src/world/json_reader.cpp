#include "world/json_reader.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>

#include "rearrange/core/decimal.hpp"
#include "rearrange/core/file_io.hpp"
#include "rearrange/core/text_encoding.hpp"
#include "text.hpp"

namespace rearrange::world {

namespace {

/// "line L column C" of the byte at 0-based `offset` of `text`.
std::string location(const std::string& text, std::size_t offset) {
  offset = std::min(offset, text.size());
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + " column " + std::to_string(column);
}

/// A first, linear pass over the text: names duplicate keys by their path and bounds the nesting
/// depth (kMaxJsonDepth) before anything is built. (nlohmann's callback parser, which could do
/// both while building, rescans the enclosing array whenever an object in it closes: quadratic in
/// the objects of an array.) Syntax errors and number overflows are rethrown as the parser made
/// them.
class StructureCheck final : public nlohmann::json::json_sax_t {
 public:
  explicit StructureCheck(const std::string& source) : source_(source) {}

  bool null() override { return valueDone(); }
  bool boolean(bool) override { return valueDone(); }
  bool number_integer(number_integer_t) override { return valueDone(); }
  bool number_unsigned(number_unsigned_t) override { return valueDone(); }
  // An integer beyond 64 bits reaches the document as the nearest double, and its message would
  // print that ("1.8446744073709552e+19" for 18446744073709551616): refused here as written. A
  // nonzero number below the smallest normal double is refused as the command line and the SRDF
  // refuse it (underflows()): 1e-320 would be read as 9.99989e-321.
  bool number_float(number_float_t value, const string_t& token) override {
    const auto refused = [&](const std::string& why) {
      const std::string path = currentPath();
      throw Error(ErrorKind::Schema, source_,
                  (path.empty() ? std::string("document root") : path) + ": " + token + why);
    };
    if (underflows(token, value)) refused(" is " + underflowReason());
    if (token.find_first_not_of("-0123456789") == std::string::npos)
      refused(" is out of range: an integer of a JSON file lies within 64 bits, in [" +
              std::to_string(std::numeric_limits<std::int64_t>::min()) + ", " +
              std::to_string(std::numeric_limits<std::uint64_t>::max()) + "]");
    return valueDone();
  }
  bool string(string_t&) override { return valueDone(); }
  bool binary(binary_t&) override { return valueDone(); }
  bool start_object(std::size_t) override { return open(false); }
  bool start_array(std::size_t) override { return open(true); }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }

  bool key(string_t& name) override {
    Frame& top = frames_.back();
    top.key = name;
    if (!top.keys.insert(top.key).second) {
      std::string path = currentPath();
      throw Error(ErrorKind::Parse, source_,
                  "duplicate key '" + top.key + "'" +
                      (frames_.size() > 1 ? " in " + path.substr(0, path.rfind('.')) : "") +
                      " (each key may appear once per object)");
    }
    return true;
  }

  bool parse_error(std::size_t, const std::string&,
                   const nlohmann::detail::exception& error) override {
    using json = nlohmann::json;
    if (const auto* syntax = dynamic_cast<const json::parse_error*>(&error)) throw *syntax;
    if (const auto* range = dynamic_cast<const json::out_of_range*>(&error)) throw *range;
    throw Error(ErrorKind::Parse, source_, error.what());
  }

 private:
  struct Frame {
    bool array;
    std::size_t index;
    std::set<std::string> keys;
    std::string key;
  };

  bool open(bool array) {
    if (frames_.size() >= static_cast<std::size_t>(kMaxJsonDepth))
      throw Error(ErrorKind::Parse, source_,
                  "objects and arrays nested more than " + std::to_string(kMaxJsonDepth) +
                      " deep (no file of this project needs more than a few levels)");
    frames_.push_back(Frame{array, 0, {}, {}});
    return true;
  }

  bool close() {
    frames_.pop_back();
    return valueDone();
  }

  bool valueDone() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
    return true;
  }

  std::string currentPath() const {
    std::string path;
    for (const Frame& f : frames_) {
      if (f.array) {
        path += "[" + std::to_string(f.index) + "]";
      } else {
        if (!path.empty()) path += ".";
        path += f.key;
      }
    }
    return path;
  }

  const std::string& source_;
  std::vector<Frame> frames_;
};

/// The most of a token a parse error quotes: the token it stopped at may be a number or a
/// string of millions of characters.
constexpr std::size_t kMaxQuotedToken = 120;

std::string typeName(const nlohmann::json& j) {
  if (j.is_boolean()) return "a boolean";
  if (j.is_number()) return "a number";
  if (j.is_string()) return "a string";
  if (j.is_array()) return "an array";
  if (j.is_object()) return "an object";
  return "null";
}

}  // namespace

nlohmann::json parseJson(const std::string& text, const std::string& source) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw Error(ErrorKind::Parse, source, "the file is empty (expected a JSON document)");
  if (const std::string problem = wideEncodingProblem(text, "a JSON file"); !problem.empty())
    throw Error(ErrorKind::Parse, source, problem);
  // The parser takes a NUL byte for the end of its input and would ignore what follows.
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos)
    throw Error(ErrorKind::Parse, source,
                location(text, nul) + ": a NUL byte (a JSON file holds text only)");
  try {
    StructureCheck check(source);
    nlohmann::json::sax_parse(text, &check);
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is the 1-based position of the last character read.
    const std::size_t last = e.byte > 0 ? std::min<std::size_t>(e.byte - 1, text.size()) : 0;
    // JSON has no NaN or infinity, but tools that print them write them anyway: say what it is.
    std::size_t begin = last, end = last;
    while (begin > 0 && std::isalpha(static_cast<unsigned char>(text[begin - 1]))) --begin;
    while (end < text.size() && std::isalpha(static_cast<unsigned char>(text[end]))) ++end;
    if (namesNonFinite(text.substr(begin, end - begin)))
      throw Error(ErrorKind::NonFinite, source,
                  location(text, begin) + ": " + text.substr(begin, end - begin) +
                      " is not a number (every number must be finite)");
    const std::string what = e.what();
    const std::size_t column = what.find("column ");
    const std::size_t colon = column == std::string::npos ? column : what.find(": ", column);
    const std::string detail = colon == std::string::npos ? what : what.substr(colon + 2);
    throw Error(ErrorKind::Parse, source,
                location(text, last) + ": " + withoutMiddle(detail, kMaxQuotedToken, 0));
  } catch (const nlohmann::json::out_of_range& e) {
    // Number overflow ("number overflow parsing '1e400'"): locate the literal for the message.
    const std::string what = e.what();
    const std::size_t open = what.find('\'');
    const std::size_t close = open == std::string::npos ? open : what.find('\'', open + 1);
    if (close == std::string::npos)
      throw Error(ErrorKind::NonFinite, source, withoutMiddle(what, kMaxQuotedToken, 0));
    const std::string literal = what.substr(open + 1, close - open - 1);
    throw Error(ErrorKind::NonFinite, source,
                location(text, text.find(literal)) + ": number " +
                    withoutMiddle(literal, kMaxQuotedToken, 0) +
                    " is too large for a double (every number must be finite)");
  }
}

nlohmann::json readJsonFile(const std::string& path) { return parseJson(readTextFile(path), path); }

JsonReader::JsonReader(const nlohmann::json& value, std::string source, std::string path)
    : value_(&value), source_(std::move(source)), path_(std::move(path)) {}

void JsonReader::fail(ErrorKind kind, const std::string& reason) const {
  throw Error(kind, source_,
              (path_.empty() ? std::string("document root") : path_) + ": " + reason);
}

std::string JsonReader::describe() const {
  if (value_->is_string()) return "a string (\"" + value_->get<std::string>() + "\")";
  if (value_->is_boolean()) return value_->get<bool>() ? "true" : "false";
  return typeName(*value_);
}

bool JsonReader::has(const std::string& key) const {
  return value_->is_object() && value_->contains(key) && !(*value_)[key].is_null();
}

JsonReader JsonReader::field(const std::string& key) const {
  if (auto f = optionalField(key)) return *f;
  fail(ErrorKind::Schema, "missing required field '" + key + "'");
}

std::optional<JsonReader> JsonReader::optionalField(const std::string& key) const {
  if (!value_->is_object()) fail(ErrorKind::Schema, "expected an object, got " + describe());
  const auto it = value_->find(key);
  if (it == value_->end() || it->is_null()) return std::nullopt;
  return JsonReader(*it, source_, path_.empty() ? key : path_ + "." + key);
}

void JsonReader::allowOnly(std::initializer_list<const char*> keys) const {
  if (!value_->is_object()) fail(ErrorKind::Schema, "expected an object, got " + describe());
  for (const auto& item : value_->items()) {
    bool known = false;
    for (const char* k : keys) known |= item.key() == k;
    if (known) continue;
    std::string list;
    for (const char* k : keys) list += std::string(list.empty() ? "" : ", ") + "'" + k + "'";
    fail(ErrorKind::Schema, "unknown field '" + item.key() + "' (expected " +
                                (list.empty() ? std::string("no field") : list) + ")");
  }
}

std::vector<JsonReader> JsonReader::elements() const {
  if (!value_->is_array()) fail(ErrorKind::Schema, "expected an array, got " + describe());
  std::vector<JsonReader> out;
  out.reserve(value_->size());
  for (std::size_t i = 0; i < value_->size(); ++i)
    out.emplace_back((*value_)[i], source_, path_ + "[" + std::to_string(i) + "]");
  return out;
}

double JsonReader::number() const {
  if (!value_->is_number()) fail(ErrorKind::Schema, "expected a number, got " + describe());
  const double v = value_->get<double>();
  if (!std::isfinite(v)) fail(ErrorKind::NonFinite, "the number must be finite");
  if (std::abs(v) > kMaxMagnitude)
    fail(ErrorKind::Schema,
         "the number " + decimalText(v) +
             " is absurdly large (|value| must be <= " + decimalText(kMaxMagnitude) + ")");
  return v;
}

double JsonReader::number(double min, double max) const {
  const double v = number();
  if (v < min || v > max)
    fail(ErrorKind::Schema, outOfRange(v, min, max));
  return v;
}

double JsonReader::positiveNumber() const {
  const double v = number();
  if (!(v > 0.0)) fail(ErrorKind::Schema, decimalText(v) + " must be positive");
  return v;
}

double JsonReader::nonNegativeNumber() const {
  const double v = number();
  if (v < 0.0) fail(ErrorKind::Schema, decimalText(v) + " must not be negative");
  return v;
}

std::int64_t JsonReader::integer(std::int64_t min, std::int64_t max) const {
  if (!value_->is_number()) fail(ErrorKind::Schema, "expected an integer, got " + describe());
  std::int64_t v = 0;
  if (value_->is_number_unsigned()) {
    const auto u = value_->get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(max))
      fail(ErrorKind::Schema, std::to_string(u) + " is out of range [" + std::to_string(min) +
                                  ", " + std::to_string(max) + "]");
    v = static_cast<std::int64_t>(u);
  } else if (value_->is_number_integer()) {
    v = value_->get<std::int64_t>();
    if (v == 0 && min >= 0) fail(ErrorKind::Schema, kMinusZero);
  } else {
    // An integer of more digits than 64 bits hold was refused by the parse (parseJson()).
    const double d = value_->get<double>();
    fail(ErrorKind::Schema,
         "expected an integer, got " + decimalText(d) +
             (d == std::floor(d) ? " written with a decimal point or exponent" : ""));
  }
  if (v < min || v > max)
    fail(ErrorKind::Schema, std::to_string(v) + " is out of range [" + std::to_string(min) + ", " +
                                std::to_string(max) + "]");
  return v;
}

std::uint64_t JsonReader::unsignedInteger() const {
  if (value_->is_number_unsigned()) return value_->get<std::uint64_t>();
  if (hasMinusSign(*value_))
    fail(ErrorKind::Schema, value_->get<std::int64_t>() == 0
                                ? kMinusZero
                                : std::to_string(value_->get<std::int64_t>()) +
                                      " must not be negative");
  if (value_->is_number())
    fail(ErrorKind::Schema,
         "expected a non-negative integer, got " + decimalText(value_->get<double>()));
  fail(ErrorKind::Schema, "expected a non-negative integer, got " + describe());
}

bool JsonReader::boolean() const {
  if (!value_->is_boolean()) fail(ErrorKind::Schema, "expected true or false, got " + describe());
  return value_->get<bool>();
}

std::string JsonReader::string() const {
  if (!value_->is_string()) fail(ErrorKind::Schema, "expected a string, got " + describe());
  std::string s = value_->get<std::string>();
  if (s.empty()) fail(ErrorKind::Schema, "the string must not be empty");
  // A file name or a name passed on with a NUL would be cut there by the C interfaces it
  // reaches ("a.obj\u0000x" opened a.obj).
  if (s.find('\0') != std::string::npos)
    fail(ErrorKind::Schema,
         "the string holds a NUL character (\\u0000), which no name or path may");
  return s;
}

Eigen::VectorXd JsonReader::numbers(std::size_t size) const {
  const std::vector<JsonReader> items = elements();
  if (size > 0 && items.size() != size)
    fail(ErrorKind::Schema, "expected an array of " + std::to_string(size) + " numbers, got " +
                                std::to_string(items.size()) + " elements");
  Eigen::VectorXd v(static_cast<Eigen::Index>(items.size()));
  for (std::size_t i = 0; i < items.size(); ++i)
    v[static_cast<Eigen::Index>(i)] = items[i].number();
  return v;
}

}  // namespace rearrange::world
