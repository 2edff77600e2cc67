#pragma once
/// @file
/// JSON text that never fails on the bytes of a name. nlohmann's dump() throws (type_error 316)
/// on a string that is not valid UTF-8, and a file name from the command line may be any bytes:
/// every JSON line or file the library and the CLI write goes through jsonText(), which writes
/// such a string (or key) with its invalid bytes as "\xNN" (utf8Escaped()), and DEL, the C1
/// controls and the bidirectional format controls as "\uNNNN" (controlsEscaped()).

#include <nlohmann/json.hpp>
#include <string>

#include "rearrange/core/error.hpp"

namespace rearrange::world {

/// `value` with every string and key made valid UTF-8 by utf8Escaped().
inline nlohmann::json withValidUtf8(const nlohmann::json& value) {
  if (value.is_string()) return utf8Escaped(value.get_ref<const std::string&>());
  if (value.is_array()) {
    nlohmann::json out = nlohmann::json::array();
    for (const nlohmann::json& item : value) out.push_back(withValidUtf8(item));
    return out;
  }
  if (value.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& [key, item] : value.items()) out[utf8Escaped(key)] = withValidUtf8(item);
    return out;
  }
  return value;
}

/// `document.dump(indent)`, with the strings of invalid UTF-8 escaped (only then is the document
/// copied) and DEL, the C1 controls and the bidirectional format controls written as "\uNNNN"
/// (controlsEscaped(): dump() keeps them raw, and a JSON line reaches the terminal).
inline std::string jsonText(const nlohmann::json& document, int indent = -1) {
  try {
    return controlsEscaped(document.dump(indent));
  } catch (const nlohmann::json::type_error& e) {
    if (e.id != 316) throw;
  }
  return controlsEscaped(withValidUtf8(document).dump(indent));
}

}  // namespace rearrange::world
