// Surface support for mortar contact: intersection of planar convex polygons (triangles, quads)
// lying on a common plane in 3D, and overlap of segments on a common line in 2D.
//
// The 3D polygons are mapped to a local orthonormal frame of the plane (origin, e1, e2, normal;
// normal by Newell's method, robust for slightly non-planar quads), clipped in 2D with
// clip_convex (Sutherland-Hodgman 1974), and mapped back.  Points of the second polygon are
// projected orthogonally onto the plane of the frame, so callers may pass polygons that are
// coplanar only up to round-off (or that they have already projected).  Non-convex projected quads
// are split with convex_pieces().
#pragma once

#include <vector>

#include "geom/polygon.hpp"
#include "geom/simplex_quadrature.hpp"

namespace fracfsi::geom {

struct PlaneFrame {
  Vec3 o, e1, e2, n;  // origin, in-plane orthonormal axes, unit normal (e1 x e2 = n)
  Vec2 to_local(Vec3 x) const { return {dot(x - o, e1), dot(x - o, e2)}; }
  Vec3 to_global(Vec2 u) const { return o + u.x * e1 + u.y * e2; }
};

// Frame of the plane of polygon p (n >= 3): Newell normal (orientation follows the vertex order),
// origin at the vertex average, e1 along the longest edge.  A degenerate polygon gives n = 0.
PlaneFrame plane_frame(const Vec3* p, int n);
// Frame with a given origin and normal (normal need not be unit).
PlaneFrame plane_frame(Vec3 origin, Vec3 normal);

struct Polygon3 {
  int n = 0;
  Vec3 v[kMaxPolygonVertices];
};

// Intersection of two convex polygons (3 or 4 vertices each) in the plane of `frame`.  Returns
// the area (>= 0).  `out` (if not null) receives the intersection polygon, counter-clockwise
// about frame.n, when it is a single convex polygon (always, unless a projected quad was
// non-convex); `tris` (if not null) receives its fan triangles.
double intersect_coplanar(const Vec3* a, int na, const Vec3* b, int nb, const PlaneFrame& frame,
                          Polygon3* out, std::vector<Triangle3>* tris);
// Same in the frame of polygon a.
double intersect_coplanar(const Vec3* a, int na, const Vec3* b, int nb, Polygon3* out,
                          std::vector<Triangle3>* tris);

// Overlap of segment b with segment a on a's line (b's end points are projected onto it).
// Returns the overlap length (>= 0; 0 if they only touch or a is degenerate) and writes the
// overlap segment, oriented like a, to *out.
struct Segment2 {
  Vec2 a, b;
  double length() const { return norm(b - a); }
};
double segment_overlap(Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1, Segment2* out);

// Gauss-Legendre points of order `order` on a segment (z = 0), appended to out.
void append_quadrature(const Segment2& s, int order, std::vector<QuadPoint>& out);

}  // namespace fracfsi::geom
