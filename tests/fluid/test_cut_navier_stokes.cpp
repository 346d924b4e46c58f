// Cut cells, Navier-Stokes (issue 18, docs/fluid.md "Cut cells"): the slot at moderate Reynolds
// numbers (still Poiseuille: the convective term vanishes), and with a cross flow V through both
// walls (injection at the lower, suction at the upper: the asymptotic suction profile, exact,
// cut_slot_case.hpp), where the fluid enters through the lower wall: Nitsche's inflow term and the
// moving-wall data g = (0, V) from the solid velocity (WallPoint::bary) are exercised.
#include <gtest/gtest.h>

#include <cstdio>

#include "cut_slot_case.hpp"

using namespace fracfsi;
using test::SlotCase;
using test::SlotResult;

TEST(CutNavierStokes, PoiseuilleAtModerateReynolds) {
  for (double rho : {1.0, 20.0, 80.0}) {  // Re = rho U_max gap / mu = rho / 8
    for (int n : {8, 16}) {
      SlotCase sc;
      sc.stokes = false;
      sc.rho = rho;
      sc.across = n;
      sc.offset = 0.37;
      const SlotResult r = test::solve_slot(sc);
      std::printf("Re %5.2f, %2d across: flow-rate error %+.4f %%, %d Newton iterations\n", rho / 8, n, 100 * r.err,
                  r.rep.iterations);
      EXPECT_LT(std::abs(r.err), n == 8 ? 0.025 : 0.007);
      EXPECT_LE(r.rep.iterations, 8);
    }
  }
}

TEST(CutNavierStokes, SuctionProfileThroughMovingWalls) {
  std::vector<double> hs, es;
  for (int n : {8, 16, 32}) {
    SlotCase sc;
    sc.stokes = false;
    sc.rho = 10;
    sc.cross_velocity = 0.5;  // wall Reynolds number rho V gap / mu = 5
    sc.across = n;
    sc.offset = 0.37;
    const SlotResult r = test::solve_slot(sc);
    std::printf("suction profile, wall Re 5, %2d across: Q = %.6f (exact %.6f), error %+.4f %%, %d Newton iterations\n", n,
                r.q, r.q_exact, 100 * r.err, r.rep.iterations);
    hs.push_back(1.0 / n), es.push_back(std::abs(r.err));
    EXPECT_LT(std::abs(r.err), n == 8 ? 0.025 : 0.007);
  }
  const double rate = test::slope(hs, es);
  std::printf("  observed order %.2f\n", rate);
  EXPECT_GE(rate, 1.5);
}
