#include "solid/elasticity.hpp"

#include <cmath>

#include "fe/assembly.hpp"

namespace fracfsi::solid {

Index global_cell_id(const Mesh& mesh, const CellBlock& block, Index row) {
  Index offset = 0;
  for (const CellBlock& b : mesh.cells) {
    if (&b == &block) return offset + row;
    offset += b.size();
  }
  return -1;
}

SparseMatrix assemble_stiffness(const Mesh& mesh, const MaterialMap& materials) {
  const int d = mesh.dim;
  AssemblyOptions opt;
  opt.components = d;
  opt.order = 2;  // exact for Q1; P1 gradients are constant
  opt.distribute = true;
  return assemble_matrix(
      mesh,
      [&](const ElementValues& ev, Eigen::MatrixXd& Ke) {
        const Material& m = materials[global_cell_id(mesh, ev.block(), ev.row())];
        const double lam = m.lambda(), mu = m.mu();
        const int nn = ev.num_nodes();
        for (int q = 0; q < ev.num_points(); ++q) {
          const NodeMatrix& G = ev.grad(q);  // nn x d
          const double w = ev.JxW(q);
          for (int a = 0; a < nn; ++a)
            for (int b = 0; b < nn; ++b) {
              const double gg = G.row(a).dot(G.row(b));
              for (int i = 0; i < d; ++i)
                for (int j = 0; j < d; ++j)
                  Ke(a * d + i, b * d + j) +=
                      w * (lam * G(a, i) * G(b, j) + mu * G(a, j) * G(b, i) + (i == j ? mu * gg : 0.0));
            }
        }
      },
      opt);
}

Eigen::MatrixXd cell_stress(const Mesh& mesh, const MaterialMap& materials, const Vector& u) {
  const int d = mesh.dim;
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(mesh.num_cells(), 6);
  for_each_element(mesh, cell_sets(mesh), 1, [&](const ElementValues& ev) {
    const Index cell = global_cell_id(mesh, ev.block(), ev.row());
    const Material& m = materials[cell];
    Eigen::Matrix3d grad = Eigen::Matrix3d::Zero();  // (i, k) = du_i/dx_k, averaged over the points
    double vol = 0;
    for (int q = 0; q < ev.num_points(); ++q) {
      for (int i = 0; i < d; ++i) grad.row(i) += ev.JxW(q) * ev.gradient(u, q, d, i).transpose();
      vol += ev.JxW(q);
    }
    grad /= vol;
    const Eigen::Matrix3d eps = 0.5 * (grad + grad.transpose());
    const Eigen::Matrix3d sig = m.lambda() * eps.trace() * Eigen::Matrix3d::Identity() + 2 * m.mu() * eps;
    S.row(cell) << sig(0, 0), sig(1, 1), sig(2, 2), sig(1, 2), sig(0, 2), sig(0, 1);
  });
  return S;
}

Eigen::VectorXd von_mises(const Eigen::MatrixXd& s) {
  Eigen::VectorXd vm(s.rows());
  for (Index c = 0; c < s.rows(); ++c) {
    const double a = s(c, 0) - s(c, 1), b = s(c, 1) - s(c, 2), e = s(c, 2) - s(c, 0);
    vm[c] = std::sqrt(0.5 * (a * a + b * b + e * e) + 3 * (s(c, 3) * s(c, 3) + s(c, 4) * s(c, 4) + s(c, 5) * s(c, 5)));
  }
  return vm;
}

}  // namespace fracfsi::solid
