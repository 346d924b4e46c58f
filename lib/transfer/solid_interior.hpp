// Is a point inside the solid? The union of a simplex mesh's cells (triangles / tetrahedra), found
// through an AABB tree of the cells and barycentric coordinates >= -tol. For quantities that must
// see only the fluid of the cut cells (the flux planes of docs/fluid.md "Cut cells").
#pragma once

#include <Eigen/Core>
#include <vector>

#include "geom/search.hpp"
#include "mesh/mesh.hpp"

namespace fracfsi {

class SolidInterior {
 public:
  explicit SolidInterior(const Mesh& solid);
  // x in a cell: every barycentric coordinate >= -1e-12 (faces count as solid).
  bool contains(const Eigen::Vector3d& x) const;

 private:
  struct Cell {
    Eigen::Vector3d v0;
    Eigen::Matrix3d inv;  // (v_i - v_0) columns inverted (the dim x dim block)
    double tol = 0;
  };
  int dim_ = 0;
  std::vector<Cell> cells_;
  geom::AabbTree tree_;
};

}  // namespace fracfsi
