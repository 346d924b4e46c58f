// Body-fitted plane Poiseuille flow driven by a pressure drop (the paper's 1 Pa left, 0 right as
// the traction -p n): velocity L2 error rate ~2 over 4 refinements (Q1 quads, P1 triangles),
// flow rate within 0.5 % of the cubic law Q = w^3 dp / (12 mu L); the same on a locally refined
// mesh with hanging nodes, and in 3D (Q1 hexes, P1 tets) with free-slip side walls.
#include <gtest/gtest.h>

#include <iomanip>
#include <iostream>

#include "fe/error_norms.hpp"
#include "fluid/boundary_data.hpp"
#include "fluid/diagnostics.hpp"
#include "fluid_test_util.hpp"

using namespace fracfsi;

namespace {

constexpr double kW = 1.0, kL = 2.0, kDp = 1.0, kMu = 1.0, kRho = 1.0;
const double kQ = kW * kW * kW * kDp / (12 * kMu * kL);

Eigen::Vector3d exact(const Eigen::Vector3d& x) {
  return Eigen::Vector3d(kDp / (2 * kMu * kL) * x.y() * (kW - x.y()), 0, 0);
}

struct Result {
  double l2 = 0, q = 0, div = 0;
  int iterations = 0;
};

Result solve(const Mesh& m, std::vector<std::string> free_slip = {}) {
  FluidParameters prm;
  prm.density = kRho;
  prm.viscosity = kMu;
  FluidBoundaryConditions bc;
  bc.no_slip = {"bottom", "top"};
  bc.free_slip = free_slip;
  bc.pressure = {{"left", kDp}, {"right", 0.0}};
  FluidSolver s(m, prm, bc);
  s.setup();
  const NonlinearReport rep = s.solve_steady();
  EXPECT_TRUE(rep.converged);
  Result r;
  r.iterations = rep.iterations;
  const Eigen::MatrixXd v = s.velocity();
  r.l2 = l2_error_vector(m, test::interleave(v), exact, m.dim, 4);
  r.q = boundary_flow_rate(m, v, "right", facet_orientation(m));
  r.div = divergence_l2(m, v);
  return r;
}

void convergence(bool simplex) {
  std::vector<double> hs, errs;
  std::cout << (simplex ? "P1-P1" : "Q1-Q1") << " plane Poiseuille (body fitted):\n";
  for (int n : {4, 8, 16, 32}) {
    const Mesh m = test::box2(kL, kW, 2 * n, n, simplex);
    const Result r = solve(m);
    hs.push_back(kW / n);
    errs.push_back(r.l2);
    std::cout << "  " << std::setw(3) << n << " cells across: |v - v_ex|_L2 = " << std::scientific << std::setprecision(3)
              << r.l2 << "  Q error = " << std::fixed << std::setprecision(3) << 100 * (r.q - kQ) / kQ
              << " %  |div v| = " << std::scientific << r.div << std::fixed << "  (" << r.iterations << " it)\n";
    if (n == 16) {
      EXPECT_LT(std::abs(r.q - kQ) / kQ, 0.005) << "flow rate at 16 cells across";
    }
  }
  const double rate = test::slope(hs, errs);
  std::cout << "  L2 rate (least squares over 4 meshes) = " << std::setprecision(2) << rate << "\n";
  EXPECT_GT(rate, 1.8);
  EXPECT_LT(rate, 2.6);
}

}  // namespace

TEST(Poiseuille, Q1ConvergesAtSecondOrder) { convergence(false); }
TEST(Poiseuille, P1ConvergesAtSecondOrder) { convergence(true); }

TEST(Poiseuille, HangingNodesQ1) {
  // Refine the lower half of a 16 x 8 mesh: hanging nodes along y = 0.5 inside the channel.
  const Mesh coarse = test::box2(kL, kW, 16, 8);
  const Mesh m = test::refine_box(coarse, [](const Eigen::Vector3d& c) { return c.y() < 0.5; });
  ASSERT_GT(m.constraints.size(), 10u);
  const Result r = solve(m);
  const Result rc = solve(coarse);
  const Result rf = solve(test::box2(kL, kW, 32, 16));
  std::cout << "hanging nodes (" << m.constraints.size() << " constrained nodes): L2 error " << std::scientific
            << std::setprecision(3) << r.l2 << " (coarse " << rc.l2 << ", fine " << rf.l2 << "), Q error " << std::fixed
            << 100 * (r.q - kQ) / kQ << " %\n";
  EXPECT_LT(r.l2, rc.l2);
  EXPECT_GT(r.l2, rf.l2);
  EXPECT_LT(std::abs(r.q - kQ) / kQ, 0.01);
}

TEST(Poiseuille, ThreeDimensionalWithFreeSlipSides) {
  for (bool simplex : {false, true}) {
    const Mesh m = test::box3({0, 0, 0}, {kL, kW, 0.25}, {8, 8, 1}, simplex);
    const Result r = solve(m, {"front", "back"});
    const double q_exact = kQ * 0.25;
    std::cout << (simplex ? "P1" : "Q1") << " 3D channel, free-slip sides, 8 cells across: Q error "
              << 100 * (r.q - q_exact) / q_exact << " %, L2 error " << r.l2 << "\n";
    EXPECT_LT(std::abs(r.q - q_exact) / q_exact, 0.02);
  }
}

TEST(Poiseuille, HangingNodesQ1In3D) {
  const Mesh coarse = test::box3({0, 0, 0}, {kL, kW, 0.5}, {4, 4, 2});
  const Mesh m = test::refine_box(coarse, [](const Eigen::Vector3d& c) { return c.x() < 1.0; });
  ASSERT_GT(m.constraints.size(), 10u);
  const Result r = solve(m, {"front", "back"});
  const double q_exact = kQ * 0.5;
  std::cout << "3D hanging nodes (" << m.constraints.size() << " constrained nodes): Q error "
            << 100 * (r.q - q_exact) / q_exact << " %\n";
  EXPECT_LT(std::abs(r.q - q_exact) / q_exact, 0.08);
}
