// Quadrature on simplices (triangles, tetrahedra) and on sets of simplices produced by the
// intersection kernels: physical points and weights of a requested polynomial order.
//
// Reference rules are given in barycentric coordinates with weights summing to 1 (multiply by
// the simplex measure).  Order <= 1: centroid; order 2: the symmetric 3-point triangle rule
// (Strang & Fix) and the 4-point tet rule (Keast 1986) -- half the points of the collapsed rules,
// which matters in the transfer hot loop; tet orders 4 and 5: the 14-point degree-5 rule of
// Walkington (2000) (the tet-hex pairs of the volume transfer); otherwise order >= 3: the collapsed Gauss-Jacobi (Duffy) rules of
// lib/fe/quadrature.hpp (Karniadakis & Sherwin 2005), all weights positive, exact for total
// degree <= order.
#pragma once

#include <cstddef>
#include <vector>

#include "geom/polygon.hpp"
#include "geom/polyhedron.hpp"

namespace fracfsi::geom {

struct SimplexRule {
  int dim = 0;                // 1 (segment), 2 (triangle) or 3 (tet)
  int order = 0;              // exact for polynomials of total degree <= order
  std::vector<double> bary;   // n x (dim + 1) barycentric coordinates, row-major
  std::vector<double> w;      // n weights, sum 1
  int size() const { return int(w.size()); }
};

// Gauss-Legendre rule on [0, 1] exact for degree <= order: points in bary as (1 - t, t), dim = 1.
const SimplexRule& line_rule(int order);
// Reference rules (built once, thread-safe) for 0 <= order <= fracfsi::kMaxQuadratureOrder
// (fe/quadrature.hpp); a larger order throws std::invalid_argument, a negative one means 0.
const SimplexRule& triangle_rule(int order);
const SimplexRule& tet_rule(int order);

// A triangle in 3D (surface intersections), area >= 0.
struct Triangle3 {
  Vec3 v[3];
  double area;
};

// Physical quadrature point.
struct QuadPoint {
  Vec3 x;
  double w;
};

// Append the points of the order-`order` rule on every simplex to `out` (out is not cleared; reuse
// one vector across calls to stay allocation-free).  2D points have z = 0.  Tet weights carry the
// sign of Tet::w.
void append_quadrature(const Tet* tets, std::size_t n, int order, std::vector<QuadPoint>& out);
void append_quadrature(const Triangle2* tris, std::size_t n, int order, std::vector<QuadPoint>& out);
void append_quadrature(const Triangle3* tris, std::size_t n, int order, std::vector<QuadPoint>& out);

}  // namespace fracfsi::geom
