// Facet <-> cell adjacency of a Mesh: which volume cells hold all the nodes of a facet.
// A facet on one cell is on the boundary of the mesh, on two an interface (fracture faces of a
// multibody mesh, region interfaces), on none a facet that bounds no cell (a mesh error for
// most users). Cells are listed by ascending global cell id, so "the first cell" is the same
// for every user (fluid, contact, mortar, the gmsh reader and mesher).
#pragma once

#include <vector>

#include "mesh/mesh.hpp"

namespace fracfsi {

// The cells of one facet: count = 0, 1 or 2 (two at most are recorded: more means a
// non-manifold mesh, reported as 2).
struct FacetCells {
  int count = 0;
  Index cell[2] = {-1, -1};  // global cell ids, ascending; -1 where count is smaller
  Index first() const { return cell[0]; }
};

// Adjacency of every facet, indexed by global facet id.
std::vector<FacetCells> facet_cells(const Mesh& m);
// Adjacency of the listed facets (global ids), in the same order. Touches only the listed facets'
// nodes, so a small boundary of a large mesh is cheap.
std::vector<FacetCells> facet_cells(const Mesh& m, const std::vector<Index>& facets);

// The nodes of the listed facets, sorted and unique.
std::vector<Index> facet_nodes(const Mesh& m, const std::vector<Index>& facets);

}  // namespace fracfsi
