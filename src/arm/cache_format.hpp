#pragma once
// Internal to src/arm: the binary layout shared by the roadmap cache (roadmap_cache.cpp) and the
// label cache (label_cache.cpp): file magics, header size, a payload writer and a checked reader.

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <iomanip>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

namespace rearrange::arm::cache_format {

inline constexpr std::size_t kHeaderSize = 48;
inline constexpr char kRoadmapMagic[] = "RRARMMAP";
inline constexpr char kLabelsMagic[] = "RRARMLBL";
inline constexpr char kAddedMagic[] = "RRARMAD2";  ///< 2: with the modes labelled in part

/// A file that does not decode (truncated payload, ids out of range, ...).
struct Corrupt {
  std::string why;
};

class Writer {
 public:
  template <typename T>
  void put(T v) {
    static_assert(std::is_trivially_copyable<T>::value, "plain values only");
    out_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  /// The values of `values` one after another, as put() of each would write them.
  template <typename T>
  void putAll(const std::vector<T>& values) {
    static_assert(std::is_trivially_copyable<T>::value, "plain values only");
    out_.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
  }
  void reserve(std::size_t bytes) { out_.reserve(bytes); }
  void vector(const Eigen::VectorXd& v) {
    for (int i = 0; i < v.size(); ++i) put<double>(v[i]);
  }
  const std::string& bytes() const { return out_; }

 private:
  std::string out_;
};

class Reader {
 public:
  explicit Reader(const std::string& in) : in_(in) {}
  template <typename T>
  T get() {
    if (in_.size() - pos_ < sizeof(T)) throw Corrupt{"the payload ends early"};
    T v;
    std::memcpy(&v, in_.data() + pos_, sizeof v);
    pos_ += sizeof v;
    return v;
  }
  /// A count of items of at least `itemSize` bytes each, checked against the bytes left.
  std::uint64_t count(std::size_t itemSize) {
    const auto n = get<std::uint64_t>();
    if (n > (in_.size() - pos_) / std::max<std::size_t>(itemSize, 1))
      throw Corrupt{"a count exceeds the payload"};
    return n;
  }
  Eigen::VectorXd vector(int size) {
    Eigen::VectorXd v(size);
    for (int i = 0; i < size; ++i) v[i] = get<double>();
    if (!v.allFinite()) throw Corrupt{"a configuration is not finite"};
    return v;
  }
  bool done() const { return pos_ == in_.size(); }

 private:
  const std::string& in_;
  std::size_t pos_ = 0;
};

inline std::string hex(std::uint64_t v) {
  std::ostringstream s;
  s << std::hex << std::setw(16) << std::setfill('0') << v;
  return s.str();
}

}  // namespace rearrange::arm::cache_format
