// Cut cells with slivers (issue 18, docs/fluid.md "Cut cells"): the slot with one wall cutting
// fluid fractions down to 1e-6 off a row of cells, Stokes. Newton (one step: Stokes is linear) and
// the linear solvers (UMFPACK, and GMRES + block ILU(0) with bounded iteration counts) converge,
// the flow rate stays within the cubic-law tolerance, and the ghost penalty bounds the condition
// number of the free block (dense SVD of a small case): it stays within a small factor of a
// half-cut cell's, where without the ghost penalty it grows like 1 / fraction.
#include <gtest/gtest.h>

#include <cstdio>

#include "cut_slot_case.hpp"

using namespace fracfsi;
using test::SlotCase;
using test::SlotResult;

TEST(CutSmallCuts, SliversConvergeWithBoundedIterations) {
  for (const char* ls : {"umfpack", "gmres-bilu0"})
    for (double frac : {1e-2, 1e-4, 1e-6})
      for (bool upper : {true, false}) {
        SlotCase sc;
        sc.offset = upper ? frac : 1 - frac;  // the sliver at the upper / lower wall
        sc.linear_solver = ls;
        const SlotResult r = test::solve_slot(sc);
        int lin = -1;
        for (int it : r.rep.linear_iterations) lin = std::max(lin, it);
        std::printf("%-11s sliver %.0e at the %s wall: smallest fraction %.1e, Newton %d, linear %d, error %+.4f %%\n", ls,
                    frac, upper ? "upper" : "lower", r.min_fraction, r.rep.iterations, lin, 100 * r.err);
        EXPECT_LE(r.rep.iterations, 2);
        EXPECT_LE(lin, 150);
        EXPECT_LT(std::abs(r.err), 0.025);
      }
}

TEST(CutSmallCuts, GhostPenaltyBoundsTheConditionNumber) {
  auto cond = [](double offset, double gu, double gp) {
    SlotCase sc;
    sc.offset = offset;
    sc.length = 2;
    sc.cp.ghost_penalty_velocity = gu;
    sc.cp.ghost_penalty_pressure = gp;
    return test::solve_slot(sc, true).cond;
  };
  const CouplingParameters def;
  const double ref = cond(0.5, def.ghost_penalty_velocity, def.ghost_penalty_pressure);
  const double ref0 = cond(0.5, 0, 0);
  std::printf("condition number of the free block (8 across, 2 x 13 cells):\n  fraction   ghost penalty   none\n");
  std::printf("  0.5        %.3e       %.3e\n", ref, ref0);
  for (double f : {1e-2, 1e-4, 1e-6}) {
    const double c = cond(f, def.ghost_penalty_velocity, def.ghost_penalty_pressure), c0 = cond(f, 0, 0);
    std::printf("  %.0e      %.3e       %.3e\n", f, c, c0);
    EXPECT_LT(c, 20 * ref) << "fraction " << f;
    if (f <= 1e-4) EXPECT_GT(c0, 1e3 * ref0) << "without the ghost penalty the sliver should show";
  }
}
TEST(CutSmallCuts, ThinChannelLimit) {
  // The documented limit (docs/fluid.md "Cut cells"): a Q1 velocity cannot vanish on two walls inside
  // one cell, so a slot of few cells across closes partly: the error falls like h^2 from ~2 cells on.
  double prev = 1e9;
  for (int n : {1, 2, 3, 4, 6}) {
    double worst = 0;
    for (double off : {0.0, 0.25, 0.5}) {
      SlotCase sc;
      sc.across = n;
      sc.offset = off;
      worst = std::max(worst, std::abs(test::solve_slot(sc).err));
    }
    std::printf("%d cells across: largest flow-rate error over offsets 0, 0.25, 0.5: %.2f %%\n", n, 100 * worst);
    EXPECT_LT(worst, prev);
    prev = worst;
  }
}
