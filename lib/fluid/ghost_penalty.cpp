#include "fluid/ghost_penalty.hpp"

#include <algorithm>
#include <cmath>

namespace fracfsi {

void ghost_penalty_face(const GhostFace& f, CellType type, const NodeCoords& X0, const NodeCoords& X1,
                        const Eigen::VectorXd& x_local, const GhostPenaltySettings& s, Eigen::VectorXd& Fe,
                        Eigen::MatrixXd* Ke) {
  const int nn = nodes_per_cell(type), d = int(X0.cols()), c = d + 1, m = 2 * nn;
  const double h = f.h;
  double speed = 0;
  if (!s.stokes)
    for (int a = 0; a < m; ++a) speed = std::max(speed, x_local.segment(a * c, d).norm());
  const double inertia = s.dt > 0 ? s.rho * h * h / s.dt : 0.0;
  const double su = s.gamma_u * (s.mu * h + s.rho * speed * h * h + inertia * h);
  const double sp = s.gamma_p * h * h * h / (s.mu + s.rho * speed * h + inertia);
  const Eigen::Vector3d n3 = f.normal;
  const Eigen::VectorXd n = n3.head(d);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(m * c, m * c);
  Eigen::VectorXd jump(m);
  NodeMatrix dN;
  for (size_t q = 0; q < f.w.size(); ++q) {
    for (int side = 0; side < 2; ++side) {
      const NodeCoords& X = side ? X1 : X0;
      const Eigen::Vector3d& xi = side ? f.ref1[q] : f.ref0[q];
      shape_gradients(type, xi, dN);
      const Eigen::MatrixXd g = dN * jacobian_inverse(jacobian(X, dN));  // nn x d physical
      jump.segment(side * nn, nn) = (side ? -1.0 : 1.0) * (g * n);
    }
    const Eigen::MatrixXd JJ = f.w[q] * jump * jump.transpose();
    for (int a = 0; a < m; ++a)
      for (int b = 0; b < m; ++b) {
        for (int i = 0; i < d; ++i) K(a * c + i, b * c + i) += su * JJ(a, b);
        K(a * c + d, b * c + d) += sp * JJ(a, b);
      }
  }
  Fe = K * x_local;
  if (Ke) *Ke = std::move(K);
}

}  // namespace fracfsi
