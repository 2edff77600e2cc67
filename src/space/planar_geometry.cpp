// The 2-D geometry of PlanarSpace (planar_geometry.hpp): distances between points, segments and
// rectangles, and the swept-disc test every planar motion check uses.

#include "planar_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace rearrange::planar {

double pointSegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

double pointRectDistance(const Vec2& p, const PlanarRect& r) {
  const double dx = std::max({r.xmin - p.x(), 0.0, p.x() - r.xmax});
  const double dy = std::max({r.ymin - p.y(), 0.0, p.y() - r.ymax});
  return std::hypot(dx, dy);
}

bool segmentMeetsRect(const Vec2& a, const Vec2& b, const PlanarRect& r) {
  double t0 = 0.0, t1 = 1.0;
  const Vec2 d = b - a;
  const double p[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double q[4] = {a.x() - r.xmin, r.xmax - a.x(), a.y() - r.ymin, r.ymax - a.y()};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
    } else {
      const double t = q[i] / p[i];
      if (p[i] < 0.0)
        t0 = std::max(t0, t);
      else
        t1 = std::min(t1, t);
      if (t0 > t1) return false;
    }
  }
  return true;
}

double segmentRectDistance(const Vec2& a, const Vec2& b, const PlanarRect& r) {
  if (segmentMeetsRect(a, b, r)) return 0.0;
  double d = std::min(pointRectDistance(a, r), pointRectDistance(b, r));
  for (const Vec2& c :
       {Vec2(r.xmin, r.ymin), Vec2(r.xmax, r.ymin), Vec2(r.xmin, r.ymax), Vec2(r.xmax, r.ymax)})
    d = std::min(d, pointSegmentDistance(c, a, b));
  return d;
}

bool discInside(const Vec2& c, double radius, const PlanarRect& bounds) {
  return c.x() - radius >= bounds.xmin && c.x() + radius <= bounds.xmax &&
         c.y() - radius >= bounds.ymin && c.y() + radius <= bounds.ymax;
}

bool sweptClear(const Vec2& a, const Vec2& b, double radius, const PlanarScene& scene) {
  if (!discInside(a, radius, scene.bounds) || !discInside(b, radius, scene.bounds)) return false;
  for (const PlanarRect& r : scene.obstacles)
    if (segmentRectDistance(a, b, r) < radius) return false;
  return true;
}

Vec2 direction(GraspId grasp, int grasps) {
  const double angle = 2.0 * M_PI * grasp / grasps;
  return Vec2(std::cos(angle), std::sin(angle));
}

Vec2 poseCentre(const PlanarPose& p) { return Vec2(p.x, p.y); }

Vec2 toVec2(const Eigen::VectorXd& q) { return Vec2(q[0], q[1]); }

std::string describe(const Vec2& v) {
  std::ostringstream s;
  s << "(" << v.x() << ", " << v.y() << ")";
  return s.str();
}

}  // namespace rearrange::planar
