#include "sphere_broad_phase.hpp"

#include <algorithm>
#include <cmath>

namespace rearrange::collision {

namespace {

constexpr int L = kSphereLanes;

/// Added to every covering sphere's radius: bounds the single-precision rounding of the forward
/// kinematics and the tests over a two-metre robot (about 1e-6 m) many times over.
constexpr float kFloatAllowance = 1e-4f;

/// One float per lane, as a GCC/Clang vector: arithmetic on it is one AVX instruction where the
/// CPU has AVX (two SSE ones otherwise), whatever the compiler's loop vectoriser would make of
/// loops over lanes. Aligned as a float, so that no container has to align it (unaligned vector
/// loads cost nothing extra on the CPUs that have AVX).
typedef float V __attribute__((vector_size(4 * L), aligned(4)));
typedef int VI __attribute__((vector_size(4 * L), aligned(4)));
static_assert(L == 8, "the lane vector types hold eight lanes");
// Every function taking or returning V is inlined into the kernel, so the baseline clone's
// vector ABI (which the compiler warns about) is never used across a call.
#pragma GCC diagnostic ignored "-Wpsabi"

/// The lanes of one joint value, wrapped so that containers keep V's alignment.
struct LaneValue {
  V v;
};

/// A pose per lane: rotation row-major, then translation.
struct LanePose {
  V m[12];
};
/// A point per lane.
struct LanePoint {
  V v[3];
};

void toFloats(const Eigen::Isometry3d& X, float* out) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out[3 * r + c] = static_cast<float>(X.linear()(r, c));
    out[9 + r] = static_cast<float>(X.translation()[r]);
  }
}

/// The index of `joint` among the group's joints, or -1.
int groupIndexOf(const robot::PlanningGroup& group, int joint) {
  const auto& joints = group.jointIndices();
  const auto found = std::find(joints.begin(), joints.end(), joint);
  return found == joints.end() ? -1 : static_cast<int>(found - joints.begin());
}

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
/// The kernel is compiled twice, for AVX2 and for the baseline; the loader picks the one the CPU
/// runs, so the build stays portable without -march=native.
#define REARRANGE_LANE_KERNEL __attribute__((target_clones("avx2", "default")))
#else
#define REARRANGE_LANE_KERNEL
#endif
#define REARRANGE_INLINE inline __attribute__((always_inline))

REARRANGE_INLINE V splat(float x) { return V{} + x; }
REARRANGE_INLINE V vmax(V a, V b) { return a > b ? a : b; }
REARRANGE_INLINE V vmin(V a, V b) { return a < b ? a : b; }
REARRANGE_INLINE V vabs(V a) { return a < 0.0f ? -a : a; }
REARRANGE_INLINE V vsqrt(V a) {
  // Element-wise: GCC makes it one vector square root (the file builds with -fno-math-errno).
  V out;
  for (int l = 0; l < L; ++l) out[l] = std::sqrt(a[l]);
  return out;
}
/// The lanes where `inside` holds, as bits.
REARRANGE_INLINE unsigned laneBits(VI inside) {
  const VI bit = {1, 2, 4, 8, 16, 32, 64, 128};
  const VI b = inside & bit;
  return static_cast<unsigned>(b[0] | b[1] | b[2] | b[3] | b[4] | b[5] | b[6] | b[7]);
}

/// sin and cos of each lane: the angle reduced to [-pi, pi], its half's sine and cosine by their
/// Taylor series (error below 1e-7 there), then the double-angle formulas. Plain arithmetic, so it
/// vectorises, unlike std::sin.
REARRANGE_INLINE void sinCos(V angle, V& s, V& c) {
  const V turns = angle * 0.159154943f;
  const V rounded = turns + (turns >= 0.0f ? splat(0.5f) : splat(-0.5f));
  const V k = __builtin_convertvector(__builtin_convertvector(rounded, VI), V);
  const V h = 0.5f * (angle - k * 6.28318531f), h2 = h * h;
  const V sh =
      h * (1.0f + h2 * (-1.0f / 6 +
                        h2 * (1.0f / 120 + h2 * (-1.0f / 5040 +
                                                 h2 * (1.0f / 362880 + h2 * (-1.0f / 39916800))))));
  const V ch =
      1.0f +
      h2 * (-0.5f + h2 * (1.0f / 24 + h2 * (-1.0f / 720 +
                                            h2 * (1.0f / 40320 + h2 * (-1.0f / 3628800 +
                                                                       h2 * (1.0f / 479001600))))));
  s = 2.0f * sh * ch;
  c = 1.0f - 2.0f * sh * sh;
}

/// Forward kinematics of every moving link, one configuration per lane (q[j]: joint j's lanes).
REARRANGE_INLINE void laneKinematics(const std::vector<SphereBroadPhase::Step>& steps,
                                     const LaneValue* q, LanePose* poses) {
  for (std::size_t slot = 0; slot < steps.size(); ++slot) {
    const SphereBroadPhase::Step& step = steps[slot];
    LanePose& X = poses[slot];
    const float* A = step.A;
    if (step.parentSlot < 0) {
      for (int i = 0; i < 12; ++i) X.m[i] = splat(A[i]);
    } else {
      const LanePose& P = poses[step.parentSlot];
      for (int r = 0; r < 3; ++r) {
        const V p0 = P.m[3 * r], p1 = P.m[3 * r + 1], p2 = P.m[3 * r + 2];
        for (int c = 0; c < 3; ++c) X.m[3 * r + c] = p0 * A[c] + p1 * A[3 + c] + p2 * A[6 + c];
        X.m[9 + r] = p0 * A[9] + p1 * A[10] + p2 * A[11] + P.m[9 + r];
      }
    }
    if (step.kind == 0) continue;
    const float* u = step.axis;
    const V value = step.multiplier * q[step.groupIndex].v + step.offset;
    if (step.kind == 2) {
      for (int r = 0; r < 3; ++r)
        X.m[9 + r] += (X.m[3 * r] * u[0] + X.m[3 * r + 1] * u[1] + X.m[3 * r + 2] * u[2]) * value;
      continue;
    }
    V s, c;
    sinCos(value, s, c);
    // Rodrigues: M = c I + s [u]x + (1 - c) u u^T; then X = X * M.
    const V k = 1.0f - c;
    const V M[9] = {
        c + k * (u[0] * u[0]),        k * (u[0] * u[1]) - s * u[2], k * (u[0] * u[2]) + s * u[1],
        k * (u[1] * u[0]) + s * u[2], c + k * (u[1] * u[1]),        k * (u[1] * u[2]) - s * u[0],
        k * (u[2] * u[0]) - s * u[1], k * (u[2] * u[1]) + s * u[0], c + k * (u[2] * u[2])};
    for (int r = 0; r < 3; ++r) {
      const V x0 = X.m[3 * r], x1 = X.m[3 * r + 1], x2 = X.m[3 * r + 2];
      for (int col = 0; col < 3; ++col)
        X.m[3 * r + col] = x0 * M[col] + x1 * M[3 + col] + x2 * M[6 + col];
    }
  }
}

/// The world position of local point p in each lane's pose X.
REARRANGE_INLINE void placePoint(const LanePose& X, const float* p, LanePoint& w) {
  for (int r = 0; r < 3; ++r)
    w.v[r] = X.m[3 * r] * p[0] + X.m[3 * r + 1] * p[1] + X.m[3 * r + 2] * p[2] + X.m[9 + r];
}

/// The lanes whose sphere (centre w, radius r) meets the primitive.
REARRANGE_INLINE unsigned meets(const SpherePrimitive& p, const LanePoint& w, float r) {
  const float reach = r + p.grow;
  const V x = w.v[0] - p.origin[0], y = w.v[1] - p.origin[1], z = w.v[2] - p.origin[2];
  V d2;
  if (p.kind == SpherePrimitive::Kind::Capsule) {
    const V t =
        vmin(vmax((x * p.half[0] + y * p.half[1] + z * p.half[2]) * p.invLength2, splat(0.0f)),
             splat(1.0f));
    const V ex = x - t * p.half[0], ey = y - t * p.half[1], ez = z - t * p.half[2];
    d2 = ex * ex + ey * ey + ez * ez;
  } else {
    const float* R = p.toLocal;
    const V lx = R[0] * x + R[1] * y + R[2] * z;
    const V ly = R[3] * x + R[4] * y + R[5] * z;
    const V lz = R[6] * x + R[7] * y + R[8] * z;
    if (p.kind == SpherePrimitive::Kind::Box) {
      const V ex = vmax(vabs(lx) - p.half[0], splat(0.0f));
      const V ey = vmax(vabs(ly) - p.half[1], splat(0.0f));
      const V ez = vmax(vabs(lz) - p.half[2], splat(0.0f));
      d2 = ex * ex + ey * ey + ez * ez;
    } else {
      const V er = vmax(vsqrt(lx * lx + ly * ly) - p.half[0], splat(0.0f));
      const V ez = vmax(vabs(lz) - p.half[1], splat(0.0f));
      d2 = er * er + ez * ez;
    }
  }
  return laneBits(d2 <= reach * reach);
}

/// The lanes where spheres (centre a, radius ra) and (b, rb) meet.
REARRANGE_INLINE unsigned meets(const LanePoint& a, float ra, const LanePoint& b, float rb) {
  const V x = a.v[0] - b.v[0], y = a.v[1] - b.v[1], z = a.v[2] - b.v[2];
  return laneBits(x * x + y * y + z * z <= (ra + rb) * (ra + rb));
}

/// Per-batch state: the link poses, the world centres of each shape's bound, and those of its
/// clusters and spheres once a test needs them.
struct LaneScratch {
  std::vector<LanePose> poses;
  std::vector<LanePoint> shapes, clusters, spheres;
  std::vector<char> placed;  ///< per shape: its clusters and spheres are placed
};

}  // namespace

SpherePrimitive::SpherePrimitive(const PreparedShape& shape, const Eigen::Isometry3d& X_WS) {
  const geometry::Shape& s = shape.shape();
  const auto setFrame = [&](const Eigen::Isometry3d& X_WF) {
    const Eigen::Matrix3d toLocal = X_WF.linear().transpose();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) this->toLocal[3 * r + c] = static_cast<float>(toLocal(r, c));
      origin[r] = static_cast<float>(X_WF.translation()[r]);
    }
  };
  switch (s.kind) {
    case geometry::ShapeKind::Sphere:
    case geometry::ShapeKind::Capsule: {
      kind = Kind::Capsule;
      const Eigen::Vector3d a = X_WS * Eigen::Vector3d(0.0, 0.0, -0.5 * s.length);
      const Eigen::Vector3d d = X_WS.linear() * Eigen::Vector3d(0.0, 0.0, s.length);
      for (int r = 0; r < 3; ++r) {
        origin[r] = static_cast<float>(a[r]);
        half[r] = static_cast<float>(d[r]);
      }
      grow = static_cast<float>(s.radius);
      invLength2 = s.length > 0.0 ? static_cast<float>(1.0 / d.squaredNorm()) : 0.0f;
      break;
    }
    case geometry::ShapeKind::Cylinder:
      kind = Kind::Cylinder;
      setFrame(X_WS);
      half[0] = static_cast<float>(s.radius);
      half[1] = static_cast<float>(0.5 * s.length);
      break;
    case geometry::ShapeKind::Box:
    case geometry::ShapeKind::Mesh: {
      kind = Kind::Box;
      const PreparedShape::OrientedBox& box = shape.outerBox();
      setFrame(X_WS * box.X_SB);
      for (int r = 0; r < 3; ++r) half[r] = static_cast<float>(box.half[r]);
      break;
    }
  }
}

SphereBroadPhase::SphereBroadPhase(
    const robot::PlanningGroup& group, const std::vector<MovingShape>& moving,
    const std::vector<std::pair<PreparedShape, Eigen::Isometry3d>>& fixed,
    const std::vector<std::pair<PreparedShape, Eigen::Isometry3d>>& obstacles) {
  model_.dof = group.dof();
  const robot::RobotModel& model = group.model();
  std::vector<int> slotOf(model.links().size(), -1);
  for (std::size_t i = 0; i < group.movingLinks().size(); ++i)
    slotOf[static_cast<std::size_t>(group.movingLinks()[i])] = static_cast<int>(i);
  for (int link : group.movingLinks()) {
    const robot::Joint& joint = model.joint(model.link(link).parentJoint);
    Step step;
    step.parentSlot = slotOf[static_cast<std::size_t>(joint.parentLink)];
    Eigen::Isometry3d A = joint.X_PJ;
    if (step.parentSlot < 0)
      A = group.fixedLinkPoses()[static_cast<std::size_t>(joint.parentLink)] * A;
    const int jointIndex = model.link(link).parentJoint;
    step.groupIndex = groupIndexOf(group, jointIndex);
    if (step.groupIndex < 0 && joint.mimicJoint >= 0) {
      step.groupIndex = groupIndexOf(group, joint.mimicJoint);
      step.multiplier = static_cast<float>(joint.mimicMultiplier);
      step.offset = static_cast<float>(joint.mimicOffset);
    }
    if (step.groupIndex < 0 || !joint.movable()) {
      // Not moved by the group: its motion at the fixed configuration is part of A.
      A = A * joint.motion(model.jointValue(jointIndex, group.fixedConfiguration()));
      step.groupIndex = -1;
    } else {
      step.kind = joint.type == robot::JointType::Prismatic ? 2 : 1;
      const Eigen::Vector3d u = joint.axis.normalized();
      for (int r = 0; r < 3; ++r) step.axis[r] = static_cast<float>(u[r]);
    }
    toFloats(A, step.A);
    model_.steps.push_back(step);
  }

  // The ball around `balls` (centres in the link frame, radii), and the three levels built on it.
  const auto around = [](const std::vector<std::pair<Eigen::Vector3d, double>>& balls, int first,
                         int count) {
    geometry::Aabb box;
    for (int i = first; i < first + count; ++i)
      box.extend(balls[static_cast<std::size_t>(i)].first);
    const Eigen::Vector3d c = 0.5 * (box.min + box.max);
    double radius = 0.0;
    for (int i = first; i < first + count; ++i)
      radius = std::max(radius, (balls[static_cast<std::size_t>(i)].first - c).norm() +
                                    balls[static_cast<std::size_t>(i)].second);
    Bound out;
    for (int r = 0; r < 3; ++r) out.center[r] = static_cast<float>(c[r]);
    out.radius = static_cast<float>(radius) + 2.0f * kFloatAllowance;
    return out;
  };
  for (const MovingShape& m : moving) {
    std::vector<std::pair<Eigen::Vector3d, double>> spheres, clusters;
    for (const Sphere& s : m.spheres) spheres.emplace_back(m.X_LS * s.center, s.radius);
    const int firstSphere = static_cast<int>(model_.radii.size());
    for (const auto& [c, r] : spheres) {
      for (int k = 0; k < 3; ++k) model_.centers.push_back(static_cast<float>(c[k]));
      model_.radii.push_back(static_cast<float>(r) + kFloatAllowance);
    }
    Bound shape;
    shape.first = static_cast<int>(model_.clusters.size());
    const int count = static_cast<int>(spheres.size());
    for (int first = 0; first < count; first += kClusterSize) {
      Bound cluster = around(spheres, first, std::min(kClusterSize, count - first));
      clusters.emplace_back(
          Eigen::Vector3d(cluster.center[0], cluster.center[1], cluster.center[2]), cluster.radius);
      cluster.first = firstSphere + first;
      cluster.count = std::min(kClusterSize, count - first);
      model_.clusters.push_back(cluster);
    }
    const Bound outer = around(clusters, 0, static_cast<int>(clusters.size()));
    std::copy(outer.center, outer.center + 3, shape.center);
    shape.radius = outer.radius;
    shape.count = static_cast<int>(clusters.size());
    model_.shapes.push_back(shape);
    model_.shapeSlot.push_back(m.slot);
  }
  for (const auto& [shape, X_WS] : fixed) model_.fixed.emplace_back(shape, X_WS);
  for (const auto& [shape, X_WS] : obstacles) model_.obstacles.emplace_back(shape, X_WS);
}

namespace {

/// One batch of lanes: the lanes (of `active`) whose spheres may touch something the query names.
REARRANGE_LANE_KERNEL unsigned batchMayCollide(const SphereBroadPhase::Model& model,
                                               const LaneValue* q,
                                               const std::vector<std::pair<int, int>>& pairs,
                                               const std::vector<int>& pairIds,
                                               const std::vector<int>& obstacleShapes,
                                               unsigned active, LaneScratch& scratch) {
  using Bound = SphereBroadPhase::Bound;
  scratch.poses.resize(model.steps.size());
  laneKinematics(model.steps, q, scratch.poses.data());
  const std::size_t n = model.shapes.size();
  scratch.shapes.resize(n);
  scratch.clusters.resize(model.clusters.size());
  scratch.spheres.resize(model.radii.size());
  scratch.placed.assign(n, 0);
  const auto pose = [&](int shape) __attribute__((always_inline))->const LanePose& {
    return scratch
        .poses[static_cast<std::size_t>(model.shapeSlot[static_cast<std::size_t>(shape)])];
  };
  for (std::size_t i = 0; i < n; ++i)
    placePoint(pose(static_cast<int>(i)), model.shapes[i].center, scratch.shapes[i]);
  // A shape's clusters and spheres, placed on first use.
  const auto place = [&](int shape) __attribute__((always_inline)) {
    if (scratch.placed[static_cast<std::size_t>(shape)]) return;
    scratch.placed[static_cast<std::size_t>(shape)] = 1;
    const Bound& s = model.shapes[static_cast<std::size_t>(shape)];
    const LanePose& X = pose(shape);
    for (int c = s.first; c < s.first + s.count; ++c) {
      const Bound& cluster = model.clusters[static_cast<std::size_t>(c)];
      placePoint(X, cluster.center, scratch.clusters[static_cast<std::size_t>(c)]);
      for (int k = cluster.first; k < cluster.first + cluster.count; ++k)
        placePoint(X, &model.centers[static_cast<std::size_t>(3 * k)],
                   scratch.spheres[static_cast<std::size_t>(k)]);
    }
  };
  const auto cluster = [&](int c) __attribute__((always_inline))->const LanePoint& {
    return scratch.clusters[static_cast<std::size_t>(c)];
  };
  const auto sphere = [&](int k) __attribute__((always_inline))->const LanePoint& {
    return scratch.spheres[static_cast<std::size_t>(k)];
  };
  const auto radius = [&](int k) __attribute__((always_inline)) {
    return model.radii[static_cast<std::size_t>(k)];
  };
  // The open lanes where shape a's spheres meet primitive p, level by level.
  const auto shapeMeetsPrimitive = [&](int a, const SpherePrimitive& p, unsigned open)
      __attribute__((always_inline)) {
    const Bound& s = model.shapes[static_cast<std::size_t>(a)];
    if (!(meets(p, scratch.shapes[static_cast<std::size_t>(a)], s.radius) & open)) return 0u;
    place(a);
    unsigned hit = 0;
    for (int c = s.first; c < s.first + s.count && (open & ~hit); ++c) {
      const Bound& cl = model.clusters[static_cast<std::size_t>(c)];
      if (!(meets(p, cluster(c), cl.radius) & open & ~hit)) continue;
      for (int k = cl.first; k < cl.first + cl.count; ++k) hit |= meets(p, sphere(k), radius(k));
    }
    return hit & open;
  };
  // The open lanes where the spheres of moving shapes a and b meet.
  const auto shapesMeet = [&](int a, int b, unsigned open) __attribute__((always_inline)) {
    const Bound &sa = model.shapes[static_cast<std::size_t>(a)],
                &sb = model.shapes[static_cast<std::size_t>(b)];
    if (!(meets(scratch.shapes[static_cast<std::size_t>(a)], sa.radius,
                scratch.shapes[static_cast<std::size_t>(b)], sb.radius) &
          open))
      return 0u;
    place(a);
    place(b);
    unsigned hit = 0;
    for (int i = sa.first; i < sa.first + sa.count && (open & ~hit); ++i) {
      const Bound& ci = model.clusters[static_cast<std::size_t>(i)];
      if (!(meets(cluster(i), ci.radius, scratch.shapes[static_cast<std::size_t>(b)], sb.radius) &
            open & ~hit))
        continue;
      for (int j = sb.first; j < sb.first + sb.count; ++j) {
        const Bound& cj = model.clusters[static_cast<std::size_t>(j)];
        if (!(meets(cluster(i), ci.radius, cluster(j), cj.radius) & open & ~hit)) continue;
        for (int k = ci.first; k < ci.first + ci.count; ++k)
          for (int m = cj.first; m < cj.first + cj.count; ++m)
            hit |= meets(sphere(k), radius(k), sphere(m), radius(m));
      }
    }
    return hit & open;
  };

  unsigned hit = 0;
  for (int id : pairIds) {
    const unsigned open = active & ~hit;
    if (!open) return hit;
    const auto [a, b] = pairs[static_cast<std::size_t>(id)];
    hit |= static_cast<std::size_t>(b) >= n
               ? shapeMeetsPrimitive(a, model.fixed[static_cast<std::size_t>(b) - n], open)
               : shapesMeet(a, b, open);
  }
  for (int a : obstacleShapes)
    for (const SpherePrimitive& o : model.obstacles) {
      const unsigned open = active & ~hit;
      if (!open) return hit;
      hit |= shapeMeetsPrimitive(a, o, open);
    }
  return hit;
}

}  // namespace

void SphereBroadPhase::mayCollide(const double* const* qs, std::size_t count,
                                  const std::vector<std::pair<int, int>>& pairs,
                                  const std::vector<int>& pairIds,
                                  const std::vector<int>& obstacleShapes, char* mayCollide) const {
  thread_local LaneScratch scratch;
  thread_local std::vector<LaneValue> lanes;
  const int dof = model_.dof;
  lanes.resize(static_cast<std::size_t>(dof));
  for (std::size_t first = 0; first < count; first += L) {
    const std::size_t used = std::min<std::size_t>(L, count - first);
    // Joint values in single precision lose up to 1e-7 rad: within kFloatAllowance at 2 m. Idle
    // lanes repeat the batch's first configuration.
    for (int j = 0; j < dof; ++j)
      for (std::size_t l = 0; l < L; ++l)
        lanes[static_cast<std::size_t>(j)].v[l] =
            static_cast<float>(qs[first + (l < used ? l : 0)][j]);
    const unsigned active = (1u << used) - 1u;
    const unsigned hit =
        batchMayCollide(model_, lanes.data(), pairs, pairIds, obstacleShapes, active, scratch);
    for (std::size_t l = 0; l < used; ++l) mayCollide[first + l] = static_cast<char>(hit >> l & 1u);
  }
}

}  // namespace rearrange::collision
