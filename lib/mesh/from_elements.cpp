#include "mesh/from_elements.hpp"

#include <algorithm>
#include <iostream>
#include <map>
#include <sstream>

#include "base/error.hpp"
#include "mesh/orientation.hpp"

namespace fracfsi {

namespace {

// Dense renumbering of the used input nodes in ascending tag order; -1 for unused nodes.
std::vector<Index> renumber_nodes(const ElementList& list, Index& count) {
  const std::size_t n = list.node_tags.size();
  std::vector<char> used(n, 0);
  for (std::size_t i : list.nodes) used[i] = 1;
  std::vector<std::size_t> by_tag(n);
  for (std::size_t i = 0; i < n; ++i) by_tag[i] = i;
  std::sort(by_tag.begin(), by_tag.end(), [&](std::size_t a, std::size_t b) {
    return list.node_tags[a] != list.node_tags[b] ? list.node_tags[a] < list.node_tags[b] : a < b;
  });
  std::vector<Index> id(n, -1);
  count = 0;
  for (std::size_t i : by_tag)
    if (used[i]) id[i] = count++;
  return id;
}

// 2D: the nodes must lie in z = 0 (up to 1e-8 of the extent); z is then set to exactly 0.
void flatten_2d(Mesh& mesh, const std::string& name) {
  if (mesh.dim != 2 || mesh.num_points() == 0) return;
  const double xext = mesh.points.col(0).maxCoeff() - mesh.points.col(0).minCoeff();
  const double yext = mesh.points.col(1).maxCoeff() - mesh.points.col(1).minCoeff();
  const double zmax = mesh.points.col(2).cwiseAbs().maxCoeff();
  if (zmax > 1e-8 * std::max(xext, yext)) {
    std::ostringstream os;
    os << name << ": a 2D mesh must lie in the plane z = 0, but nodes have |z| up to " << zmax << " (x/y extent "
       << std::max(xext, yext) << "); surface meshes in 3D are not supported";
    throw InputError(os.str());
  }
  mesh.points.col(2).setZero();
}

// The elements of dimension bdim as blocks in CellType order, and their named sets (sorted).
// Returns whether any element is in a set.
// Cells of one type, before orient_cells_positive. Inverted cells that overlap a neighbour (a node
// moved across a face: a tangled mesh) are an InputError naming the file and the element; a group
// (a physical group of the file) whose cells are all inverted is a mirrored mesh, renumbered with a
// note on stderr; other meshes of mixed orientation without overlaps (other tools need not orient
// their cells) are renumbered silently, as before.
void check_inversions(const ElementList& list, const std::vector<const ElementList::Element*>& members,
                      const CellBlock& blk, const Points& points, const std::string& name) {
  std::map<int, std::pair<Index, Index>> count;  // group -> (inverted, all)
  Index inverted = 0;
  for (std::size_t r = 0; r < members.size(); ++r) {
    const bool inv = signed_measure(points, blk.type, blk.conn.row(Index(r)).data()) < 0;
    auto& c = count[members[r]->group];
    c.first += inv, c.second += 1, inverted += inv;
  }
  if (inverted == 0) return;
  auto group_name = [&](int g) {
    const auto& n = list.cell_sets[std::size_t(g)];
    return n.empty() ? std::string("(no physical group)") : "'" + n.front() + "'";
  };
  const Index bad = first_overlapping_cell(points, blk);
  if (bad >= 0) {
    const auto* e = members[std::size_t(bad)];
    throw InputError(name + ": element " + std::to_string(e - list.elements.data() + 1) + " (a " +
                     cell_type_name(blk.type) + " of group " + group_name(e->group) +
                     ") overlaps a neighbour: a tangled mesh (" + std::to_string(inverted) + " of " +
                     std::to_string(blk.size()) + " cells inverted; a misplaced node?)");
  }
  for (const auto& [g, c] : count)
    if (c.first > 0 && c.first == c.second)
      std::cerr << name << ": note: all " << c.second << " " << cell_type_name(blk.type) << " cells of group "
                << group_name(g) << " are inverted (a mirrored mesh): renumbered to positive orientation\n";
}

bool build_blocks(const ElementList& list, const std::vector<Index>& new_id, int bdim, const Points& points,
                  std::vector<CellBlock>& blocks, std::map<std::string, std::vector<Index>>& sets,
                  const std::string& name) {
  const std::vector<std::vector<std::string>>& names = bdim == list.dim ? list.cell_sets : list.facet_sets;
  bool any = false;
  Index offset = 0;
  for (CellType ct : {CellType::Line, CellType::Triangle, CellType::Quadrilateral, CellType::Tetrahedron,
                      CellType::Hexahedron}) {
    if (cell_dim(ct) != bdim) continue;
    std::vector<const ElementList::Element*> members;
    for (const auto& e : list.elements)
      if (e.type == ct) members.push_back(&e);
    if (members.empty()) continue;
    CellBlock blk;
    blk.type = ct;
    const int nn = nodes_per_cell(ct);
    blk.conn.resize(Index(members.size()), nn);
    for (std::size_t r = 0; r < members.size(); ++r) {
      for (int k = 0; k < nn; ++k) blk.conn(Index(r), k) = new_id[list.nodes[members[r]->first + std::size_t(k)]];
      for (const std::string& set : names[std::size_t(members[r]->group)]) {
        sets[set].push_back(offset + Index(r));
        any = true;
      }
    }
    if (bdim == list.dim) {
      check_inversions(list, members, blk, points, name);
      orient_cells_positive(points, blk);
    }
    offset += blk.size();
    blocks.push_back(std::move(blk));
  }
  for (auto& [set, ids] : sets) {
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  }
  return any;
}

}  // namespace

Mesh mesh_from_elements(const ElementList& list, const std::string& name) {
  Mesh mesh;
  mesh.dim = list.dim;
  Index npts = 0;
  const std::vector<Index> new_id = renumber_nodes(list, npts);
  mesh.points.resize(npts, 3);
  for (std::size_t i = 0; i < new_id.size(); ++i)
    if (new_id[i] >= 0)
      for (int k = 0; k < 3; ++k) mesh.points(new_id[i], k) = list.xyz[3 * i + std::size_t(k)];
  flatten_2d(mesh, name);

  const bool cells_grouped = build_blocks(list, new_id, list.dim, mesh.points, mesh.cells, mesh.regions, name);
  build_blocks(list, new_id, list.dim - 1, mesh.points, mesh.facets, mesh.boundaries, name);
  orient_facets_outward(mesh);
  if (!cells_grouped) {
    std::vector<Index> all(std::size_t(mesh.num_cells()));
    for (Index c = 0; c < mesh.num_cells(); ++c) all[std::size_t(c)] = c;
    mesh.regions["domain"] = std::move(all);
  }
  return mesh;
}

}  // namespace fracfsi
