#pragma once
/// @file
/// bufferOrder(): the order in which objects with fixed paths reach their goals so that the
/// fewest of them pass through a buffer.
///
/// @par Short description
/// Every object o has a path Π[o] from its start to its goal (an MCR move) with a set of labels,
/// poses of other objects it touches, and the labels of its first segment (its reach, the arm's
/// way to o) and of its last (its retreat, the arm's way back from o's goal). If αI[p] is a
/// label of Π[o], p must leave its start before o is placed: to its goal if its turn has come,
/// else to a buffer; if αI[q] is a label of p's reach, q must leave before p can, and so on (o
/// itself among them if it stands in the way: o is then placed from a buffer). If αF[p] is a
/// label, p should not have reached its goal when o is placed; a goal on o's own start
/// constrains nothing when o comes straight from there (no object can be there before it
/// leaves); o from a buffer goes by another path, not known here, taken to need what Π[o] needs
/// at its goal's end: the goals on its retreat. A placement order thus fixes which objects wait
/// in a buffer, and the objects that
/// have left their start after some placements depend only on the set S of objects placed, so
/// dynamic programming over the subsets S (2^n states) finds, lexicographically:
///  1. the fewest goal labels broken (the risk: 0 iff every path can be used as searched);
///  2. FewestMoves: the fewest objects ever buffered (each costs one move more), then the fewest
///     in buffers at once; FewestAtOnce: the fewest in buffers at once (the running buffers),
///     then the fewest buffered (the first bound b = 0, 1, ... under which the search keeps the
///     least risk with at most b objects in buffers at any time).
/// Exact for these costs, since each only grows along an order. With more than `exactObjects`
/// objects, the constraint graph's components (ConstraintGraph, Definition 1) are ordered first
/// (every constraint between two components holds in their execution order) and searched one by
/// one, the costs added (the running buffers: their maximum): exact for each component, not
/// always overall; a component of more than `exactObjects` objects is ordered greedily (the next
/// placement of the least cost), one of more than 64 kept in the order given.
///
/// @par External documentation
/// K. Gao, S. W. Feng, J. Yu, "On Minimizing the Number of Running Buffers for Tabletop
/// Rearrangement", RSS 2021 (running buffers; dynamic programming over placed sets); K. Gao,
/// D. Lau, B. Huang, K. E. Bekris, J. Yu, "Fast High-Quality Tabletop Rearrangement in Bounded
/// Workspace", ICRA 2022 (TRLB: the order first, buffer poses lazily).

#include <algorithm>
#include <cstdint>
#include <tuple>
#include <vector>

#include "rearrange/core/arrangement.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/core/ids.hpp"
#include "rearrange/primitives/constraint_graph.hpp"

namespace rearrange {

/// What bufferOrder() minimises after the risk (the file comment).
enum class BufferObjective {
  FewestMoves,   ///< the fewest objects ever in a buffer, then the fewest at once
  FewestAtOnce,  ///< the fewest objects in buffers at once, then the fewest ever
};

/// An order of placements and the buffers it needs (bufferOrder()).
struct BufferOrder {
  std::vector<ObjectId> order;     ///< every object, in the order they reach their goals
  std::vector<ObjectId> buffered;  ///< ascending: the objects that wait in a buffer on the way
  std::size_t mostAtOnce = 0;      ///< the most objects in buffers at one time
  std::size_t risk = 0;            ///< goal labels broken (0: every path usable as searched)
  bool exact = true;               ///< the costs are the least of every order
};

/// The labels of one object's path for bufferOrder(), each sorted (all empty for an object
/// without a path: it constrains nothing).
struct PathLabels {
  std::vector<PoseId> move;     ///< of the whole move
  std::vector<PoseId> reach;    ///< of its first segment, the arm's way to the object
  std::vector<PoseId> retreat;  ///< of its last segment, the arm's way back from the goal
};

/// The order of the file comment for `objects`, paths[i] the labels of objects[i]'s path,
/// between `start` and `goal`.
/// @throws Error (InvalidArgument) if paths and objects differ in size, or as
/// ConstraintGraph::fromLabels().
inline BufferOrder bufferOrder(const std::vector<ObjectId>& objects,
                               const std::vector<PathLabels>& paths, const Arrangement& start,
                               const Arrangement& goal,
                               BufferObjective objective = BufferObjective::FewestMoves,
                               std::size_t exactObjects = 20) {
  BufferOrder out;
  if (paths.size() != objects.size())
    throw Error(ErrorKind::InvalidArgument, "paths", "one label set per object required");
  std::vector<std::vector<PoseId>> labels;
  for (const PathLabels& path : paths) labels.push_back(path.move);
  const ConstraintGraph graph = ConstraintGraph::fromLabels(objects, labels, start, goal);
  const auto indexOf = [&](ObjectId o) {
    return static_cast<std::size_t>(std::find(objects.begin(), objects.end(), o) -
                                    objects.begin());
  };
  // One search over all objects when that is small enough: a buffer in one component may
  // break a goal label of another, which the components one by one would miss.
  out.exact = objects.size() <= exactObjects;
  const std::vector<std::vector<ObjectId>> components =
      out.exact ? std::vector<std::vector<ObjectId>>{objects} : graph.components();
  for (const std::vector<ObjectId>& component : components) {
    const std::size_t n = component.size();
    if (n > 64) {  // beyond the masks: kept in the order given, not searched
      out.exact = false;
      out.order.insert(out.order.end(), component.begin(), component.end());
      continue;
    }
    // By position in the component: the objects whose start is on each path, on its reach,
    // and whose goal is on the path (but the object's own start) and on its retreat.
    std::vector<std::uint64_t> onPath(n, 0), onReach(n, 0), directGoals(n, 0), retreatGoals(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      const PathLabels& path = paths[indexOf(component[i])];
      const auto on = [](const std::vector<PoseId>& set, PoseId p) {
        return std::binary_search(set.begin(), set.end(), p);
      };
      for (std::size_t j = 0; j < n; ++j) {
        if (j == i) continue;
        const std::uint64_t bit = std::uint64_t{1} << j;
        const PoseId from = start[component[j]], to = goal[component[j]];
        if (on(path.move, from)) onPath[i] |= bit;
        if (on(path.reach, from)) onReach[i] |= bit;
        if (on(path.move, to) && to != start[component[i]]) directGoals[i] |= bit;
        if (on(path.retreat, to)) retreatGoals[i] |= bit;
      }
    }
    // waitFirst[i]: the objects that must have left their start before position i is placed:
    // those on its path and those on the reach of each, closed (i among them if it stands in
    // the way of one: it is then placed from a buffer).
    std::vector<std::uint64_t> waitFirst(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      std::uint64_t closure = onPath[i];
      for (std::uint64_t grown = 0; grown != closure;) {
        grown = closure;
        for (std::uint64_t rest = grown; rest; rest &= rest - 1)
          closure |= onReach[static_cast<std::size_t>(__builtin_ctzll(rest))];
      }
      waitFirst[i] = closure;
    }
    // (risk, objects buffered, most in buffers at once) after placing position i when `placed`
    // is at goal and `left` has left its start, from `before`.
    using Cost = std::tuple<std::uint16_t, std::uint8_t, std::uint8_t>;
    const auto placing = [&](const Cost& before, std::size_t i, std::uint64_t placed,
                             std::uint64_t left) {
      const bool fromBuffer = ((left | waitFirst[i]) >> i & 1) != 0;
      const std::uint64_t broken = (fromBuffer ? retreatGoals[i] : directGoals[i]) & placed;
      const std::uint64_t newlyBuffered = waitFirst[i] & ~left;
      const std::uint64_t held = (left | waitFirst[i]) & ~placed;
      return Cost(static_cast<std::uint16_t>(std::get<0>(before) + __builtin_popcountll(broken)),
                  static_cast<std::uint8_t>(std::get<1>(before) +
                                            __builtin_popcountll(newlyBuffered)),
                  static_cast<std::uint8_t>(std::max<int>(std::get<2>(before),
                                                          __builtin_popcountll(held))));
    };
    std::vector<std::size_t> sequence;  // positions, in placement order
    if (n > exactObjects) {
      out.exact = false;
      std::uint64_t placed = 0, left = 0;
      Cost total{};
      while (sequence.size() < n) {
        std::size_t best = n;
        Cost bestCost{};
        for (std::size_t i = 0; i < n; ++i) {
          if (placed >> i & 1) continue;
          const Cost cost = placing(total, i, placed, left);
          if (best == n || cost < bestCost) {
            best = i;
            bestCost = cost;
          }
        }
        total = bestCost;
        left |= waitFirst[best] | std::uint64_t{1} << best;
        placed |= std::uint64_t{1} << best;
        sequence.push_back(best);
      }
    } else {
      const std::size_t states = std::size_t{1} << n, all = states - 1;
      std::vector<std::uint64_t> left(states, 0);  // left[S]: left their start once S is placed
      for (std::size_t s = 1; s < states; ++s) {
        const auto low = static_cast<std::size_t>(__builtin_ctzll(s));
        left[s] = left[s & (s - 1)] | waitFirst[low] | std::uint64_t{1} << low;
      }
      std::vector<Cost> cost(states);
      std::vector<bool> seen(states);
      std::vector<std::uint8_t> via(states);
      // Every order with at most `bound` objects in buffers at any time; false if none.
      const auto search = [&](std::size_t bound) {
        std::fill(seen.begin(), seen.end(), false);
        seen[0] = true;
        cost[0] = Cost{};
        for (std::size_t s = 0; s < all; ++s) {
          if (!seen[s]) continue;
          for (std::size_t i = 0; i < n; ++i) {
            const std::size_t next = s | std::size_t{1} << i;
            if (next == s) continue;
            const Cost c = placing(cost[s], i, s, left[s]);
            if (std::get<2>(c) > bound || (seen[next] && !(c < cost[next]))) continue;
            seen[next] = true;
            cost[next] = c;
            via[next] = static_cast<std::uint8_t>(i);
          }
        }
        return seen[all];
      };
      search(n);
      if (objective == BufferObjective::FewestAtOnce) {
        const Cost unbounded = cost[all];
        for (std::size_t bound = 0; bound < std::get<2>(unbounded); ++bound)
          if (search(bound) && std::get<0>(cost[all]) == std::get<0>(unbounded)) break;
        if (std::get<0>(cost[all]) != std::get<0>(unbounded) || !seen[all]) search(n);
      }
      for (std::size_t s = all; s != 0; s &= ~(std::size_t{1} << via[s]))
        sequence.push_back(via[s]);
      std::reverse(sequence.begin(), sequence.end());
    }
    // The costs along the sequence.
    std::uint64_t placed = 0, left = 0;
    Cost total{};
    for (std::size_t i : sequence) {
      total = placing(total, i, placed, left);
      for (std::size_t j = 0; j < n; ++j)
        if ((waitFirst[i] & ~left) >> j & 1) out.buffered.push_back(component[j]);
      left |= waitFirst[i] | std::uint64_t{1} << i;
      placed |= std::uint64_t{1} << i;
      out.order.push_back(component[i]);
    }
    out.risk += std::get<0>(total);
    out.mostAtOnce = std::max<std::size_t>(out.mostAtOnce, std::get<2>(total));
  }
  std::sort(out.buffered.begin(), out.buffered.end());
  return out;
}

}  // namespace rearrange
