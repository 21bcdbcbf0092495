// Polygons in the plane, for tasks built of extruded outlines (the shape sorter's shapes, holes and
// plate pieces): convex clipping and hulls, regular polygons, offsets, placement, extrusion to a mesh.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "sim/shape.h"

namespace tudp::tasks::geom2 {

using Vec2 = Eigen::Vector2d;
using Poly = std::vector<Vec2>;  // a polygon, counter-clockwise seen from above

double cross2(const Vec2& a, const Vec2& b);
// the area, positive for a counter-clockwise polygon
double signed_area(const Poly& p);
// the part of a convex polygon where n . q <= c (Sutherland-Hodgman, one plane)
Poly clip(const Poly& poly, const Vec2& n, double c);
// the convex hull, counter-clockwise (Andrew's monotone chain)
Poly hull(Poly pts);
// n vertices at radius r, the first at angle a0, centred at c
Poly regular(int n, double r, double a0, const Vec2& c = Vec2::Zero());
// a polygon standing for a circle, outside it (its edges tangent to it)
Poly circle_outside(double r, int n, const Vec2& c = Vec2::Zero());
// a polygon pushed out by d (each edge moved out along its normal, mitred corners)
Poly offset(const Poly& p, double d);
// p turned by yaw about the origin, then moved to c
Poly transformed(const Poly& p, double yaw, const Vec2& c);
// A convex polygon extruded from z0 to z1: one convex piece, faces counter-clockwise seen from outside
std::shared_ptr<const sim::TriMesh> prism_mesh(Poly poly, double z0, double z1, const std::string& source);
// the signed distance from a point to a rectangle of half size h centred at the origin
double rect_distance(const Vec2& q, const Vec2& h);

}  // namespace tudp::tasks::geom2
