// A convex piece minus a convex set given by half-spaces, as convex pieces: the subtraction step of
// the cut-cell geometry (transfer/cut_cells.cpp), for the fluid part of a cell (2D polygons, 3D
// polyhedra) and for the solid's wall facets (segments in 2D, planar polygons in 3D).
//
//   P \ C = union_k  P ∩ {outside plane k} ∩ {inside planes j < k},   C = ∩_k {inside plane k}
//
// (the pieces are disjoint up to their common boundaries, so measures add and a region already
// removed is never removed twice: subtracting several overlapping convex sets one after the other
// gives exactly P minus their union).  Vertices are classified by their signed distances with the
// round-off length `tol`: a piece within tol of the outside of one plane is disjoint from C (kept
// whole), within tol of the inside of all planes is contained (dropped); planes P lies inside of
// (up to tol) are skipped, and pieces of measure <= min_measure (round-off slivers) are dropped.
// Clipping itself has no tolerance (geom/polyhedron.hpp; Sutherland & Hodgman for polygons, then
// consecutive vertices closer than tol are merged).
#pragma once

#include <vector>

#include "geom/polygon.hpp"
#include "geom/polyhedron.hpp"
#include "geom/simplex_quadrature.hpp"

namespace fracfsi::geom {

// Half-plane {x : dot(n, x) + d >= 0}, n a unit vector.
struct Line2 {
  Vec2 n;
  double d = 0;
};
inline double signed_distance(const Line2& l, Vec2 x) { return dot(l.n, x) + l.d; }
inline Line2 flipped(const Line2& l) { return {Vec2{-l.n.x, -l.n.y}, -l.d}; }
inline Plane flipped(const Plane& p) { return {Vec3{-p.n.x, -p.n.y, -p.n.z}, -p.d}; }
// Inward line of the edge a -> b of a counter-clockwise polygon.
Line2 line_left_of(Vec2 a, Vec2 b);

// Segment (a 2D wall facet).
struct Segment2 {
  Vec2 a, b;
};
inline double measure(const Segment2& s) { return norm(s.b - s.a); }

// Planar convex polygon in 3D (a 3D wall facet), vertices in cyclic order.
struct Polygon3 {
  int n = 0;
  Vec3 v[kMaxPolygonVertices];
};
double measure(const Polygon3& p);  // area
inline double measure(const Polygon2& p) { return area(p); }
inline double measure(const Polyhedron& p) { return p.volume(); }

// Keep the part inside the half-space; false if nothing (of positive extent) is left.
bool clip(Segment2& s, const Line2& l);
bool clip(Polygon2& p, const Line2& l, double tol);
bool clip(Polygon3& p, const Plane& pl, double tol);

enum class Overlap { Disjoint, Contained, Cut };

// Append the convex pieces of p minus {inside all planes} to out (p itself when Disjoint, nothing
// when Contained) and say which case it was.
Overlap subtract(const Polygon2& p, const Line2* planes, int n, double tol, double min_measure,
                 std::vector<Polygon2>& out);
Overlap subtract(const Polyhedron& p, const Plane* planes, int n, double tol, double min_measure,
                 std::vector<Polyhedron>& out);
Overlap subtract(const Segment2& p, const Line2* planes, int n, double tol, double min_measure,
                 std::vector<Segment2>& out);
Overlap subtract(const Polygon3& p, const Plane* planes, int n, double tol, double min_measure,
                 std::vector<Polygon3>& out);

// Split p by a plane: if its vertices lie on both sides by more than tol, append both parts (of
// measure > min_measure) and return true; otherwise append p itself and return false.
bool split(const Polygon2& p, const Line2& l, double tol, double min_measure, std::vector<Polygon2>& out);
bool split(const Polyhedron& p, const Plane& pl, double tol, double min_measure, std::vector<Polyhedron>& out);

// Bounding box and vertex average (an interior point of a non-degenerate convex piece).
Aabb bounding_box(const Polygon2& p);
Aabb bounding_box(const Polyhedron& p);
Vec3 vertex_mean(const Polygon2& p);
Vec3 vertex_mean(const Polyhedron& p);

// Pieces with more than max_vertices vertices are replaced by their fan simplices (triangles /
// tetrahedra of measure > min_measure), so that further clipping stays within the fixed capacity.
void split_large(std::vector<Polygon2>& pieces, int max_vertices, double min_measure);
void split_large(std::vector<Polyhedron>& pieces, int max_vertices, double min_measure);

// Fan triangles of a convex polygon in 3D (area > min_area), appended.
void triangulate(const Polygon3& p, double min_area, std::vector<Triangle3>& out);

}  // namespace fracfsi::geom
