#pragma once
/// @file
/// Arrangement distance: the sum over objects of the distance between their two placements
/// (ManipulationSpace::poseDistance), as the paper's Bi-RRT measures closeness (Sec. III-C).

#include <string>

#include "rearrange/core/arrangement.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/space/manipulation_space.hpp"

namespace rearrange {

/// Σ_o poseDistance(a[o], b[o]), metres.
/// @throws Error (InvalidArgument) if a and b differ in size.
inline double arrangementDistance(const ManipulationSpace& space, const Arrangement& a,
                                  const Arrangement& b) {
  if (a.size() != b.size())
    throw Error(ErrorKind::InvalidArgument, "arrangementDistance",
                "arrangements of " + std::to_string(a.size()) + " and " + std::to_string(b.size()) +
                    " objects");
  double sum = 0.0;
  for (ObjectId o = 0; o < static_cast<ObjectId>(a.size()); ++o)
    if (a[o] != b[o]) sum += space.poseDistance(a[o], b[o]);
  return sum;
}

}  // namespace rearrange
