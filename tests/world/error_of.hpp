#pragma once
// Checking thrown errors in the world layer's tests.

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

inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace rearrange::testing
