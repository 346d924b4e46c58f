// Exact intersection of mesh cells (triangle, quadrilateral, tetrahedron, hexahedron) as a union
// of convex pieces, for the variational-transfer (L2 projection / mortar) operators.
//
// Every cell is first decomposed into convex pieces; the intersection of two cells is the union
// of the pairwise intersections of their pieces (pieces of one cell do not overlap, so measures
// add).  A piece carries its vertices (used when it is the clipped subject) and its inward face
// planes (used when it is the clipper).
//
//   triangle            1 piece.
//   quadrilateral       1 piece if convex, else 2 triangles cut at the reflex vertex (2D quads are
//                       planar, so the bilinear cell *is* this polygon: exact).
//   tetrahedron         1 piece (4 planes).
//   hexahedron          HexMode::Auto: if all 6 faces are planar (every node within the
//                       planarity tolerance below of its face plane) and the cell is convex, 1 piece
//                       with 6 planes -- then the trilinear cell is exactly this polyhedron.
//                       Otherwise (and always with HexMode::Split24) 24 tets
//                       (cell centroid, edge, face centroid): each face is fanned into 4 triangles
//                       around the mean of its 4 nodes.
//
// What is exact for a non-planar ("warped") hexahedron (derivation in docs/transfer-geometry.md):
//  * For every bilinear face patch x(u,v) with nodes p0..p3, the flux  int x.n dA  equals that of
//    the 4-triangle fan around m = (p0+p1+p2+p3)/4 (both are p0.(a x b) + (p0.(a x c) +
//    p0.(c x b))/2 - [a,b,c]/4 with a = p1-p0, b = p3-p0, c = p2-p1-p3+p0).  Hence the 24 signed
//    tet volumes sum to the volume enclosed by the 6 bilinear faces, i.e. exactly to the
//    trilinear cell volume  int_cube det J.  A 5- or 6-tet split is off by +-[a,b,c]/12 per face.
//  * Face centroids depend only on the 4 face nodes, so neighbouring cells produce the same
//    triangles on a shared face: the pieces of all cells tile the piecewise-linear domain
//    (boundary faces fanned the same way) without gaps or overlaps; for a mesh whose boundary
//    faces are planar (e.g. a box with perturbed interior nodes) that is exactly the domain.
//  * Pointwise, the PL region differs from the trilinear cell by O(twist) slivers of zero net
//    volume per face; quadrature over the pieces is therefore exact for the trilinear cell's
//    volume (constants) but not for higher moments of warped cells.
//  * A sub-tet of negative orientation (cell not star-shaped w.r.t. its centroid: a badly
//    distorted hex) is kept with sign -1 so the volume identity still holds; its quadrature
//    weights are then negative.  Sub-tets of zero volume are dropped.
// Cells given with mirrored node order (negative volume) are re-oriented, i.e. measures are
// always of the point set.
//
// All buffers are fixed-capacity except the output vectors, which are only appended to (reuse
// them across calls: no allocation in steady state).
#pragma once

#include <cstdint>
#include <vector>

#include "geom/polygon.hpp"
#include "geom/polyhedron.hpp"
#include "mesh/mesh.hpp"

namespace fracfsi::geom {

// Planarity / convexity tolerance of HexMode::Auto: kPlanarTol * diameter + 16 kRoundTol * |x|max
// (a rotated affine hex deviates from planarity only by the round-off of its coordinates).
constexpr double kPlanarTol = 1e-14;
// A piece-piece result whose volume (area) is below kRoundTol * L * h^2 (kRoundTol * L * h in 2D),
// L = coordinate magnitude, h = smaller piece size, is a round-off sliver of cells that merely
// touch and is dropped as a whole; otherwise all output simplices of positive measure are kept.

enum class HexMode { Auto, Split24 };

// ---- 2D ------------------------------------------------------------------------------------------

struct ConvexPiece2 {
  Polygon2 poly;  // counter-clockwise, 3 or 4 vertices (only v[0..n) used)
  Aabb box;
  double area = 0;
};

struct CellPieces2 {
  int n = 0;
  ConvexPiece2 p[2];
  Aabb box;
  double area = 0;  // sum of the piece areas
};

// Triangle (n = 3) or quadrilateral (n = 4), either orientation.
void make_pieces_2d(const Vec2* nodes, int n, CellPieces2& out);

// Intersection of two 2D cells: appends the fan triangles of every piece-piece polygon to `tris`
// (if not null) and returns the total area (>= 0).
double intersect(const CellPieces2& a, const CellPieces2& b, std::vector<Triangle2>* tris);

// ---- 3D ------------------------------------------------------------------------------------------

struct ConvexPiece3 {
  int nv = 0;      // 4 (tet) or 8 (hexahedron, gmsh order)
  int np = 0;      // 4 or 6 inward planes
  Vec3 v[8];
  Plane pl[6];
  Aabb box;
  double volume = 0;  // > 0
  double sign = 1;    // -1 for an inverted sub-tet of a distorted hexahedron
  std::uint8_t vid[8] = {};  // split hexahedra: indices of v[] into CellPieces3::pts
};

// Up to 24 pieces (~11 KB): keep one per thread / loop level and rebuild it per cell.
struct CellPieces3 {
  static constexpr int kMaxPoints = 15;
  int n = 0;
  ConvexPiece3 p[24];
  Aabb box;
  double volume = 0;  // signed sum of the piece volumes (= trilinear volume for hexahedra)
  bool split = false; // hexahedron decomposed into 24 tets
  int npts = 0;       // split: the 15 points shared by the sub-tets (centroid, nodes, face centroids)
  Vec3 pts[kMaxPoints];
};

void make_pieces_tet(const Vec3 v[4], CellPieces3& out);
void make_pieces_hex(const Vec3 v[8], CellPieces3& out, HexMode mode = HexMode::Auto);

// Intersection of two 3D cells: appends the tets (weights = signed volumes) to `tets` (if not
// null) and returns their total weight.  The smaller piece is clipped by the planes of the other
// (for a warped hex against a tet: its sub-tets by the tet, with the distances of the 15 shared
// points computed once); vertices are pre-classified against all planes so disjoint pairs and
// contained pieces cost no clipping at all.
double intersect(const CellPieces3& a, const CellPieces3& b, std::vector<Tet>* tets);
// The same with b a single convex piece (a tet or a planar convex hexahedron: CellPieces3 with
// n == 1 and !split, its p[0]), e.g. one kept per source cell instead of the whole CellPieces3.
double intersect(const CellPieces3& a, const ConvexPiece3& b, std::vector<Tet>* tets);

// Trilinear hexahedron volume  int_cube det J  by 2x2x2 Gauss (exact: det J has degree 2 per
// variable); for tests and diagnostics.
double trilinear_hex_volume(const Vec3 v[8]);

// ---- mesh helpers --------------------------------------------------------------------------------

// Convex pieces of global cell `cell` of `mesh` (dim 2: triangle/quad, dim 3: tet/hex).
void cell_pieces(const Mesh& mesh, Index cell, CellPieces2& out);
void cell_pieces(const Mesh& mesh, Index cell, CellPieces3& out, HexMode mode = HexMode::Auto);

// Bounding boxes of all cells (global cell order), of the listed global cells, of one cell.
std::vector<Aabb> cell_boxes(const Mesh& mesh);
std::vector<Aabb> cell_boxes(const Mesh& mesh, const std::vector<Index>& cells);
Aabb cell_box(const Mesh& mesh, const CellBlock& block, Index row);

}  // namespace fracfsi::geom
