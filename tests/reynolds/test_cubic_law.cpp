// Parallel plates (docs/reynolds.md, "Verification"): constant aperture a, p = dp on one side and 0
// on the opposite one: Q = a^3 dp W / (12 mu L), the cubic law, and the hydraulic aperture is a.
#include <gtest/gtest.h>

#include <cmath>

#include "reynolds/hydraulic_aperture.hpp"
#include "reynolds/reynolds_solver.hpp"
#include "reynolds_test_util.hpp"

using namespace fracfsi;

namespace {

struct Plates {
  double lx = 0.1, ly = 0.04, a = 2.5e-4, mu = 1.3e-3, dp = 250;
};

void expect_cubic_law(const FractureSurface& s, const Plates& c, const std::string& in, const std::string& out,
                      double length, double width) {
  ReynoldsParameters prm;
  prm.viscosity = c.mu;
  ReynoldsBoundaryConditions bc;
  bc.pressure = {{in, c.dp}, {out, 0.0}};
  bc.no_flow = {};
  const ReynoldsSolution sol = solve_reynolds(s, prm, bc, "plates");
  const double q = c.a * c.a * c.a * c.dp * width / (12 * c.mu * length);
  EXPECT_NEAR(sol.flow_rate.at(out) / q, 1.0, 1e-10);
  EXPECT_NEAR(-sol.flow_rate.at(in) / q, 1.0, 1e-10);
  const HydraulicAperture h = hydraulic_aperture(s, prm, bc, sol);
  ASSERT_TRUE(h.defined);
  EXPECT_NEAR(h.aperture / c.a, 1.0, 1e-10);
  EXPECT_NEAR(h.length, length, 1e-12);
  EXPECT_NEAR(h.width, width, 1e-12);
  EXPECT_EQ(sol.contact_nodes, 0);
  EXPECT_EQ(sol.islands, 0);
  EXPECT_LT(sol.imbalance, 1e-12);
}

}  // namespace

TEST(ReynoldsCubicLaw, ParallelPlatesAlongX) {
  const Plates c;
  const FractureSurface s = test::box_surface(13, 7, c.lx, c.ly, [&](double, double) { return c.a; });
  expect_cubic_law(s, c, "left", "right", c.lx, c.ly);
}

TEST(ReynoldsCubicLaw, ParallelPlatesAlongY) {
  const Plates c;
  const FractureSurface s = test::box_surface(9, 11, c.lx, c.ly, [&](double, double) { return c.a; });
  expect_cubic_law(s, c, "top", "bottom", c.ly, c.lx);
}

TEST(ReynoldsCubicLaw, InclinedPlaneInSpace) {
  // The same plates tilted out of the x-y plane: the surface gradients see only in-plane lengths.
  const Plates c;
  const Eigen::Vector3d u = Eigen::Vector3d(1, 2, 2) / 3, v = Eigen::Vector3d(2, 1, -2) / 3;
  const FractureSurface s = test::place(test::box_surface(10, 6, c.lx, c.ly, [&](double, double) { return c.a; }),
                                        Eigen::Vector3d(0.3, -0.2, 1), u, v);
  expect_cubic_law(s, c, "left", "right", c.lx, c.ly);
}

TEST(ReynoldsCubicLaw, MeanCubedApertureIsExactForLinearApertures) {
  // (1/|T|) int_T a^3 on the reference triangle, a = a0 + (a1-a0) x + (a2-a0) y, by a 1D Gauss rule
  // in each direction (Duffy map), against the closed form.
  const double a0 = 1.0, a1 = 2.5, a2 = 0.3;
  const double g[3] = {0.1127016653792583, 0.5, 0.8872983346207417}, w[3] = {5.0 / 18, 8.0 / 18, 5.0 / 18};
  double sum = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double x = g[i], y = g[j] * (1 - x);
      const double a = a0 + (a1 - a0) * x + (a2 - a0) * y;
      sum += w[i] * w[j] * (1 - x) * a * a * a;
    }
  EXPECT_NEAR(mean_cubed_aperture(a0, a1, a2), 2 * sum, 1e-13);
}
