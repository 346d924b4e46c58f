// Helpers of tests/transfer/test_cut_cells*.cpp: small meshes, merged bodies, quadrature sums.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "geom/cell_intersect.hpp"
#include "mesh/box.hpp"
#include "transfer/cut_cells.hpp"

namespace cuttest {

using namespace fracfsi;

inline Mesh box(int dim, std::array<double, 3> lo, std::array<double, 3> hi, std::array<int, 3> n,
                bool simplex = false) {
  BoxSpec s;
  s.dim = dim, s.lo = lo, s.hi = hi, s.n = n, s.simplex = simplex;
  return make_box(s);
}

// One simplex mesh from explicit simplices (2D: triangles, 3D: tets); region `name` if given.
inline Mesh simplices(int dim, const std::vector<std::vector<Eigen::Vector3d>>& cells, const std::string& name = "") {
  Mesh m;
  m.dim = dim;
  const int nv = dim + 1;
  m.points.resize(Index(cells.size()) * nv, 3);
  CellBlock b;
  b.type = dim == 3 ? CellType::Tetrahedron : CellType::Triangle;
  b.conn.resize(Index(cells.size()), nv);
  for (std::size_t c = 0; c < cells.size(); ++c)
    for (int i = 0; i < nv; ++i) {
      const Index p = Index(c) * nv + i;
      m.points.row(p) = cells[c][std::size_t(i)].transpose();
      b.conn(Index(c), i) = p;
    }
  m.cells.push_back(b);
  if (!name.empty())
    for (Index c = 0; c < Index(cells.size()); ++c) m.regions[name].push_back(c);
  return m;
}

// Bodies side by side in one mesh (nodes not shared), body i as region names[i].
inline Mesh merge(const std::vector<Mesh>& bodies, const std::vector<std::string>& names) {
  Mesh m;
  m.dim = bodies[0].dim;
  Index np = 0, nc = 0;
  for (const Mesh& b : bodies) np += b.num_points(), nc += b.num_cells();
  m.points.resize(np, 3);
  CellBlock blk;
  blk.type = bodies[0].cells[0].type;
  blk.conn.resize(nc, nodes_per_cell(blk.type));
  Index p0 = 0, c0 = 0;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const Mesh& b = bodies[i];
    m.points.middleRows(p0, b.num_points()) = b.points;
    const CellBlock& cb = b.cells[0];
    for (Index r = 0; r < cb.size(); ++r) {
      blk.conn.row(c0 + r) = cb.conn.row(r).array() + p0;
      m.regions[names[i]].push_back(c0 + r);
    }
    p0 += b.num_points(), c0 += cb.size();
  }
  m.cells.push_back(blk);
  return m;
}

// Regular polygon with n sides (a triangle fan about its centre).
inline Mesh polygon_disc(Eigen::Vector3d c, double r, int n, double phase) {
  std::vector<std::vector<Eigen::Vector3d>> tris;
  for (int i = 0; i < n; ++i) {
    const double a = phase + 2 * M_PI * i / n, b = phase + 2 * M_PI * (i + 1) / n;
    tris.push_back({c, c + r * Eigen::Vector3d(std::cos(a), std::sin(a), 0), c + r * Eigen::Vector3d(std::cos(b), std::sin(b), 0)});
  }
  return simplices(2, tris, "disc");
}

// compute_cut_cells with both volume decompositions (both exact): same states, fractions and walls
// up to round-off; returns the default (FacetSplit) result.
inline CutCells cut(const Mesh& fluid, const Mesh& solid, CutOptions o = {}) {
  o.volume_method = CutVolumeMethod::Subtract;
  const CutCells a = compute_cut_cells(fluid, solid, o);
  o.volume_method = CutVolumeMethod::FacetSplit;
  CutCells b = compute_cut_cells(fluid, solid, o);
  EXPECT_TRUE(a.state == b.state);
  for (std::size_t c = 0; c < a.state.size(); ++c) EXPECT_NEAR(a.fluid_fraction[c], b.fluid_fraction[c], 3e-14);
  EXPECT_EQ(a.wall.size(), b.wall.size());
  EXPECT_EQ(a.ghost_faces.size(), b.ghost_faces.size());
  EXPECT_NEAR(a.fluid_volume, b.fluid_volume, 1e-13);
  return b;
}

// The exact-intersection kernel (geom/cell_intersect): sum over the cells of `solid` of
// |cell `c` of fluid ∩ S|; the fluid cell's measure in *measure.
inline double kernel_overlap(const Mesh& fluid, Index c, const Mesh& solid, double* measure) {
  double a = 0;
  if (fluid.dim == 3) {
    geom::CellPieces3 K, S;
    geom::cell_pieces(fluid, c, K);
    for (Index s = 0; s < solid.num_cells(); ++s) {
      geom::cell_pieces(solid, s, S);
      a += geom::intersect(K, S, nullptr);
    }
    *measure = K.volume;
  } else {
    geom::CellPieces2 K, S;
    geom::cell_pieces(fluid, c, K);
    for (Index s = 0; s < solid.num_cells(); ++s) {
      geom::cell_pieces(solid, s, S);
      a += geom::intersect(K, S, nullptr);
    }
    *measure = K.area;
  }
  return a;
}

inline double volume_sum(const CutCells& cc, Index c) {
  double s = 0;
  for (Index q = cc.volume_offset[std::size_t(c)]; q < cc.volume_offset[std::size_t(c) + 1]; ++q) s += cc.volume[std::size_t(q)].w;
  return s;
}
inline double wall_sum(const CutCells& cc, Index c) {
  double s = 0;
  for (Index q = cc.wall_offset[std::size_t(c)]; q < cc.wall_offset[std::size_t(c) + 1]; ++q) s += cc.wall[std::size_t(q)].w;
  return s;
}

}  // namespace cuttest
