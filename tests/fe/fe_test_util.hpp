// Mesh helpers shared by the fe tests.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <string>

#include "mesh/box.hpp"
#include "mesh/mesh.hpp"

namespace fracfsi::test {

struct Case {
  int dim;
  bool simplex;
  std::string name() const { return std::string(simplex ? "P1" : "Q1") + "-" + std::to_string(dim) + "D"; }
};
inline const Case kAllCases[] = {{2, true}, {2, false}, {3, true}, {3, false}};

inline Mesh box(const Case& c, int n, std::array<double, 3> hi = {1, 1, 1}) {
  BoxSpec s;
  s.dim = c.dim;
  s.simplex = c.simplex;
  s.hi = hi;
  s.n = {n, n, n};
  return make_box(s);
}

inline double box_measure(int dim, const std::array<double, 3>& hi) {
  return dim == 2 ? hi[0] * hi[1] : hi[0] * hi[1] * hi[2];
}

// Moves every node strictly inside [0,hi] by a random vector of length <= frac * h (h = min spacing).
inline void perturb_interior(Mesh& m, const std::array<double, 3>& hi, double h, double frac = 0.2,
                             unsigned seed = 12345) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double tol = 1e-12;
  for (Index p = 0; p < m.num_points(); ++p) {
    bool interior = true;
    for (int k = 0; k < m.dim; ++k)
      interior = interior && m.points(p, k) > tol && m.points(p, k) < hi[k] - tol;
    if (!interior) continue;
    Eigen::Vector3d d(u(gen), u(gen), m.dim == 3 ? u(gen) : 0.0);
    m.points.row(p) += (frac * h / std::sqrt(double(m.dim)) * d).transpose();
  }
}

// Rigid rotation (2D: in the plane) about the origin.
inline void rotate(Mesh& m, double angle) {
  Eigen::Matrix3d R;
  if (m.dim == 2)
    R = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  else
    R = Eigen::AngleAxisd(angle, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  for (Index p = 0; p < m.num_points(); ++p) m.points.row(p) = (R * m.points.row(p).transpose()).transpose();
}

}  // namespace fracfsi::test
