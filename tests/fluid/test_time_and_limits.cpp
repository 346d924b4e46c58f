// BDF2 in time on a manufactured solution (second order, BDF1 start), the BDF2 history restart,
// and steady Stokes vs steady Navier-Stokes as Re -> 0.
//
// Manufactured flow: v = (g(t), 0), p = 0, g = sin(2 t) + 1/2 on the unit square, free slip on
// bottom/top, do-nothing left/right, f = (rho g', 0). The space holds v exactly, the velocity is
// driven by the dynamics alone (no Dirichlet data slaves it), so only BDF2 errs; the
// stabilisation is consistent (r_M = 0 at the solution).
#include <gtest/gtest.h>

#include <iomanip>
#include <iostream>

#include "fe/error_norms.hpp"
#include "fluid_test_util.hpp"

using namespace fracfsi;

namespace {

double g(double t) { return std::sin(2 * t) + 0.5; }
double gdot(double t) { return 2 * std::cos(2 * t); }

FluidSolver make_mms(const Mesh& m, double dt, int steps) {
  FluidParameters prm;
  prm.density = 1;
  prm.viscosity = 0.1;
  prm.scheme = TimeScheme::BDF2;
  prm.time_step = dt;
  prm.steps = steps;
  prm.body_force = [](const Eigen::Vector3d&, double t) { return Eigen::Vector3d(gdot(t), 0, 0); };
  FluidBoundaryConditions bc;
  bc.free_slip = {"bottom", "top"};
  return FluidSolver(m, prm, bc);
}

Eigen::MatrixXd exact_field(const Mesh& m, double t) {
  Eigen::MatrixXd v(m.num_points(), 2);
  for (Index k = 0; k < m.num_points(); ++k) v.row(k) << g(t), 0;
  return v;
}

double error_at(const Mesh& m, const Eigen::MatrixXd& v, double t) {
  return l2_error_vector(
      m, test::interleave(v), [t](const Eigen::Vector3d&) { return Eigen::Vector3d(g(t), 0, 0); },
      2, 4);
}

}  // namespace

TEST(Transient, Bdf2IsSecondOrder) {
  const Mesh m = test::box2(1, 1, 4, 4);
  const double T = 1.0;
  std::vector<double> dts, errs;
  std::cout << "BDF2 (BDF1 first step), manufactured v = (sin 2t + 1/2, 0):\n";
  for (int steps : {10, 20, 40, 80}) {
    FluidSolver s = make_mms(m, T / steps, steps);
    s.setup();
    s.set_initial(exact_field(m, 0.0));
    for (int n = 0; n < steps; ++n) ASSERT_TRUE(s.advance().converged);
    EXPECT_NEAR(s.time(), T, 1e-12);
    dts.push_back(T / steps);
    errs.push_back(error_at(m, s.velocity(), T));
    std::cout << "  dt = " << std::setw(7) << T / steps << ": |v - v_ex|_L2(T) = " << std::scientific
              << std::setprecision(3) << errs.back() << std::fixed << "\n";
  }
  for (size_t i = 1; i < errs.size(); ++i)
    std::cout << "  rate " << dts[i - 1] << " -> " << dts[i] << ": " << std::setprecision(2)
              << std::log(errs[i - 1] / errs[i]) / std::log(2.0) << "\n";
  const double rate = test::slope(dts, errs);
  std::cout << "  least-squares rate = " << rate << "\n";
  EXPECT_GT(rate, 1.8);
  EXPECT_LT(rate, 2.3);
}

TEST(Transient, HistoryRestartEqualsContinuousRun) {
  // 6 steps in one go == 3 steps, then 3 more from (velocity, velocity_old) of the first part.
  const Mesh m = test::box2(1, 1, 4, 4);
  const double dt = 0.05;
  FluidSolver a = make_mms(m, dt, 6);
  a.setup();
  a.set_initial(exact_field(m, 0.0));
  for (int n = 0; n < 6; ++n) a.advance();
  FluidSolver b = make_mms(m, dt, 3);
  b.setup();
  b.set_initial(exact_field(m, 0.0));
  for (int n = 0; n < 3; ++n) b.advance();
  const Eigen::MatrixXd v = b.velocity(), vold = b.velocity_old();
  const Eigen::VectorXd p = b.pressure();
  FluidSolver c = make_mms(m, dt, 3);
  c.setup();
  c.set_initial(v, &vold, &p, b.time());
  for (int n = 0; n < 3; ++n) c.advance();
  const double diff = (c.velocity() - a.velocity()).cwiseAbs().maxCoeff();
  std::cout << "restart from the BDF2 history: max |v_restart - v_continuous| = " << std::scientific << diff << "\n";
  EXPECT_LT(diff, 1e-10);
}

TEST(Limits, StokesAndNavierStokesAgreeAsReGoesToZero) {
  const Mesh m = test::box2(1, 1, 16, 16);
  std::vector<double> res, diffs;
  for (double re : {1.0, 1e-1, 1e-2, 1e-3}) {
    Eigen::MatrixXd v[2];
    for (int stokes = 0; stokes < 2; ++stokes) {
      FluidParameters prm;
      prm.density = re;  // U = L = mu = 1
      prm.viscosity = 1;
      prm.stokes = stokes == 1;
      FluidBoundaryConditions bc;
      bc.no_slip = {"left", "right", "bottom"};
      bc.velocity["top"] = Eigen::Vector3d(1, 0, 0);
      FluidSolver s(m, prm, bc);
      s.setup();
      EXPECT_TRUE(s.solve_steady().converged);
      v[stokes] = s.velocity();
    }
    const double d = (v[0] - v[1]).cwiseAbs().maxCoeff() / v[1].cwiseAbs().maxCoeff();
    res.push_back(re);
    diffs.push_back(d);
    std::cout << "cavity Re = " << std::scientific << std::setprecision(0) << re
              << ": max |v_NS - v_Stokes| / max |v| = " << std::setprecision(3) << d << "\n";
  }
  const double rate = test::slope(res, diffs);
  std::cout << "  difference ~ Re^" << std::fixed << std::setprecision(2) << rate << "\n";
  EXPECT_LT(diffs.back(), 1e-4);
  EXPECT_GT(rate, 0.9);
}
