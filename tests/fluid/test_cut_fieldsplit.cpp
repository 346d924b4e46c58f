// Kind "fieldsplit" on cut-cell systems (docs/fluid.md "Linear solvers"): on the 3D slot between two
// slabs tilted by 3 degrees (tetrahedral, cut by the geometry kernel; cut_slot_case.hpp) the flow
// rate and the wall forces equal UMFPACK's to the linear tolerance, and the iteration count stays
// below the bound measured with the Schur mass over the fluid domain only
// (fluid/schur_preconditioner.hpp): 37 iterations at 8 cells across, where M_p over the whole
// cut cells took 45. And "auto" on a cut system: the LU up to kAutoCoupledIterativeNodeLimit nodes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "cut_slot_case.hpp"
#include "fluid/block_ilu_gmres.hpp"
#include "la/petsc_solver.hpp"

using namespace fracfsi;
using test::SlotCase;
using test::SlotResult;

TEST(CutFieldsplit, TiltedSlot3DEqualsTheLuWithinTheIterationBound) {
  if (!have_petsc_solver()) GTEST_SKIP() << "built without PETSc: no kind 'fieldsplit'";
  SlotCase sc;
  sc.dim = 3;
  sc.depth = 2;
  sc.geometry = true;
  sc.angle = 3 * M_PI / 180;
  sc.across = 8;
  sc.length = 64;
  sc.linear_solver = "umfpack";
  const SlotResult lu = test::solve_slot(sc);
  sc.linear_solver = "fieldsplit";
  const SlotResult fs = test::solve_slot(sc);
  int its = 0;
  for (int it : fs.rep.linear_iterations) its = std::max(its, it);
  std::printf("3D tilted slot, 8 across: %ld unknowns, %s, %d iterations, q %.10g (LU %.10g)\n", long(fs.unknowns),
              fs.rep.linear_method.c_str(), its, fs.q, lu.q);
  EXPECT_EQ(fs.rep.linear_method.rfind("fieldsplit(", 0), 0u) << fs.rep.linear_method;
  EXPECT_NEAR(fs.q, lu.q, 1e-6 * lu.q);
  EXPECT_NEAR(fs.force_lower.x(), lu.force_lower.x(), 1e-6 * lu.force_expected);
  EXPECT_NEAR(fs.force_upper.x(), lu.force_upper.x(), 1e-6 * lu.force_expected);
  EXPECT_GT(its, 0);
  EXPECT_LE(its, 40);  // measured 37; the whole-cell M_p: 45
}

TEST(CutFieldsplit, AutoTakesTheLuOnCutSystemsUpToTheCoupledLimit) {
  std::string chosen;
  // the benchmark3d CI cut system's size: UMFPACK 72 s, gmres-bilu0 62 s, fieldsplit 197 s
  make_fluid_linear_solver("auto", 3, 17830, SolverOptions{}, &chosen, false, true);
  EXPECT_EQ(chosen, "umfpack");
  make_fluid_linear_solver("auto", 3, kAutoCoupledIterativeNodeLimit, SolverOptions{}, &chosen, false, true);
  EXPECT_EQ(chosen, "umfpack");
  make_fluid_linear_solver("auto", 3, kAutoCoupledIterativeNodeLimit + 1, SolverOptions{}, &chosen, false, true);
  EXPECT_EQ(chosen, "gmres-bilu0");
  make_fluid_linear_solver("auto", 2, 4000000, SolverOptions{}, &chosen, false, true);
  EXPECT_EQ(chosen, "umfpack");
}
