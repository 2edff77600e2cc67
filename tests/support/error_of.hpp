#pragma once
// Checking thrown errors in the tests of every layer.

#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "rearrange/core/error.hpp"

namespace rearrange::testing {

/// The Error `f` throws (fails the test if none).
inline Error errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "no Error thrown";
  return Error(ErrorKind::InvalidArgument, "", "");
}

/// The kind of the Error `f` throws (fails the test if none).
inline ErrorKind kindOf(const std::function<void()>& f) { return errorOf(f).kind(); }

inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace rearrange::testing
