#include "fluid/schur_preconditioner.hpp"

#include <optional>

#include "fe/assembly.hpp"
#include "fe/geometry.hpp"
#include "fluid/cut_quadrature.hpp"
#include "fluid/stabilization.hpp"

namespace fracfsi {

SparseMatrix schur_pressure_mass(const Mesh& mesh, double density, double viscosity, double dt, const CutCells* cut) {
  const int d = mesh.dim;
  const auto sets = cell_sets(mesh);
  SparseMatrix A = sparsity_pattern(mesh.num_points(), 1, sets);
  Eigen::MatrixXd Ke;
  std::vector<Index> dofs;
  for (const ElementSet& set : sets) {
    ElementValues full(mesh, *set.block, 2);
    const Index offset = block_offset(mesh, set.block);
    for (Index r : set.rows) {
      std::optional<ElementValues> part;  // cut: the fluid part of a Cut cell, nothing of a Solid one
      if (cut) {
        const size_t cell = size_t(offset + r);
        if (cut->state[cell] == CutState::Solid) continue;
        if (cut->state[cell] == CutState::Cut)
          part.emplace(mesh, *set.block,
                       cut_rule(mesh, *set.block, r, cut->volume, cut->volume_offset[cell], cut->volume_offset[cell + 1]));
      }
      ElementValues& ev = part ? *part : full;
      ev.reinit(r);
      Ke.setZero(ev.num_nodes(), ev.num_nodes());
      for (int q = 0; q < ev.num_points(); ++q) {
        const Eigen::Matrix3d G = element_metric(jacobian_inverse(ev.jacobian(q)), d);
        const Tau tau = stabilization_tau(G, Eigen::Vector3d::Zero(), viscosity / density, dt, d);
        const double w = ev.JxW(q) / (viscosity + density * tau.continuity);
        const auto N = ev.shape_values().row(q);
        Ke.noalias() += w * N.transpose() * N;
      }
      element_dofs(*set.block, r, 1, dofs);
      add_element_matrix(A, dofs, Ke);
    }
  }
  return A;
}

}  // namespace fracfsi
