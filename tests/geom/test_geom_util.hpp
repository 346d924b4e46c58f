// Helpers shared by tests/geom/test_geom_*.cpp: mesh transforms and brute-force overlap sums.
#pragma once

#include <cmath>
#include <random>
#include <vector>

#include "geom/cell_intersect.hpp"
#include "geom/search.hpp"
#include "geom/simplex_quadrature.hpp"
#include "mesh/box.hpp"

namespace geomtest {

using namespace fracfsi;
using namespace fracfsi::geom;

inline Mesh box(int dim, std::array<double, 3> lo, std::array<double, 3> hi, std::array<int, 3> n,
                bool simplex) {
  BoxSpec s;
  s.dim = dim;
  s.lo = lo;
  s.hi = hi;
  s.n = n;
  s.simplex = simplex;
  return make_box(s);
}

// x -> c + R (x - c) with R the rotation by `angle` about the unit axis (Rodrigues).
inline void rotate(Mesh& m, std::array<double, 3> c, std::array<double, 3> axis, double angle) {
  const double l = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
  const double k[3] = {axis[0] / l, axis[1] / l, axis[2] / l};
  const double co = std::cos(angle), si = std::sin(angle);
  double R[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R[i][j] = (i == j ? co : 0.0) + (1 - co) * k[i] * k[j];
  R[0][1] -= si * k[2];
  R[0][2] += si * k[1];
  R[1][0] += si * k[2];
  R[1][2] -= si * k[0];
  R[2][0] -= si * k[1];
  R[2][1] += si * k[0];
  for (Index p = 0; p < m.num_points(); ++p) {
    double x[3];
    for (int d = 0; d < 3; ++d) x[d] = m.points(p, d) - c[d];
    for (int i = 0; i < 3; ++i) m.points(p, i) = c[i] + R[i][0] * x[0] + R[i][1] * x[1] + R[i][2] * x[2];
  }
}

inline void shift(Mesh& m, std::array<double, 3> t) {
  for (Index p = 0; p < m.num_points(); ++p)
    for (int d = 0; d < 3; ++d) m.points(p, d) += t[d];
}

// Move every node not on the boundary of the box [lo, hi] by a uniform random vector of
// max-norm `amp` (deterministic seed).
inline void perturb_interior(Mesh& m, std::array<double, 3> lo, std::array<double, 3> hi, double amp,
                             unsigned seed = 12345) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> U(-amp, amp);
  for (Index p = 0; p < m.num_points(); ++p) {
    bool interior = true;
    for (int d = 0; d < m.dim; ++d)
      if (std::abs(m.points(p, d) - lo[d]) < 1e-12 || std::abs(m.points(p, d) - hi[d]) < 1e-12) interior = false;
    for (int d = 0; d < m.dim; ++d) {
      const double u = U(gen);
      if (interior) m.points(p, d) += u;
    }
  }
}

inline double overlap1d(double a0, double a1, double b0, double b1) {
  return std::max(0.0, std::min(a1, b1) - std::max(a0, b0));
}

// Compensated (Neumaier) sum: plain accumulation of ~1e5 equal terms has a systematic rounding
// bias of ~1e-12 relative, as large as the tolerance the tests check.
struct Sum {
  double s = 0, c = 0;
  void operator+=(double x) {
    const double t = s + x;
    c += std::abs(s) >= std::abs(x) ? (s - t) + x : (x - t) + s;
    s = t;
  }
  double value() const { return s + c; }
};

// Sum over all candidate pairs of the intersection measure; optional quadrature of order `q`
// returning the integral of f.
template <class F>
double mesh_overlap(const Mesh& a, const Mesh& b, int order, F&& f, double* integral,
                    HexMode mode = HexMode::Auto, Index* n_pairs = nullptr) {
  BucketGrid grid(cell_boxes(b));
  const std::vector<Aabb> abox = cell_boxes(a);
  Sum sum, integ;
  std::vector<QuadPoint> qp;
  Index pairs = 0;
  if (a.dim == 2) {
    std::vector<CellPieces2> pb(std::size_t(b.num_cells()));
    for (Index c = 0; c < b.num_cells(); ++c) cell_pieces(b, c, pb[std::size_t(c)]);
    std::vector<Triangle2> tris;
    CellPieces2 pa;
    for (Index c = 0; c < a.num_cells(); ++c) {
      cell_pieces(a, c, pa);
      grid.for_each(abox[std::size_t(c)], [&](Index j) {
        ++pairs;
        tris.clear();
        sum += intersect(pa, pb[std::size_t(j)], integral ? &tris : nullptr);
        if (integral) {
          qp.clear();
          append_quadrature(tris.data(), tris.size(), order, qp);
          for (const QuadPoint& p : qp) integ += p.w * f(p.x);
        }
      });
    }
  } else {
    std::vector<CellPieces3> pb(std::size_t(b.num_cells()));
    for (Index c = 0; c < b.num_cells(); ++c) cell_pieces(b, c, pb[std::size_t(c)], mode);
    std::vector<Tet> tets;
    CellPieces3 pa;
    for (Index c = 0; c < a.num_cells(); ++c) {
      cell_pieces(a, c, pa, mode);
      grid.for_each(abox[std::size_t(c)], [&](Index j) {
        ++pairs;
        tets.clear();
        sum += intersect(pa, pb[std::size_t(j)], integral ? &tets : nullptr);
        if (integral) {
          qp.clear();
          append_quadrature(tets.data(), tets.size(), order, qp);
          for (const QuadPoint& p : qp) integ += p.w * f(p.x);
        }
      });
    }
  }
  if (integral) *integral = integ.value();
  if (n_pairs) *n_pairs = pairs;
  return sum.value();
}

inline double mesh_overlap(const Mesh& a, const Mesh& b, HexMode mode = HexMode::Auto) {
  return mesh_overlap(a, b, 0, [](Vec3) { return 0.0; }, nullptr, mode);
}

}  // namespace geomtest
