#pragma once
/// @file
/// Internal to src/roadmap: 64-bit FNV-1a hashing of bytes, numbers and strings, for cache keys,
/// cache checksums and per-item random seeds.

#include <cstdint>
#include <cstring>
#include <string>

namespace rearrange::arm {

class Fnv1a {
 public:
  Fnv1a& bytes(const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) hash_ = (hash_ ^ p[i]) * 1099511628211ull;
    return *this;
  }
  Fnv1a& u64(std::uint64_t v) { return bytes(&v, sizeof v); }
  /// A double by its bit pattern (-0.0 and 0.0 made equal).
  Fnv1a& f64(double v) {
    if (v == 0.0) v = 0.0;
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    return u64(bits);
  }
  /// A string with its length, so that concatenations do not collide.
  Fnv1a& str(const std::string& s) {
    u64(s.size());
    return bytes(s.data(), s.size());
  }
  std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 1469598103934665603ull;
};

}  // namespace rearrange::arm
