// Kind "fieldsplit" (la/petsc_fieldsplit.hpp: PCFIELDSPLIT Schur, BoomerAMG on the velocity block
// and on S_p = C + M_p / (mu + rho tau_C), fluid/schur_preconditioner.hpp) on the stabilised Q1-Q1
// Stokes systems of solve-fluid: the solution equals UMFPACK's to the linear tolerance (2D and 3D,
// with a pinned pressure and with hanging nodes), the flow rate follows the cubic law, and the
// iteration count does not grow when the mesh is refined (an h-robust Schur approximation).
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>

#include "fe/geometry.hpp"
#include "fluid/boundary_data.hpp"
#include "fluid/diagnostics.hpp"
#include "fluid_test_util.hpp"
#include "la/petsc_solver.hpp"

using namespace fracfsi;

namespace {

struct Solution {
  Eigen::MatrixXd v;
  Eigen::VectorXd p;
  int max_iterations = 0;
  std::string method;
};

Solution solve(const Mesh& m, const FluidBoundaryConditions& bc, const std::string& kind) {
  FluidParameters prm;
  prm.density = 1;
  prm.viscosity = 1;
  prm.stokes = true;
  prm.linear_solver = kind;
  FluidSolver s(m, prm, bc);
  s.setup();
  const NonlinearReport rep = s.solve_steady();
  EXPECT_TRUE(rep.converged) << kind;
  Solution r;
  r.v = s.velocity();
  r.p = s.pressure();
  for (int it : rep.linear_iterations) r.max_iterations = std::max(r.max_iterations, it);
  r.method = rep.linear_method;
  return r;
}

FluidBoundaryConditions channel(std::vector<std::string> free_slip = {}) {
  FluidBoundaryConditions bc;
  bc.no_slip = {"bottom", "top"};
  bc.free_slip = std::move(free_slip);
  bc.pressure = {{"left", 1.0}, {"right", 0.0}};
  return bc;
}

// |a - b|_inf / |b|_inf of velocity and of pressure, the larger.
double difference(const Solution& a, const Solution& b) {
  const double dv = (a.v - b.v).cwiseAbs().maxCoeff() / b.v.cwiseAbs().maxCoeff();
  const double dp = (a.p - b.p).cwiseAbs().maxCoeff() / std::max(b.p.cwiseAbs().maxCoeff(), 1e-300);
  return std::max(dv, dp);
}

void expect_same_as_lu(const Mesh& m, const FluidBoundaryConditions& bc, const char* what) {
  const Solution lu = solve(m, bc, "umfpack"), fs = solve(m, bc, "fieldsplit");
  const double d = difference(fs, lu);
  std::cout << what << ": " << fs.method << ", " << fs.max_iterations << " iterations, |x - x_LU| / |x_LU| = " << d
            << "\n";
  EXPECT_EQ(fs.method.rfind("fieldsplit(gmres+fieldsplit", 0), 0u) << fs.method;
  EXPECT_GT(fs.max_iterations, 0);
  EXPECT_LT(d, 1e-6) << what;
}

#define REQUIRE_PETSC() \
  if (!have_petsc_solver()) GTEST_SKIP() << "built without PETSc: no kind 'fieldsplit'"

TEST(Fieldsplit, PlanePoiseuille2DEqualsTheLuSolutionAndTheCubicLaw) {
  REQUIRE_PETSC();
  const Mesh m = test::box2(2.0, 1.0, 32, 16);
  expect_same_as_lu(m, channel(), "2D Poiseuille 32 x 16");
  const Solution fs = solve(m, channel(), "fieldsplit");
  const double q = boundary_flow_rate(m, fs.v, "right", facet_orientation(m)), q_exact = 1.0 / (12 * 2.0);
  EXPECT_LT(std::abs(q - q_exact) / q_exact, 0.005);
}

TEST(Fieldsplit, DrivenCavityWithAPinnedPressure2D) {  // every boundary a velocity condition: p pinned at one node
  REQUIRE_PETSC();
  FluidBoundaryConditions bc;
  bc.no_slip = {"bottom", "left", "right"};
  bc.velocity["top"] = Eigen::Vector3d(1, 0, 0);
  expect_same_as_lu(test::box2(1.0, 1.0, 16, 16), bc, "2D Stokes cavity 16 x 16");
}

TEST(Fieldsplit, ThreeDimensionalChannelWithHangingNodes) {
  REQUIRE_PETSC();
  const Mesh coarse = test::box3({0, 0, 0}, {2.0, 1.0, 0.5}, {6, 6, 3});
  const Mesh m = test::refine_box(coarse, [](const Eigen::Vector3d& c) { return c.x() < 1.0; });
  ASSERT_GT(m.constraints.size(), 10u);
  expect_same_as_lu(m, channel({"front", "back"}), "3D channel with hanging nodes");
}

// 6^3 -> 12^3 hexahedra (343 -> 2197 nodes): the bound is 1.5x from 1e4 to 1e6 nodes;
// with S_p = C alone (no mass part) the count grows about 2x per refinement.
TEST(Fieldsplit, IterationCountDoesNotGrowUnderRefinement3D) {
  REQUIRE_PETSC();
  FluidBoundaryConditions bc = channel();
  bc.no_slip = {"bottom", "top", "front", "back"};
  std::vector<int> its;
  for (int n : {6, 12}) {
    const Solution r = solve(test::box3({0, 0, 0}, {1, 1, 1}, {n, n, n}), bc, "fieldsplit");
    std::cout << n << "^3 Stokes box: " << r.max_iterations << " fieldsplit iterations\n";
    its.push_back(r.max_iterations);
  }
  EXPECT_GT(its[0], 0);
  EXPECT_LE(its[1], 1.5 * its[0]);
}

}  // namespace
