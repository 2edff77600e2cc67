#pragma once
/// @file
/// Internal header (src/, not installed): the 2-D geometry of PlanarSpace, shared by the space
/// (planar_space.cpp) and its plan replay (planar_plan_check.cpp). Lengths in metres.

#include <Eigen/Core>
#include <string>

#include "rearrange/space/planar_space.hpp"

namespace rearrange::planar {

using Vec2 = Eigen::Vector2d;

/// Distance from point p to segment ab.
double pointSegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b);
/// Distance from point p to the closed rectangle r (0 inside).
double pointRectDistance(const Vec2& p, const PlanarRect& r);
/// True iff segment ab meets the closed rectangle (Liang-Barsky clipping).
bool segmentMeetsRect(const Vec2& a, const Vec2& b, const PlanarRect& r);
/// Distance between segment ab and a rectangle (0 if they meet). For disjoint convex sets in the
/// plane the closest pair has an endpoint of the segment or a corner of the rectangle.
double segmentRectDistance(const Vec2& a, const Vec2& b, const PlanarRect& r);
/// True iff the disc of `radius` at c lies inside `bounds`.
bool discInside(const Vec2& c, double radius, const PlanarRect& bounds);
/// True iff a disc of `radius` swept along ab stays inside `bounds` and touches no obstacle
/// (touching is allowed).
bool sweptClear(const Vec2& a, const Vec2& b, double radius, const PlanarScene& scene);
/// The unit approach direction of grasp g of G: angle 2πg/G.
Vec2 direction(GraspId grasp, int grasps);
/// The centre of a placement.
Vec2 poseCentre(const PlanarPose& p);
/// The first two coordinates of a configuration.
Vec2 toVec2(const Eigen::VectorXd& q);
/// "(x, y)", for messages.
std::string describe(const Vec2& v);

}  // namespace rearrange::planar
