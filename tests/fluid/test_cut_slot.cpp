// Cut cells (issue 18, docs/fluid.md "Cut cells"): Stokes flow in a slot whose walls fall between
// the grid lines (cut_slot_case.hpp): the flow rate against the cubic law for 20 offsets of the
// walls across one cell at 8 and 16 cells across (within 2.5 % and 0.7 %, smooth in the offset),
// the observed order under refinement, walls tilted by 3 and 4 degrees, and the residual-based force
// on each wall against the force balance G gap L / 2.
#include <gtest/gtest.h>

#include <cstdio>

#include "cut_slot_case.hpp"

using namespace fracfsi;
using test::SlotCase;
using test::SlotResult;

TEST(CutSlot, TwentyOffsetsWithinTheCubicLaw) {
  std::printf("slot, Stokes, walls at offset s h above a grid line (cubic-law error of the flow rate):\n");
  test::offset_sweep(SlotCase());
}

TEST(CutSlot, SecondOrderUnderRefinement) {
  std::vector<double> hs, es;
  std::printf("slot, Stokes, offset 0.37 h, uniform refinement:\n");
  for (int n : {8, 16, 32, 64}) {
    SlotCase sc;
    sc.across = n;
    sc.offset = 0.37;
    const SlotResult r = test::solve_slot(sc);
    std::printf("  %2d across: flow-rate error %+.4e  (%ld cut cells, %ld of %ld nodes active)\n", n, r.err,
                long(r.cut_cells), long(r.active_nodes), long(r.nodes));
    hs.push_back(1.0 / n), es.push_back(std::abs(r.err));
  }
  const double rate = test::slope(hs, es);
  std::printf("  observed order %.2f\n", rate);
  EXPECT_GE(rate, 1.5);
}

TEST(CutSlot, TiltedWalls) {
  std::printf("slot, Stokes, walls tilted (middle half measured):\n");
  for (double deg : {3.0, 4.0})
    for (int n : {8, 16})
      for (double off : {0.0, 0.3, 0.7}) {
        SlotCase sc;
        sc.across = n;
        sc.offset = off;
        sc.angle = deg * M_PI / 180;
        sc.length = 4 * n;
        const SlotResult r = test::solve_slot(sc);
        std::printf("  %.0f deg, %2d across, offset %.1f: error %+.4f %%, smallest cut fraction %.2e\n", deg, n, off,
                    100 * r.err, r.min_fraction);
        EXPECT_LT(std::abs(r.err), n == 8 ? 0.025 : 0.007);
      }
}

TEST(CutSlot, WallForceBalancesTheBodyForce) {
  // int_F G = forces on the two walls; by symmetry G gap L / 2 each, along the slot.
  for (double off : {0.0, 0.37, 0.95}) {
    SlotCase sc;
    sc.offset = off;
    const SlotResult r = test::solve_slot(sc);
    std::printf("offset %.2f: F_lower = (%.6f, %.2e), F_upper = (%.6f, %.2e), expected %.6f\n", off, r.force_lower.x(),
                r.force_lower.y(), r.force_upper.x(), r.force_upper.y(), r.force_expected);
    EXPECT_NEAR(r.force_lower.x(), r.force_expected, 1e-3 * r.force_expected);
    EXPECT_NEAR(r.force_upper.x(), r.force_expected, 1e-3 * r.force_expected);
    EXPECT_NEAR(r.force_lower.y() + r.force_upper.y(), 0, 1e-6 * r.force_expected);
  }
}
