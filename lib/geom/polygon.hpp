// Exact intersection of convex polygons in 2D (triangles, convex quadrilaterals).
//
// Algorithm: Sutherland & Hodgman, "Reentrant polygon clipping", CACM 17(1), 1974: the subject
// polygon is clipped successively by the (inward) half-plane of every edge of the convex clipper.
// Both inputs may have either orientation; the result is counter-clockwise.
//
// Robustness (see docs/transfer-geometry.md):
//  * Points are classified by the sign of their distance to the clip line with no tolerance
//    (distance 0 counts as inside); an intersection point is interpolated from the inside end
//    point, so the denominator is strictly positive: no NaN, no division by zero.
//  * The only tolerance is the round-off length  tol = kRoundTol * L,  L = the largest coordinate
//    magnitude / element size of the pair (rounding the input coordinates already moves points by
//    about that much).  Consecutive vertices closer than tol are merged after every pass, and a
//    result whose area is below tol times the smaller element size (a sliver of two cells that
//    merely touch) is returned as empty.  So shared edges, coincident vertices, vertex-on-edge
//    configurations give clean polygons, while a genuine overlap of meshes offset by 1e-14 is
//    kept.
//  * A result with fewer than three vertices or non-positive area is returned as empty (n = 0,
//    area 0): the area is never negative or NaN.  Degenerate inputs (zero-area triangles,
//    coincident nodes) intersect to the empty polygon.
//  * Everything lives in fixed-capacity arrays: no heap allocation.
//
// Quadrilaterals of a 2D mesh are planar by construction.  A convex quad is treated as a convex
// polygon (its bilinear image is exactly that polygon).  A non-convex quad (only possible for an
// inverted/badly distorted cell) must first be split with convex_pieces(), which cuts it along the
// diagonal through the reflex vertex into two triangles (the union is again exactly the quad).
#pragma once

#include "geom/vec.hpp"

namespace fracfsi::geom {

// Capacity of a polygon: a convex m-gon clipped by a convex n-gon has at most m + n vertices.
constexpr int kMaxPolygonVertices = 32;
// Largest input polygon accepted by clip_convex().
constexpr int kMaxClipInput = 12;

struct Polygon2 {
  int n = 0;
  Vec2 v[kMaxPolygonVertices];
};

// Signed (shoelace) area, positive for counter-clockwise vertices.
double signed_area(const Vec2* p, int n);
inline double area(const Polygon2& p) { return signed_area(p.v, p.n); }

// True if the polygon is strictly convex or has collinear/duplicate vertices but no reflex turn
// (either orientation) and non-zero area.
bool is_convex(const Vec2* p, int n);

// Intersection of two convex polygons (either orientation, n <= kMaxClipInput each).
// Writes the counter-clockwise intersection polygon to `out` and returns its area (>= 0).
double clip_convex(const Vec2* subject, int ns, const Vec2* clipper, int nc, Polygon2& out);

// Pair wrappers (quads must be convex; see convex_pieces() otherwise).
inline double intersect_triangles(const Vec2 a[3], const Vec2 b[3], Polygon2& out) {
  return clip_convex(a, 3, b, 3, out);
}
inline double intersect_triangle_quad(const Vec2 tri[3], const Vec2 quad[4], Polygon2& out) {
  return clip_convex(tri, 3, quad, 4, out);
}
inline double intersect_quads(const Vec2 a[4], const Vec2 b[4], Polygon2& out) {
  return clip_convex(a, 4, b, 4, out);
}

// Split a triangle (n = 3) or quadrilateral (n = 4) into convex counter-clockwise pieces whose
// union is the cell: 1 piece if convex, 2 triangles for a simple non-convex quad.  Returns the
// number of pieces, 0 for a degenerate (zero-area or self-intersecting) cell.
int convex_pieces(const Vec2* p, int n, Polygon2 pieces[2]);

// Fan triangulation of a convex counter-clockwise polygon from its first vertex; triangles of
// zero area are skipped.  `tris` needs room for p.n - 2 entries; returns the number written.
struct Triangle2 {
  Vec2 v[3];
  double area;
};
int triangulate(const Polygon2& p, Triangle2* tris);

}  // namespace fracfsi::geom
