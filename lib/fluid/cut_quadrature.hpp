// Quadrature of the fluid part of cut cells (transfer/cut_cells.hpp) for the fluid assembly
// (docs/fluid.md "Cut cells"): ElementValues on a cut cell's fluid-part or wall points, and the
// integral of a nodal velocity over the fluid domain (cut cells by their fluid part, Solid cells
// not at all) — the flow rate of a channel of length L is that integral over L.
#pragma once

#include <Eigen/Core>

#include "fe/element_values.hpp"
#include "mesh/mesh.hpp"
#include "transfer/cut_cells.hpp"

namespace fracfsi {

// The reference-cell rule of points pts[begin, end) (physical weights w, reference coordinates ref)
// of the affine cell `row` of `block`: reference weights w / |det J|.
QuadratureRule cut_rule(const Mesh& mesh, const CellBlock& block, Index row, const CutPoint* pts, Index count);
template <class P>
QuadratureRule cut_rule(const Mesh& mesh, const CellBlock& block, Index row, const std::vector<P>& pts, Index begin,
                        Index end) {
  std::vector<CutPoint> p(pts.begin() + begin, pts.begin() + end);
  return cut_rule(mesh, block, row, p.data(), end - begin);
}

// Global id of the first cell of block b (Mesh::cells order).
Index block_offset(const Mesh& mesh, const CellBlock* b);

// int_F v dx over the fluid domain (nodal v: n x d; Fluid cells by a Gauss rule of `order`, Cut
// cells by their fluid-part points, Solid cells skipped); z = 0 in 2D. `cells` (by global id, if not
// empty): only the cells with cells[id] != 0.
Eigen::Vector3d fluid_velocity_integral(const Mesh& mesh, const CutCells& cut, const Eigen::MatrixXd& v, int order = 3,
                                        const std::vector<char>& cells = {});

}  // namespace fracfsi
