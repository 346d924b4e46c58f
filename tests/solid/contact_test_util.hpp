// Meshes for the contact tests: two stacked boxes (P1 triangles / tetrahedra) in one multibody
// mesh, with per-body names lower_*/upper_* and joint sides left/right/front/back.
#pragma once

#include <algorithm>
#include <string>

#include "mesh/box.hpp"
#include "mesh/mesh.hpp"

namespace fracfsi::test {

// Appends mesh b to a (same cell types, one block each): points, cells, facets, and sets renamed
// with `prefix` ("upper_" + "top").
inline void append_body(Mesh& a, const Mesh& b, const std::string& prefix, const std::string& region) {
  const Index np = a.num_points(), nc = a.num_cells(), nf = a.num_facets();
  Points P(np + b.num_points(), 3);
  if (np) P.topRows(np) = a.points;
  P.bottomRows(b.num_points()) = b.points;
  a.points = P;
  a.dim = b.dim;
  auto add_blocks = [&](std::vector<CellBlock>& dst, const std::vector<CellBlock>& src) {
    for (std::size_t k = 0; k < src.size(); ++k) {
      if (dst.size() <= k) dst.push_back(CellBlock{src[k].type, Connectivity(0, src[k].conn.cols())});
      Connectivity c(dst[k].conn.rows() + src[k].conn.rows(), src[k].conn.cols());
      if (dst[k].conn.rows()) c.topRows(dst[k].conn.rows()) = dst[k].conn;
      c.bottomRows(src[k].conn.rows()) = src[k].conn.array() + np;
      dst[k].conn = c;
    }
  };
  add_blocks(a.cells, b.cells);
  add_blocks(a.facets, b.facets);
  std::vector<Index> cells;
  for (Index c = 0; c < b.num_cells(); ++c) cells.push_back(nc + c);
  a.regions[region] = cells;
  for (const auto& [name, ids] : b.boundaries) {
    std::vector<Index> f;
    for (Index id : ids) f.push_back(id + nf);
    a.boundaries[prefix + name] = f;
    auto& joint = a.boundaries[name];
    joint.insert(joint.end(), f.begin(), f.end());
    std::sort(joint.begin(), joint.end());
  }
}

// Lower box [0,W]x[0,H1](x[0,D]) with n_lower cells per side, upper box [0,W]x[H1+gap, H1+gap+H2]
// with n_upper. Sides of each body lower_bottom, upper_top, ...; joint sides left, right, front,
// back, bottom (= lower_bottom), top (= upper_top). Requires one block per mesh (simplex boxes).
inline Mesh two_blocks(int dim, int n_lower, int n_upper, double gap = 0, double W = 1, double H1 = 0.5,
                       double H2 = 0.5, bool simplex = true) {
  BoxSpec lo, up;
  lo.dim = up.dim = dim;
  lo.simplex = up.simplex = simplex;
  lo.hi = {W, H1, W};
  lo.n = {n_lower, std::max(1, n_lower / 2), n_lower};
  up.lo = {0, H1 + gap, 0};
  up.hi = {W, H1 + gap + H2, W};
  up.n = {n_upper, std::max(1, n_upper / 2), n_upper};
  Mesh m;
  append_body(m, make_box(lo), "lower_", "lower");
  append_body(m, make_box(up), "upper_", "upper");
  m.boundaries.erase("domain");
  m.regions.erase("domain");
  // faces common to both bodies keep no joint name
  m.boundaries.erase("top");
  m.boundaries.erase("bottom");
  m.boundaries["bottom"] = m.boundaries["lower_bottom"];
  m.boundaries["top"] = m.boundaries["upper_top"];
  return m;
}

}  // namespace fracfsi::test
