// The fracture surface of the Reynolds model (docs/reynolds.md): triangles in space (a flat grid or
// several planes meeting at junction lines, sharing the nodes there) with the aperture at each node
// and named boundaries (line facets).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "mesh/mesh.hpp"

namespace fracfsi {

struct FractureSurface {
  Mesh mesh;                 // one triangle block; dim 2 (flat, z = 0) or 3 (embedded); line facets
  Eigen::VectorXd aperture;  // per node, m (>= 0; contact where <= the contact aperture)
  std::vector<int> plane;    // per triangle: the fracture plane it belongs to (0 for a single surface)
  // Optional, n_triangles x 3: each triangle's own apertures at its corners, where planes of different
  // apertures share the nodes of a junction line (the aperture jumps there, the pressure does not).
  // Empty: the nodal aperture.
  Eigen::MatrixXd corner_aperture;
  double corner(Index t, int k) const {
    return corner_aperture.size() ? corner_aperture(t, k) : aperture[mesh.cells[0].conn(t, k)];
  }
};

// The triangles of a 2D or 3D surface mesh of triangles or quadrilaterals (each quadrilateral split
// along its diagonal n0-n2); points, facets and boundaries are kept. InputError naming `source` for
// other cell types.
Mesh triangulate_surface(const Mesh& m, const std::string& source);

// The nodes of the named boundary (sorted, unique); InputError naming `context` if unknown.
std::vector<Index> boundary_nodes(const Mesh& m, const std::string& name, const std::string& context = "");

// The length of the named boundary (sum of its line facets), m.
double boundary_length(const Mesh& m, const std::string& name);

}  // namespace fracfsi
