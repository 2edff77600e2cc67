#pragma once
/// @file
/// The library's version, as CMakeLists.txt's project() gives it: printed by `rearrange version`
/// and recorded in benchmark results (runs made by other versions are not merged silently).

namespace rearrange {

inline constexpr char kVersion[] = "0.1.0";

}  // namespace rearrange
