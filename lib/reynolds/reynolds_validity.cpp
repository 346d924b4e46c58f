#include "reynolds/reynolds_validity.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace fracfsi {

ReynoldsValidity reynolds_validity(const FractureSurface& s, const ReynoldsSolution& sol, double density,
                                   double viscosity, double correlation_length) {
  const CellBlock& tri = s.mesh.cells.at(0);
  auto point = [&](Index n) {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (int k = 0; k < s.mesh.points.cols() && k < 3; ++k) p[k] = s.mesh.points(n, k);
    return p;
  };
  // Area-weighted moments of the element mean aperture and of |grad a_h|^2 over the open triangles;
  // grad a_h = sum_i a_i n x e_i / (2|e|) (e_i the edge opposite corner i), as in the P1 assembly.
  double area = 0, m1 = 0, g2 = 0;
  std::vector<double> weight(std::size_t(tri.size()), 0.0);
  std::vector<double> mean(std::size_t(tri.size()), 0.0);
  for (Index t = 0; t < tri.size(); ++t) {
    if (!sol.open[std::size_t(t)]) continue;
    const Eigen::Vector3d p[3] = {point(tri.conn(t, 0)), point(tri.conn(t, 1)), point(tri.conn(t, 2))};
    const Eigen::Vector3d c = (p[1] - p[0]).cross(p[2] - p[0]);
    const double a2 = c.norm();  // twice the area
    if (!(a2 > 0)) continue;
    const Eigen::Vector3d n = c / a2;
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (int i = 0; i < 3; ++i) g += s.corner(t, i) * n.cross(p[(i + 2) % 3] - p[(i + 1) % 3]) / a2;
    const double am = (s.corner(t, 0) + s.corner(t, 1) + s.corner(t, 2)) / 3, w = 0.5 * a2;
    mean[std::size_t(t)] = am, weight[std::size_t(t)] = w;
    area += w, m1 += w * am, g2 += w * g.squaredNorm();
  }
  ReynoldsValidity v;
  if (area > 0) {
    v.slope = std::sqrt(g2 / area);
    double var = 0;  // two passes: no cancellation for a constant aperture
    for (std::size_t t = 0; t < mean.size(); ++t) var += weight[t] * (mean[t] - m1 / area) * (mean[t] - m1 / area);
    const double sigma = std::sqrt(var / area);
    if (!(sigma > 1e-6 * m1 / area)) {  // a constant aperture: no length scale, the cubic law is exact
      v.correlation_length = std::numeric_limits<double>::infinity();
      v.length_source = "constant aperture";
    } else if (correlation_length > 0) {
      v.correlation_length = correlation_length;
      v.length_source = "given";
    } else {
      v.correlation_length = v.slope > 0 ? 2 * M_PI * sigma / v.slope : std::numeric_limits<double>::infinity();
      v.length_source = "2 pi sigma_a / rms|grad a| of the field";
    }
  }
  for (Index t = 0; t < tri.size(); ++t) {
    if (!sol.open[std::size_t(t)]) continue;
    const double re = density * Eigen::Vector3d(sol.flux.row(t).transpose()).norm() / viscosity;
    v.reynolds = std::max(v.reynolds, re);
    if (std::isfinite(v.correlation_length) && v.correlation_length > 0)
      v.reduced_reynolds = std::max(v.reduced_reynolds, re * mean[std::size_t(t)] / v.correlation_length);
  }
  return v;
}

}  // namespace fracfsi
