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
// prism_mesh as a shape of one body: its collision the mesh's convex hull
sim::ShapeInstance prism_piece(const Poly& poly, double z0, double z1, const sim::Rgba& color,
                               const std::string& source);
// the signed distance from a point to a rectangle of half size h centred at the origin
double rect_distance(const Vec2& q, const Vec2& h);
// The least signed distance from the outline of a rectangle (centre c, its first axis at angle
// `angle`, half sizes h; 9 points along each side) to a rectangle of half size rect_half centred at
// rect_c and turned by rect_yaw: how clear a footprint stays of a box
double outline_to_rect_distance(const Vec2& c, double angle, const Vec2& h, const Vec2& rect_c,
                                double rect_yaw, const Vec2& rect_half);
// the part of a convex polygon inside another convex polygon (counter-clockwise)
Poly clip_to(const Poly& poly, const Poly& convex);
// The part of a convex cell outside a hole that is star-shaped about c, as convex pieces: one wedge
// per hole edge (a, b), between the rays c->a and c->b, outside the edge, inside the cell; pieces
// under min_area are left out
std::vector<Poly> cell_outside_hole(const Poly& cell, const Poly& hole, const Vec2& c, double min_area);
// a star of n points: 2n vertices alternating between radii outer and inner, the first point at a0
Poly star(int n, double outer, double inner, double a0);
// A crescent: the disc of radius r at the origin minus the disc of radius bite_r at (bite_x, 0), as
// its two arcs from the upper horn round through -x to the lower horn, segments + 1 points each
struct Crescent {
  Poly outer, inner;
  Poly outline() const;  // counter-clockwise: the outer arc, then the inner arc back
};
Crescent crescent(double r, double bite_x, double bite_r, int segments);
// The midpoint of a polygon's extent along the direction of `angle`, on the line through `through`,
// over the band of half width `band` about that line (where a gripper's pads closing along that
// direction would touch it)
Vec2 extent_midpoint(const Poly& o, double angle, const Vec2& through, double band);

}  // namespace tudp::tasks::geom2
