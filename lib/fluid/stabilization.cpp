#include "fluid/stabilization.hpp"

#include <cmath>

namespace fracfsi {

Eigen::Matrix3d element_metric(const Eigen::MatrixXd& invJ, int dim) {
  // xi in [-1,1] is 2 * (fem reference coordinate) - 1: dxi/dx = 2 invJ.
  Eigen::Matrix3d G = Eigen::Matrix3d::Zero();
  const Eigen::MatrixXd g = 4.0 * invJ.transpose() * invJ;  // sdim x sdim
  G.topLeftCorner(dim, dim) = g.topLeftCorner(dim, dim);
  return G;
}

Tau stabilization_tau(const Eigen::Matrix3d& G, const Eigen::Vector3d& u, double nu, double dt, int dim,
                      double reaction) {
  Tau t;
  const Eigen::Vector3d ud = dim == 2 ? Eigen::Vector3d(u.x(), u.y(), 0) : u;
  const double transient = dt > 0 ? 4.0 / (dt * dt) : 0.0;
  const double viscous = kStabilizationCI * nu * nu * G.squaredNorm();
  const double react = std::isfinite(reaction) && reaction > 0 ? reaction * reaction : 0.0;
  const double s = transient + ud.dot(G * ud) + viscous + react;
  if (!std::isfinite(s) || !(s > 0)) return t;
  t.momentum = 1.0 / std::sqrt(s);
  if (viscous > 0) t.momentum = std::min(t.momentum, 1.0 / std::sqrt(viscous));
  const double trG = G.trace();
  if (trG > 0 && t.momentum > 0) t.continuity = 1.0 / (t.momentum * trG);
  if (!std::isfinite(t.continuity)) t.continuity = 0;
  return t;
}

}  // namespace fracfsi
