#include "reynolds/fracture_surface.hpp"

#include <algorithm>

#include "base/error.hpp"
#include "mesh/lookup.hpp"

namespace fracfsi {

Mesh triangulate_surface(const Mesh& m, const std::string& source) {
  Index n = 0;
  for (const CellBlock& b : m.cells) {
    if (b.type == CellType::Triangle) n += b.size();
    else if (b.type == CellType::Quadrilateral) n += 2 * b.size();
    else
      throw InputError(source + ": a fracture surface needs triangles or quadrilaterals, found " +
                       cell_type_name(b.type));
  }
  if (n == 0) throw InputError(source + ": the surface mesh has no cells");
  CellBlock tri;
  tri.type = CellType::Triangle;
  tri.conn.resize(n, 3);
  Index r = 0;
  for (const CellBlock& b : m.cells)
    for (Index c = 0; c < b.size(); ++c) {
      if (b.type == CellType::Triangle) {
        tri.conn.row(r++) = b.conn.row(c);
      } else {
        tri.conn.row(r++) << b.conn(c, 0), b.conn(c, 1), b.conn(c, 2);
        tri.conn.row(r++) << b.conn(c, 0), b.conn(c, 2), b.conn(c, 3);
      }
    }
  Mesh out;
  out.dim = m.dim;
  out.points = m.points;
  out.cells = {tri};
  out.facets = m.facets;
  out.boundaries = m.boundaries;
  out.regions["fracture"].resize(size_t(n));
  for (Index c = 0; c < n; ++c) out.regions["fracture"][size_t(c)] = c;
  return out;
}

std::vector<Index> boundary_nodes(const Mesh& m, const std::string& name, const std::string& context) {
  std::vector<Index> nodes;
  for (Index f : boundary_facets(m, name, context)) {
    const auto [blk, r] = m.locate_facet(f);
    const CellBlock& b = m.facets[size_t(blk)];
    for (Index k = 0; k < b.conn.cols(); ++k) nodes.push_back(b.conn(r, k));
  }
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  return nodes;
}

double boundary_length(const Mesh& m, const std::string& name) {
  double len = 0;
  for (Index f : boundary_facets(m, name)) {
    const auto [blk, r] = m.locate_facet(f);
    const CellBlock& b = m.facets[size_t(blk)];
    len += (m.points.row(b.conn(r, 1)) - m.points.row(b.conn(r, 0))).norm();
  }
  return len;
}

}  // namespace fracfsi
