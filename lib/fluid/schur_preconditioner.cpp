#include "fluid/schur_preconditioner.hpp"

#include "fe/assembly.hpp"
#include "fe/geometry.hpp"
#include "fluid/stabilization.hpp"

namespace fracfsi {

SparseMatrix schur_pressure_mass(const Mesh& mesh, double density, double viscosity, double dt) {
  const int d = mesh.dim;
  return assemble_matrix(mesh, [&](const ElementValues& ev, Eigen::MatrixXd& Ke) {
    for (int q = 0; q < ev.num_points(); ++q) {
      const Eigen::Matrix3d G = element_metric(jacobian_inverse(ev.jacobian(q)), d);
      const Tau tau = stabilization_tau(G, Eigen::Vector3d::Zero(), viscosity / density, dt, d);
      const double w = ev.JxW(q) / (viscosity + density * tau.continuity);
      const auto N = ev.shape_values().row(q);
      Ke.noalias() += w * N.transpose() * N;
    }
  });
}

}  // namespace fracfsi
