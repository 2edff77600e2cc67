#pragma once
/// @file
/// Fnv1a: 64-bit FNV-1a hashing of bytes, numbers and strings, the one hash of the project: cache
/// keys and checksums, problem fingerprints, per-item random seeds, arrangements in hash tables.
/// Not cryptographic: a key says which inputs a file was made from, it does not authenticate it.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

namespace rearrange {

/// @brief A running FNV-1a hash (Fowler, Noll, Vo), fed piece by piece.
class Fnv1a {
 public:
  /// Each byte of `data`.
  Fnv1a& bytes(const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) mix(p[i]);
    return *this;
  }
  /// A whole word in one step, as if it were one byte: eight times fewer steps than u64(), for
  /// in-memory tables whose hashes are never stored.
  Fnv1a& word(std::uint64_t w) {
    mix(w);
    return *this;
  }
  /// The 8 bytes of `v`.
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
  void mix(std::uint64_t piece) { hash_ = (hash_ ^ piece) * 1099511628211ull; }

  std::uint64_t hash_ = 1469598103934665603ull;
};

}  // namespace rearrange
