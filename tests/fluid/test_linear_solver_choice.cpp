// fluid/block_ilu_gmres make_fluid_linear_solver: "auto" never factors what does not fit, and takes
// the kinds of the measured table (docs/fluid.md, "Linear solvers") by dimension and size (issue 17).
#include <gtest/gtest.h>

#include <string>

#include "base/memory_limit.hpp"
#include "fluid/block_ilu_gmres.hpp"
#include "fluid_test_util.hpp"
#include "la/petsc_solver.hpp"

using namespace fracfsi;

namespace {

// 4 interleaved unknowns per node on an m^3 grid (the 3D velocity-pressure layout), nonsymmetric,
// diagonally dominant: both UMFPACK and GMRES with the node-block ILU(0) solve it.
SparseMatrix node_block_system(int m) {
  std::vector<Eigen::Triplet<double>> t;
  const int c = 4, n = m * m * m;
  auto id = [m](int i, int j, int k) { return i + m * (j + m * k); };
  for (int k = 0; k < m; ++k)
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i)
        for (int d = 0; d < 3; ++d)
          for (int s : {-1, 1}) {
            int ii = i + (d == 0) * s, jj = j + (d == 1) * s, kk = k + (d == 2) * s;
            if (ii < 0 || jj < 0 || kk < 0 || ii >= m || jj >= m || kk >= m) continue;
            for (int a = 0; a < c; ++a) t.emplace_back(c * id(i, j, k) + a, c * id(ii, jj, kk) + a, -1.0 + 0.2 * s);
          }
  for (int p = 0; p < n; ++p)
    for (int a = 0; a < c; ++a)
      for (int b = 0; b < c; ++b) t.emplace_back(c * p + a, c * p + b, a == b ? 8.0 : 0.3);
  SparseMatrix A(c * n, c * n);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

struct LimitGuard {
  explicit LimitGuard(std::int64_t b) { set_memory_limit(b, "--max-memory"); }
  ~LimitGuard() { set_memory_limit(0, ""); }
};

TEST(FluidLinearSolverChoice, AutoTakesTheIterativePathWhenTheLuDoesNotFit) {
  const SparseMatrix A = node_block_system(8);
  const Vector x_exact = Vector::LinSpaced(A.rows(), -1.0, 1.0);
  const Vector b = A * x_exact;
  {  // memory for everything: the LU
    auto s = make_fluid_linear_solver("auto", 3, 512, SolverOptions{});
    s->factorize(A);
    EXPECT_LT((s->solve(b) - x_exact).norm() / x_exact.norm(), 1e-10);
    EXPECT_EQ(s->info().method, "umfpack");
  }
  LimitGuard tiny(64 << 10);
  auto s = make_fluid_linear_solver("auto", 3, 512, SolverOptions{});
  s->factorize(A);
  EXPECT_LT((s->solve(b) - x_exact).norm() / x_exact.norm(), 1e-6);
  const std::string m = s->info().method;
  EXPECT_EQ(m.rfind(auto_iterative_kind() == "fieldsplit" ? "fieldsplit(" : "gmres+bilu0", 0), 0u) << m;
  EXPECT_NE(m.find("LU factors need about"), std::string::npos) << m;
  EXPECT_GT(s->info().iterations, 0);
}

TEST(FluidLinearSolverChoice, AnExplicitLuThatDoesNotFitIsARuntimeFailure) {
  const SparseMatrix A = node_block_system(8);
  LimitGuard tiny(64 << 10);
  auto s = make_fluid_linear_solver("umfpack", 3, 512, SolverOptions{});
  EXPECT_THROW(s->factorize(A), FactorMemoryError);
}

// The table: LU in 2D at any size and in small 3D, the iterative kind in large 3D; the names only
// (what the chosen kind solves is asserted above and in test_fieldsplit).
TEST(FluidLinearSolverChoice, AutoChoosesByDimensionAndSize) {
  std::string chosen;
  make_fluid_linear_solver("auto", 2, 4000000, SolverOptions{}, &chosen);
  EXPECT_EQ(chosen, "umfpack");
  make_fluid_linear_solver("auto", 3, kAutoIterativeNodeLimit, SolverOptions{}, &chosen);
  EXPECT_EQ(chosen, "umfpack");
  make_fluid_linear_solver("auto", 3, kAutoIterativeNodeLimit + 1, SolverOptions{}, &chosen);
  EXPECT_EQ(chosen.rfind(have_petsc_solver() ? "fieldsplit (PETSc -ksp_type gmres" : "gmres-bilu0", 0), 0u) << chosen;
  // a volume coupling: the LU up to kAutoCoupledIterativeNodeLimit, gmres-bilu0 above
  make_fluid_linear_solver("auto", 3, kAutoCoupledIterativeNodeLimit, SolverOptions{}, &chosen, true);
  EXPECT_EQ(chosen, "umfpack");
  make_fluid_linear_solver("auto", 3, kAutoCoupledIterativeNodeLimit + 1, SolverOptions{}, &chosen, true);
  EXPECT_EQ(chosen, "gmres-bilu0");
}

// A 3D Stokes box above the limit: auto runs the iterative kind and agrees with UMFPACK.
TEST(FluidLinearSolverChoice, AutoOnALarge3DBoxSolvesLikeTheLu) {
  const int n = 20;  // 9261 nodes > kAutoIterativeNodeLimit
  const Mesh m = test::box3({0, 0, 0}, {1, 1, 1}, {n, n, n});
  ASSERT_GT(m.num_points(), kAutoIterativeNodeLimit);
  FluidBoundaryConditions bc;
  bc.no_slip = {"bottom", "top", "front", "back"};
  bc.pressure = {{"left", 1.0}, {"right", 0.0}};
  Eigen::MatrixXd v[2];
  std::string method[2];
  const char* kinds[2] = {"auto", "umfpack"};
  for (int i = 0; i < 2; ++i) {
    FluidParameters prm;
    prm.stokes = true;
    prm.linear_solver = kinds[i];
    FluidSolver s(m, prm, bc);
    s.setup();
    const NonlinearReport rep = s.solve_steady();
    EXPECT_TRUE(rep.converged);
    v[i] = s.velocity();
    method[i] = rep.linear_method;
  }
  EXPECT_EQ(method[0].rfind(auto_iterative_kind() == "fieldsplit" ? "fieldsplit(" : "gmres+bilu0", 0), 0u) << method[0];
  EXPECT_LT((v[0] - v[1]).cwiseAbs().maxCoeff() / v[1].cwiseAbs().maxCoeff(), 1e-6);
}

}  // namespace
