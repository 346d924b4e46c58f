// Three planar channels meeting at one junction line (the rough3 wedge tip, docs/reynolds.md,
// "Intersections"): with constant apertures a_k, lengths L_k and far-end pressures p_k the network
// solution is closed-form: c_k = a_k^3 W / (12 mu L_k), p_J = sum c_k p_k / sum c_k, outflow at the
// far end Q_k = c_k (p_J - p_k), sum Q_k = 0. P1 is exact for it (p linear on each plane).
#include <gtest/gtest.h>

#include <cmath>

#include "reynolds/fracture_network.hpp"
#include "reynolds/reynolds_solver.hpp"
#include "reynolds_test_util.hpp"

using namespace fracfsi;

namespace {

constexpr double W = 0.02, mu = 1e-3;

void check_junction(const double angle_deg[3]) {
  const double len[3] = {0.05, 0.03, 0.04}, a[3] = {3e-4, 2e-4, 1e-4}, p[3] = {100, 20, 0};
  const int n[3] = {10, 6, 8}, ny = 5;
  std::vector<std::pair<std::string, FractureSurface>> planes;
  for (int k = 0; k < 3; ++k) {
    const double t = angle_deg[k] * 3.14159265358979323846 / 180;
    const Eigen::Vector3d d(std::cos(t), 0, std::sin(t));
    planes.emplace_back("p" + std::to_string(k),
                        test::place(test::box_surface(n[k], ny, len[k], W, [&](double, double) { return a[k]; }),
                                    Eigen::Vector3d::Zero(), d, Eigen::Vector3d::UnitY()));
  }
  const FractureSurface s = merge_fracture_planes(planes, 1e-9);
  Index total = 0;
  for (int k = 0; k < 3; ++k) total += (n[k] + 1) * (ny + 1);
  ASSERT_EQ(s.mesh.num_points(), total - 2 * (ny + 1));  // the junction line's nodes are shared

  ReynoldsParameters prm;
  prm.viscosity = mu;
  ReynoldsBoundaryConditions bc;
  for (int k = 0; k < 3; ++k) bc.pressure["p" + std::to_string(k) + "_right"] = p[k];
  const ReynoldsSolution sol = solve_reynolds(s, prm, bc, "junction");

  double c[3], csum = 0, pj = 0;
  for (int k = 0; k < 3; ++k) c[k] = a[k] * a[k] * a[k] * W / (12 * mu * len[k]), csum += c[k], pj += c[k] * p[k];
  pj /= csum;
  double qmax = 0;
  for (int k = 0; k < 3; ++k) qmax = std::max(qmax, std::abs(c[k] * (pj - p[k])));
  double sum = 0;
  for (int k = 0; k < 3; ++k) {
    const double q = sol.flow_rate.at("p" + std::to_string(k) + "_right");
    EXPECT_NEAR(q, c[k] * (pj - p[k]), 1e-10 * qmax) << "plane " << k;
    sum += q;
  }
  EXPECT_NEAR(sum, 0.0, 1e-13 * qmax);  // flux conserved across the junction
  Index on_line = 0;
  for (Index i = 0; i < s.mesh.num_points(); ++i)
    if (std::hypot(s.mesh.points(i, 0), s.mesh.points(i, 2)) < 1e-12) {
      ++on_line;
      EXPECT_NEAR(sol.pressure[i], pj, 1e-10 * p[0]);  // one pressure on the junction line
    }
  EXPECT_EQ(on_line, ny + 1);
}

}  // namespace

TEST(ReynoldsJunction, ThreePlanesY) {
  const double angles[3] = {90, 210, 330};
  check_junction(angles);
}

TEST(ReynoldsJunction, ThreePlanesT) {
  const double angles[3] = {0, 180, 90};
  check_junction(angles);
}

TEST(ReynoldsJunction, PlanesOfDifferentAperturesKeepTheirOwnAtTheLine) {
  // The shared junction nodes carry each plane's aperture in its own triangles.
  std::vector<std::pair<std::string, FractureSurface>> planes;
  planes.emplace_back("a", test::box_surface(2, 2, 1, 1, [](double, double) { return 1.0; }));
  planes.emplace_back("b", test::place(test::box_surface(2, 2, 1, 1, [](double, double) { return 3.0; }),
                                       Eigen::Vector3d::Zero(), -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()));
  const FractureSurface s = merge_fracture_planes(planes, 1e-9);
  EXPECT_EQ(s.mesh.num_points(), 9 + 9 - 3);
  for (Index t = 0; t < s.mesh.num_cells(); ++t)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(s.corner(t, k), s.plane[size_t(t)] == 0 ? 1.0 : 3.0);
  EXPECT_EQ(s.aperture[0], 2.0);  // node (0, 0, 0): the mean of both
  EXPECT_TRUE(s.mesh.boundaries.count("a_left") && s.mesh.boundaries.count("b_right"));
}
