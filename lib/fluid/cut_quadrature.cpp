#include "fluid/cut_quadrature.hpp"

#include <cmath>

#include "base/error.hpp"
#include "fe/geometry.hpp"

namespace fracfsi {

QuadratureRule cut_rule(const Mesh& mesh, const CellBlock& block, Index row, const CutPoint* pts, Index count) {
  const NodeCoords X = cell_coordinates(mesh, block, row);
  const double det = std::abs(jacobian_determinant(jacobian(block.type, X, reference_centroid(block.type))));
  if (!(det > 0)) throw InputError("cut cell " + std::to_string(row) + " is degenerate");
  QuadratureRule r;
  r.type = block.type;
  r.points.resize(count, 3);
  r.weights.resize(count);
  for (Index q = 0; q < count; ++q) {
    r.points.row(q) = pts[q].ref.transpose();
    r.weights[q] = pts[q].w / det;
  }
  return r;
}

Index block_offset(const Mesh& mesh, const CellBlock* b) {
  Index off = 0;
  for (const CellBlock& cb : mesh.cells) {
    if (&cb == b) return off;
    off += cb.size();
  }
  throw std::invalid_argument("block_offset: block not in the mesh");
}

Eigen::Vector3d fluid_velocity_integral(const Mesh& mesh, const CutCells& cut, const Eigen::MatrixXd& v, int order,
                                        const std::vector<char>& cells) {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  const int d = mesh.dim;
  Index off = 0;
  for (const CellBlock& b : mesh.cells) {
    ElementValues full(mesh, b, order);
    for (Index r = 0; r < b.size(); ++r) {
      const Index cell = off + r;
      const CutState st = cut.state[size_t(cell)];
      if (st == CutState::Solid || (!cells.empty() && !cells[size_t(cell)])) continue;
      auto add = [&](const ElementValues& ev) {
        for (int q = 0; q < ev.num_points(); ++q)
          for (int a = 0; a < ev.num_nodes(); ++a)
            for (int i = 0; i < d; ++i) s[i] += ev.JxW(q) * ev.N(q, a) * v(ev.node(a), i);
      };
      if (st == CutState::Fluid) {
        full.reinit(r);
        add(full);
      } else {
        const Index b0 = cut.volume_offset[size_t(cell)], b1 = cut.volume_offset[size_t(cell) + 1];
        ElementValues ev(mesh, b, cut_rule(mesh, b, r, cut.volume, b0, b1));
        ev.reinit(r);
        add(ev);
      }
    }
    off += b.size();
  }
  return s;
}

}  // namespace fracfsi
