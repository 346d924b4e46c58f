#include "fluid/cut_dofs.hpp"

#include "mesh/components.hpp"

namespace fracfsi {

CutDofs cut_dofs(const Mesh& mesh, const std::vector<CutState>& state, const std::vector<Index>& seeds) {
  const Index n = mesh.num_points();
  CutDofs r;
  r.active.assign(size_t(n), 0);
  r.isolated.assign(size_t(n), 0);
  std::vector<Index> cells;
  Index off = 0;
  for (const CellBlock& b : mesh.cells) {
    for (Index row = 0; row < b.size(); ++row)
      if (state[size_t(off + row)] != CutState::Solid) {
        cells.push_back(off + row);
        for (Index a = 0; a < b.conn.cols(); ++a) r.active[size_t(b.conn(row, a))] = 1;
      }
    off += b.size();
  }
  for (bool changed = true; changed;) {  // masters of active hanging nodes (chains: repeat)
    changed = false;
    for (const NodeConstraint& nc : mesh.constraints)
      if (r.active[size_t(nc.node)])
        for (Index m : nc.masters)
          if (!r.active[size_t(m)]) r.active[size_t(m)] = 1, changed = true;
  }
  const Graph g = node_graph(mesh, cells);
  const std::vector<char> reached = reached_from(g, seeds, r.active);
  std::vector<char> iso(size_t(n), 0);
  for (Index p = 0; p < n; ++p) {
    r.num_active += r.active[size_t(p)];
    // masters made active above may lie outside the graph of the active cells: reached through their node
    if (r.active[size_t(p)] && !reached[size_t(p)]) iso[size_t(p)] = 1;
  }
  // A master outside every active cell counts as reached when its hanging node is.
  for (const NodeConstraint& nc : mesh.constraints)
    if (r.active[size_t(nc.node)] && reached[size_t(nc.node)])
      for (Index m : nc.masters) iso[size_t(m)] = 0;
  r.isolated = iso;
  for (char c : iso) r.num_isolated += c;
  if (r.num_isolated) r.isolated_regions = connected_components(g, iso).count;
  // Nodes with unknowns: active and not isolated; a hanging node as soon as one master has some
  // (chains of hanging nodes: repeat), its value interpolated from those.
  std::vector<char> hanging(size_t(n), 0), has(size_t(n), 0);
  for (const NodeConstraint& nc : mesh.constraints) hanging[size_t(nc.node)] = 1;
  for (Index p = 0; p < n; ++p) has[size_t(p)] = !hanging[size_t(p)] && r.active[size_t(p)] && !iso[size_t(p)];
  for (bool changed = true; changed;) {
    changed = false;
    for (const NodeConstraint& nc : mesh.constraints)
      if (r.active[size_t(nc.node)] && !has[size_t(nc.node)])
        for (Index m : nc.masters)
          if (has[size_t(m)]) {
            has[size_t(nc.node)] = 1, changed = true;
            break;
          }
  }
  r.index.assign(size_t(n), -1);
  for (Index p = 0; p < n; ++p)
    if (has[size_t(p)]) r.index[size_t(p)] = r.num_unknown_nodes++;
  return r;
}

}  // namespace fracfsi
