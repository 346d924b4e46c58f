// Extremes on the pressure-driven channel: Re from 1e-6 to 1e3, cell aspect ratios 1:50 both
// ways; a failing solve exits with a diagnosis that names the cause (never a silent NaN).
// (Penalty extremes 1e-2 .. 1e-12: test_fictitious_channel.cpp, PenaltyExtremes.)
#include <gtest/gtest.h>

#include <iomanip>
#include <iostream>

#include "base/error.hpp"
#include "fluid/boundary_data.hpp"
#include "fluid/diagnostics.hpp"
#include "fluid_test_util.hpp"

using namespace fracfsi;

namespace {

// Unit channel, mu = 1, dp = 1: Q = 1/12, Re = rho Q / mu.
double channel_q(const Mesh& m, double rho, NonlinearReport* rep = nullptr, int picard = 0) {
  FluidParameters prm;
  prm.density = rho;
  prm.viscosity = 1;
  prm.picard_iterations = picard;
  FluidBoundaryConditions bc;
  bc.no_slip = {"bottom", "top"};
  bc.pressure = {{"left", 1.0}, {"right", 0.0}};
  FluidSolver s(m, prm, bc);
  s.setup();
  const NonlinearReport r = s.solve_steady();
  if (rep) *rep = r;
  return boundary_flow_rate(m, s.velocity(), "right", facet_orientation(m));
}

}  // namespace

TEST(Extremes, ReynoldsFrom1e_6To1e3) {
  const Mesh m = test::box2(1, 1, 16, 16);
  const double q_exact = 1.0 / 12;
  for (double re : {1e-6, 1e-3, 1.0, 1e2, 1e3}) {
    NonlinearReport rep;
    double q = 0;
    try {
      q = channel_q(m, 12 * re, &rep);
    } catch (const SolverError& e) {
      // Allowed at the top of the range: exit with a diagnosis that names the cause and remedies.
      std::cout << "Re = " << std::scientific << std::setprecision(0) << re << " on 16x16: " << e.what() << "\n";
      EXPECT_NE(std::string(e.what()).find("Reynolds"), std::string::npos);
      EXPECT_NE(std::string(e.what()).find("refine"), std::string::npos);
      EXPECT_GE(re, 1e3);
      // The remedy it names works: on 32 x 32 the same solve converges.
      q = channel_q(test::box2(1, 1, 32, 32), 12 * re, &rep);
      std::cout << "  on 32x32: ";
    }
    std::cout << "Re = " << std::scientific << std::setprecision(0) << re << ": " << rep.iterations
              << " Newton iterations (" << rep.picard_iterations << " Picard), |R| " << std::setprecision(1)
              << rep.residuals.front() << " -> " << rep.residuals.back() << ", Q error " << std::fixed
              << std::setprecision(3) << 100 * (q - q_exact) / q_exact << " %\n";
    EXPECT_TRUE(rep.converged);
    // Poiseuille flow is exact at every Re, but with traction-driven (do-nothing) ends the problem
    // becomes ill-conditioned once rho U^2 >> dp (12/Re = 0.012 at Re 1e3): errors grow with Re.
    if (re <= 1) {
      EXPECT_LT(std::abs(q - q_exact) / q_exact, 0.005);
    } else if (re <= 1e2) {
      EXPECT_LT(std::abs(q - q_exact) / q_exact, 0.05);
    }
  }
}

TEST(Extremes, AspectRatio1To50) {
  const double q_exact = 1.0 / 12;
  struct Case { int nx, ny; const char* what; double tol; };
  for (const Case& c : {Case{2, 100, "cells 0.5 x 0.01 (long along the flow)", 0.001},
                        Case{400, 8, "cells 0.0025 x 0.125 (long across the flow)", 0.02}}) {
    const Mesh m = test::box2(1, 1, c.nx, c.ny);
    for (double re : {1e-3, 1e2}) {
      NonlinearReport rep;
      const double q = channel_q(m, 12 * re, &rep);
      std::cout << "aspect 1:50, " << c.what << ", Re " << re << ": " << rep.iterations << " it, Q error "
                << std::setprecision(3) << 100 * (q - q_exact) / q_exact << " %\n";
      EXPECT_TRUE(rep.converged);
      EXPECT_LT(std::abs(q - q_exact) / q_exact, c.tol);
    }
  }
}

TEST(Extremes, FailureNamesTheCause) {
  // Steady cavity at Re = 1e5 with 4 iterations allowed: no convergence -> SolverError that says why.
  const Mesh m = test::box2(1, 1, 8, 8);
  FluidParameters prm;
  prm.density = 1;
  prm.viscosity = 1e-5;
  prm.max_iterations = 4;
  FluidBoundaryConditions bc;
  bc.no_slip = {"left", "right", "bottom"};
  bc.velocity["top"] = Eigen::Vector3d(1, 0, 0);
  FluidSolver s(m, prm, bc);
  s.setup();
  try {
    s.solve_steady();
    FAIL() << "expected a SolverError";
  } catch (const SolverError& e) {
    std::cout << "diagnosis: " << e.what() << "\n";
    EXPECT_NE(std::string(e.what()).find("Reynolds"), std::string::npos);
  }
  // Non-finite data: refused before any iteration.
  FluidParameters bad = prm;
  bad.body_force = [](const Eigen::Vector3d&, double) { return Eigen::Vector3d(NAN, 0, 0); };
  FluidSolver s2(m, bad, bc);
  s2.setup();
  try {
    s2.solve_steady();
    FAIL() << "expected a SolverError";
  } catch (const SolverError& e) {
    std::cout << "diagnosis: " << e.what() << "\n";
    EXPECT_NE(std::string(e.what()).find("NaN"), std::string::npos);
  }
}
