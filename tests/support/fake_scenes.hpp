#pragma once
/// @file
/// The paper's situations built exactly on FakeSpace. Objects A, B, C, D are ids 0..3; sX and gX
/// name the start and goal poses of X.

#include <algorithm>
#include <vector>

#include "support/fake_space.hpp"

namespace rearrange::testing {

struct FakeScene {
  FakeSpace space;
  Instance instance;
};

enum : ObjectId { A = 0, B = 1, C = 2, D = 3 };

/// Four objects with start poses 0..3 and goal poses 4..7 (poses on a line, far apart).
inline FakeScene fourObjects() {
  FakeScene s;
  for (int i = 0; i < 8; ++i) s.space.addPose(i, i < 4 ? 0.0 : 1.0);
  s.instance.objectTypes = {0, 0, 0, 0};
  s.instance.start = Arrangement({0, 1, 2, 3});
  s.instance.goal = Arrangement({4, 5, 6, 7});
  return s;
}
inline PoseId startOf(ObjectId o) { return o; }
inline PoseId goalOf(ObjectId o) { return o + 4; }

/// Fig. 2: the only monotone order is B, A, D, C. A's path is free, but A at its goal blocks B's
/// path; D's path crosses A's start; C's path crosses D's start. Moving A first is a dead end.
inline FakeScene fig2() {
  FakeScene s = fourObjects();
  s.space.addPath(A, startOf(A), goalOf(A), {});
  s.space.addPath(B, startOf(B), goalOf(B), {goalOf(A)});
  s.space.addPath(C, startOf(C), goalOf(C), {startOf(D)});
  s.space.addPath(D, startOf(D), goalOf(D), {startOf(A)});
  return s;
}

/// Fig. 3 bottom: the MCR paths of A, B, C form a cycle (A crosses B's start, B crosses C's, C
/// crosses A's) and D is free. No monotone solution exists.
inline FakeScene fig3Cycle() {
  FakeScene s = fourObjects();
  s.space.addPath(A, startOf(A), goalOf(A), {startOf(B)});
  s.space.addPath(B, startOf(B), goalOf(B), {startOf(C)});
  s.space.addPath(C, startOf(C), goalOf(C), {startOf(A)});
  s.space.addPath(D, startOf(D), goalOf(D), {});
  return s;
}

/// Fig. 3 bottom with a way out: A also has a longer path that crosses D's start instead of B's,
/// and B's path crosses D's start too (so D comes first). Alg. 2 sees the cycle A, B, C; once D is
/// at its goal, A's longer path is free and the component decouples into A, C, B.
inline FakeScene fig3Decouplable() {
  FakeScene s = fourObjects();
  s.space.addPath(A, startOf(A), goalOf(A), {startOf(B)}, 1.0);
  s.space.addPath(A, startOf(A), goalOf(A), {startOf(D)}, 2.0);
  s.space.addPath(B, startOf(B), goalOf(B), {startOf(C), startOf(D)});
  s.space.addPath(C, startOf(C), goalOf(C), {startOf(A)});
  s.space.addPath(D, startOf(D), goalOf(D), {});
  return s;
}

/// A dead-end corridor entered from pose 0 (pose 1 lies deeper) with two buffer poses 2 and 3
/// beside the entrance. A path between a and b crosses every corridor pose up to the deeper of
/// the two, and a and b themselves. A at 0 and B at 1 must swap: no monotone solution exists, the
/// shortest solution is A to a buffer, B to the other, A to 1, B to 0.
inline FakeScene corridorSwap() {
  FakeScene s;
  s.space.addPose(0.0, 0.0);    // corridor entrance
  s.space.addPose(1.0, 0.0);    // corridor end
  s.space.addPose(-1.0, 1.0);   // buffer
  s.space.addPose(-1.0, -1.0);  // buffer
  s.space.setRule([](ObjectId, PoseId a, PoseId b) {
    const auto depth = [](PoseId p) { return p <= 1 ? p + 1 : 0; };
    std::vector<PoseId> labels{a, b};
    for (PoseId p = 0; p <= 1; ++p)
      if (depth(p) <= std::max(depth(a), depth(b))) labels.push_back(p);
    std::sort(labels.begin(), labels.end());
    labels.erase(std::unique(labels.begin(), labels.end()), labels.end());
    return std::vector<FakeSpace::Path>{{labels, 1.0}};
  });
  s.instance.objectTypes = {0, 0};
  s.instance.start = Arrangement({0, 1});
  s.instance.goal = Arrangement({1, 0});
  return s;
}

/// The objects of a move sequence, in order.
inline std::vector<ObjectId> objectsOf(const std::vector<Move>& moves) {
  std::vector<ObjectId> out;
  for (const Move& m : moves) out.push_back(m.object);
  return out;
}

}  // namespace rearrange::testing
