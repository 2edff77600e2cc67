#pragma once
/// @file
/// Test scenes of PlanarSpace (space/planar_space.hpp), for the tests and benchmark kernels of
/// the primitives and planners: planarCorridorSwap() (two objects in a dead-end corridor that
/// must trade places: no monotone solution exists), planarCorridorCycle(k) (k objects in such a
/// corridor that must each move one slot outwards, the one at the mouth to the deep end),
/// planarOpenField(k, seed), planarClutteredField(k, seed). Each returns a PlanarProblem: the
/// scene to build the space from and the instance on it.

#include <cstdint>

#include "rearrange/core/instance.hpp"
#include "rearrange/space/planar_space.hpp"

namespace rearrange {

/// A scene and an instance on its pose pool.
struct PlanarProblem {
  PlanarScene scene;
  Instance instance;
};

/// Two objects of one type in a dead-end corridor, the deep one and the one at the mouth, that
/// must trade places; buffer poses in the open area before the corridor. No monotone solution
/// exists (each object's goal is occupied by the other, and the one at the mouth blocks every
/// motion to the deep end); four moves through the buffers solve it.
PlanarProblem planarCorridorSwap();

/// k objects of one type in the slots of a dead-end corridor (0.3 m apart, slot 0 the deepest,
/// slot k-1 at the mouth; object i starts in slot i) that must rotate: object i to slot i+1, the
/// one at the mouth to slot 0; buffer poses in the open area as in planarCorridorSwap(), which is
/// the case k = 2. The constraint graph of any paths is one cycle of all k objects, and no
/// monotone solution exists: every object must leave the corridor before the deep end is filled.
/// @throws Error(InvalidArgument) if k < 2.
PlanarProblem planarCorridorCycle(int objects);

/// k objects of one type at random valid starts and random valid goals in an empty 1 m square,
/// with a grid of buffer poses. Every start and goal is reachable, and each object's move from
/// its start to its goal exists when the other objects are out of the way.
/// @throws Error(InvalidArgument) if k < 1 or the objects do not fit.
PlanarProblem planarOpenField(int objects, std::uint64_t seed);

/// k objects of two types among static obstacles in a 1 m square, packed more tightly, with a
/// grid of buffer poses; starts and goals as in planarOpenField().
/// @throws Error(InvalidArgument) if k < 1 or the objects do not fit.
PlanarProblem planarClutteredField(int objects, std::uint64_t seed);

}  // namespace rearrange
