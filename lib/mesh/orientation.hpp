// Orientation invariants of a Mesh (mesh.hpp): cells positively oriented (triangles and
// quadrilaterals counter-clockwise, tetrahedra and hexahedra with positive volume) and boundary
// facets outward, i.e. counter-clockwise seen from outside, so that the right-hand-rule normal
// of fe/geometry.hpp's facet_normal points out of the cell. The meshers (box.cpp, the gmsh
// reader and mesher) establish them once; validate_mesh checks the cells.
#pragma once

#include <vector>

#include "mesh/mesh.hpp"
#include "mesh/topology.hpp"

namespace fracfsi {

// Signed area (2D) or volume (3D) of cell nodes `c` of type t; for a hexahedron the sign of the
// Jacobian of the trilinear map at its centre (sign only). Lines and vertices: 1.
double signed_measure(const Points& p, CellType t, const Index* c);
// Renumbers every cell of b with a negative signed_measure (swap 1-2 for simplices, 1-3 for
// quadrilaterals, the two layers for hexahedra).
void orient_cells_positive(const Points& p, CellBlock& b);

// A tangled block: the first cell (row) that lies on the same side of a face it shares with another
// cell of the block as that cell (the two overlap: a node moved across a face), -1 if none. Purely
// geometric, independent of the node order; faces on more than two cells are skipped.
Index first_overlapping_cell(const Points& p, const CellBlock& b);

// +1 if the right-hand-rule normal of the facet's node order points away from the vertex
// centroid of `cell`, -1 if it points toward it (the sign that makes the normal outward).
double outward_sign(const Mesh& m, const CellBlock& facets, Index row, Index cell);

// Per listed facet (global ids): outward_sign against its first adjacent cell, +1 for a facet
// that bounds no cell.
std::vector<double> outward_signs(const Mesh& m, const std::vector<Index>& facets);

// +1 or -1 per global facet id: the factor that makes facet_normal() point out of the facet's
// first adjacent cell (meshes from other tools need not orient their facets). InputError for a
// facet that bounds no cell.
std::vector<double> facet_orientation(const Mesh& m);

// Renumbers the boundary facets (on exactly one cell) whose normal points into their cell;
// interface facets (two cells) and facets on none keep their order. Returns the adjacency
// (before renumbering, which does not change it).
std::vector<FacetCells> orient_facets_outward(Mesh& m);

}  // namespace fracfsi
