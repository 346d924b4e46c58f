// Cut cells (issue 18, docs/fluid.md "cut cells"): the fluid part of every cell of a Q1 fluid mesh
// (quadrilaterals / hexahedra, hanging nodes allowed) with an immersed solid mesh (triangles /
// tetrahedra, any number of bodies) subtracted, from exact cell-solid intersections
// (geom/cell_intersect, geom/polyhedron), as quadrature data for the fluid assembly:
//
//   fluid part  F_K = K \ (union of all solid cells)        (bodies that touch or overlap slightly are
//                                                            not subtracted twice)
//   wall        Gamma_K = boundary of the union, clipped to K (solid boundary facets minus the parts
//                                                            inside another solid cell)
//   ghost faces the faces (full or hanging sub-faces) shared by two active cells of which at least
//               one is cut: where the face-based ghost penalty (Burman 2010) acts
//
// This header is the contract between the geometry (transfer/cut_cells.cpp) and the fluid
// formulation (fluid/, Nitsche + ghost penalty). All points are given in physical coordinates and in
// the reference coordinates [0,1]^d of the fluid cell (fe/lagrange.hpp's reference cell), so the
// fluid side evaluates its Q1 shape functions directly. The fluid cells must be affine
// (parallelograms / parallelepipeds: every refined box mesh); compute_cut_cells throws InputError
// naming the mesh otherwise.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "mesh/mesh.hpp"

namespace fracfsi {

enum class CutState : std::uint8_t {
  Fluid = 0,  // no solid in the cell (up to round-off): the standard Gauss rule applies
  Cut = 1,    // partly solid: use the cut quadrature below (also a cell of fraction 1 whose face carries
              // wall: the solid fills the neighbour and the wall is this cell's, see cut_cells.cpp)
  Solid = 2,  // entirely inside the union of the solid cells: inactive, no unknowns from it
};

struct CutPoint {
  Eigen::Vector3d x;    // physical (z = 0 in 2D)
  Eigen::Vector3d ref;  // reference coordinates in the fluid cell, [0,1]^d (z = 0 in 2D)
  double w = 0;         // quadrature weight in physical measure (volume / area / length), > 0
};

struct WallPoint : CutPoint {
  Eigen::Vector3d normal;  // unit, pointing out of the solid into the fluid
  Index solid_cell = -1;   // global cell id of the solid cell whose boundary facet carries the point
  Eigen::Vector4d bary;    // barycentric coordinates of x in that solid cell (3 used in 2D): solid
                           // velocity at x = sum_i bary_i u_s(node_i of solid_cell, gmsh order)
  int region = -1;         // index into CutCells::region_names (the solid region of solid_cell), -1: none
};

struct GhostFace {
  Index cell[2] = {-1, -1};  // global fluid cell ids, cell[0] < cell[1]; both active, one at least cut
  Eigen::Vector3d normal;    // unit, from cell[0] into cell[1]
  double h = 0;              // the face's size (its longest edge)
  // Quadrature on the face (the smaller face for a hanging pair): physical points, reference
  // coordinates in each of the two cells, weights (area / length).
  std::vector<Eigen::Vector3d> x, ref0, ref1;
  std::vector<double> w;
};

// How the fluid part of a cell is decomposed (both exact; added after the first version of this
// contract). FacetSplit: the cell is split by the planes of the solid's boundary facets that cross
// it and every convex piece is classified inside / outside the union by an interior point: few
// pieces (the boundary's planes only). Subtract: every solid cell is subtracted from every piece
// (geom/convex_difference): the pieces multiply with the number of solid cells in the cell.
enum class CutVolumeMethod : std::uint8_t { FacetSplit = 0, Subtract = 1 };

struct CutOptions {
  int volume_order = 3;  // simplex rule degree on the fluid sub-simplices (geom/simplex_quadrature)
  int wall_order = 3;    // rule degree on the wall polygons' triangles / segments
  // A cell whose fluid volume fraction is below this counts as Solid (only to drop exact-zero
  // round-off slivers; the ghost penalty handles small cuts): relative to the cell volume.
  double solid_fraction_tol = 1e-12;
  bool ghost_faces = true;
  CutVolumeMethod volume_method = CutVolumeMethod::FacetSplit;  // added (see above)
};

struct CutCells {
  int dim = 0;
  std::vector<CutState> state;          // per global fluid cell
  std::vector<double> fluid_fraction;   // per global fluid cell: |F_K| / |K| in [0, 1]
  std::vector<std::string> region_names;  // solid regions (WallPoint::region indexes them)

  // CSR over global fluid cells (size num_cells + 1): cell c's fluid-part quadrature is
  // volume[volume_offset[c] .. volume_offset[c+1]) (empty for Fluid and Solid cells), its wall
  // quadrature wall[wall_offset[c] .. wall_offset[c+1]).
  std::vector<Index> volume_offset, wall_offset;
  std::vector<CutPoint> volume;
  std::vector<WallPoint> wall;

  std::vector<GhostFace> ghost_faces;

  // Summary for the model decisions and the output: counts by state, the smallest fluid fraction
  // of a cut cell, the total fluid volume and wall measure, the time taken.
  Index count(CutState s) const;
  double min_cut_fraction() const;
  double fluid_volume = 0, wall_measure = 0, seconds = 0;
};

// Cut data of `fluid` (Q1, affine cells) against all cells of `solid` (same dimension; triangles /
// tetrahedra). InputError naming the mesh for unsupported cell types or non-affine fluid cells.
CutCells compute_cut_cells(const Mesh& fluid, const Mesh& solid, const CutOptions& opt = {});

}  // namespace fracfsi
