// Face adjacency of a Q1 mesh (quadrilaterals / hexahedra), hanging sub-faces included: every pair
// of cells that share a face of positive measure, with the shared (sub)face. For the ghost penalty
// of the cut cells (transfer/cut_cells.hpp) and any face-based term.
//
// Conforming pairs are matched by their sorted node ids. The faces left over (boundary faces and
// the faces of hanging pairs) are matched geometrically: a face s lies on a larger (or, for equal
// faces with distinct nodes, a higher-numbered) face b of another cell if both are coplanar up to
// round-off, have opposite outward normals and every corner of s lies on b. This covers the
// 2:1 balanced refined meshes of mesh/refine (a coarse face carries 2 / 4 fine faces) and any mesh
// whose non-conforming faces are nested; partially overlapping faces are not paired.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "mesh/mesh.hpp"

namespace fracfsi {

struct FaceNeighbor {
  Index cell[2] = {-1, -1};  // global cell ids, cell[0] < cell[1]
  int face[2] = {-1, -1};    // local face numbers (q1_face_nodes) in each cell
  bool hanging = false;      // the two faces differ: the shared face is the smaller one
  int smaller = 0;           // which side's face is the shared face (0 or 1; 0 when conforming)
  Eigen::Vector3d normal;    // unit, from cell[0] into cell[1]
  int num_corners = 0;       // 2 (2D) or 4 (3D)
  std::array<Eigen::Vector3d, 4> corners;  // the shared face's corners in cyclic order
  double measure = 0;        // its length / area
};

// Local faces of a quadrilateral (4 edges) / hexahedron (6 faces) in gmsh node order: the local
// node numbers of face f (2 or 4, cyclic) are q1_face_nodes(type, f)[0 .. q1_face_size(type)).
int q1_num_faces(CellType type);
int q1_face_size(CellType type);
const int* q1_face_nodes(CellType type, int face);

// All face pairs of `mesh`, sorted by (cell[0], cell[1], face[0]); with `flagged` (one entry per
// global cell) only the pairs with at least one flagged cell. InputError naming `source` for cells
// that are not quadrilaterals / hexahedra or a face shared by more than two cells.
std::vector<FaceNeighbor> face_neighbors(const Mesh& mesh, const std::string& source = "fluid mesh",
                                         const std::vector<char>& flagged = {});

}  // namespace fracfsi
