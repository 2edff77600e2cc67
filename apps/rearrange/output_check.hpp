#pragma once
// The rule that an output never replaces an input of the same command (`solve P --out P`,
// `export ... --out PLAN`): writeFileAtomically() would put the result in the input's place.

#include <sys/stat.h>

#include <string>
#include <vector>

#include "rearrange/core/error.hpp"

namespace rearrange::cli {

/// Refuses `output` when it is the same file as one of `inputs` (the same inode: a symbolic
/// link or another name of it included). Inputs that are empty or do not exist are skipped.
/// @throws Error(ErrorKind::InvalidArgument, option, reason) naming both paths.
inline void checkOutputIsNoInput(const std::string& option, const std::string& output,
                                 const std::vector<std::string>& inputs) {
  struct stat out {};
  if (output.empty() || ::stat(output.c_str(), &out) != 0) return;
  for (const std::string& input : inputs) {
    struct stat in {};
    if (!input.empty() && ::stat(input.c_str(), &in) == 0 && in.st_dev == out.st_dev &&
        in.st_ino == out.st_ino)
      throw Error(ErrorKind::InvalidArgument, option,
                  "'" + output + "' is the input file '" + input +
                      "', which the output would replace; write elsewhere");
  }
}

}  // namespace rearrange::cli
