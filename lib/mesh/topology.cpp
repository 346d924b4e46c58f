#include "mesh/topology.hpp"

#include <algorithm>

namespace fracfsi {

std::vector<FacetCells> facet_cells(const Mesh& m, const std::vector<Index>& facets) {
  // node -> cells (CSR) for the nodes of the listed facets only; cells in ascending global id
  const std::size_t np = std::size_t(m.num_points());
  std::vector<char> wanted(np, 0);
  for (Index f : facets) {
    const auto [b, r] = m.locate_facet(f);
    const Connectivity& c = m.facets[std::size_t(b)].conn;
    for (Index a = 0; a < c.cols(); ++a) wanted[std::size_t(c(r, a))] = 1;
  }
  std::vector<Index> start(np + 1, 0);
  for (const CellBlock& b : m.cells)
    for (Index i = 0; i < b.conn.size(); ++i)
      if (wanted[std::size_t(b.conn.data()[i])]) ++start[std::size_t(b.conn.data()[i]) + 1];
  for (std::size_t i = 0; i < np; ++i) start[i + 1] += start[i];
  std::vector<Index> adj(std::size_t(start.back()));
  std::vector<Index> fill(start.begin(), start.end() - 1);
  Index id = 0;
  for (const CellBlock& b : m.cells)
    for (Index r = 0; r < b.size(); ++r, ++id)
      for (Index a = 0; a < b.conn.cols(); ++a) {
        const std::size_t n = std::size_t(b.conn(r, a));
        if (wanted[n]) adj[std::size_t(fill[n]++)] = id;
      }

  std::vector<FacetCells> out(facets.size());
  for (std::size_t i = 0; i < facets.size(); ++i) {
    const auto [fb, fr] = m.locate_facet(facets[i]);
    const Connectivity& f = m.facets[std::size_t(fb)].conn;
    const std::size_t n0 = std::size_t(f(fr, 0));
    FacetCells& fc = out[i];
    for (Index j = start[n0]; j < start[n0 + 1] && fc.count < 2; ++j) {
      const Index cell = adj[std::size_t(j)];
      if (fc.count == 1 && fc.cell[0] == cell) continue;  // a cell listing node n0 twice
      const auto [cb, cr] = m.locate_cell(cell);
      const Connectivity& c = m.cells[std::size_t(cb)].conn;
      const Index* row = c.row(cr).data();
      bool all = true;
      for (Index a = 1; a < f.cols() && all; ++a) all = std::find(row, row + c.cols(), f(fr, a)) != row + c.cols();
      if (all) fc.cell[fc.count++] = cell;
    }
  }
  return out;
}

std::vector<FacetCells> facet_cells(const Mesh& m) {
  std::vector<Index> all(std::size_t(m.num_facets()));
  for (Index f = 0; f < m.num_facets(); ++f) all[std::size_t(f)] = f;
  return facet_cells(m, all);
}

std::vector<Index> facet_nodes(const Mesh& m, const std::vector<Index>& facets) {
  std::vector<Index> nodes;
  for (Index f : facets) {
    const auto [b, r] = m.locate_facet(f);
    const Connectivity& c = m.facets[std::size_t(b)].conn;
    for (Index a = 0; a < c.cols(); ++a) nodes.push_back(c(r, a));
  }
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  return nodes;
}

}  // namespace fracfsi
