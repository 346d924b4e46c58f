// Cut cells from the geometry kernel (transfer/cut_cells.cpp, compute_cut_cells) against rock slabs
// meshed with triangles / tetrahedra that do not match the fluid mesh (issue 18): the slot's flow rate
// equals the exact fixture's (cut_fixture.hpp) to round-off in 2D (both rules are exact for the Stokes
// integrands on affine cells), tilted slabs meet the cubic-law tolerances, and the 3D slot between
// two tetrahedral slabs meets them at 20 offsets (8 and 16 cells across, observed order >= 1.5 at each),
// tilted by 3 and -4 degrees too. The straight slabs end
// flush with the fluid box: their end faces, which lie on the inlet and outlet, are not walls.
#include <gtest/gtest.h>

#include <cstdio>

#include "cut_slot_case.hpp"

using namespace fracfsi;
using test::SlotCase;
using test::SlotResult;

TEST(CutGeometry, SlotEqualsTheExactFixture2D) {
  for (double off : {0.0, 0.05, 0.37, 0.5, 0.95}) {
    SlotCase sc;
    sc.offset = off;
    const SlotResult fx = test::solve_slot(sc);
    sc.geometry = true;
    const SlotResult g = test::solve_slot(sc);
    std::printf("2D offset %.2f: error %+.6f %% (geometry) vs %+.6f %% (fixture); F_lower %.6f vs %.6f\n", off,
                100 * g.err, 100 * fx.err, g.force_lower.x(), fx.force_lower.x());
    EXPECT_NEAR(g.q, fx.q, 1e-9 * fx.q);
    EXPECT_NEAR(g.force_lower.x(), fx.force_lower.x(), 1e-8 * fx.force_expected);
  }
}

TEST(CutGeometry, PressureDrivenSlot) {
  // The slabs reach the inlet and outlet: the traction -p n acts on the fluid part of the end facets
  // only (cut_boundary.hpp): the flow rate meets the cubic law, inlet and outlet balance to
  // round-off (3D: free-slip front and back, where the linear pressure breaks do-nothing).
  for (int dim : {2, 3})
    for (double off : {0.0, 0.37, 0.8}) {
      SlotCase sc;
      sc.dim = dim;
      sc.geometry = true;
      sc.pressure_driven = true;
      sc.offset = off;
      sc.length = dim == 2 ? 8 : 2;
      const SlotResult r = test::solve_slot(sc);
      const double area = dim == 3 ? sc.length / 8.0 : 1.0;
      const double err_right = (r.q_right / area - r.q_exact) / r.q_exact;
      std::printf("%dD pressure-driven, offset %.2f: error %+.4f %% (mean over the slot), %+.4f %% (outlet), "
                  "Q_left + Q_right %.1e\n", dim, off, 100 * r.err, 100 * err_right, r.q_left + r.q_right);
      EXPECT_LT(std::abs(r.err), 0.025);
      EXPECT_LT(std::abs(err_right), 0.025);
      EXPECT_NEAR(r.q_left, -r.q_right, 1e-9 * r.q_right);  // discrete mass balance over the fluid part
    }
}

namespace {

// Slabs tilted by 3 and -4 degrees at 8 and 16 cells across against the cubic-law tolerances; in 3D the
// 2D case extruded along z (two cells, do-nothing front and back: the flow is the 2D one), cut by the 3D
// kernel (hexahedra against tetrahedral slabs).
void tilted_slabs(int dim) {
  for (double deg : {3.0, -4.0})
    for (int n : {8, 16}) {
      SlotCase sc;
      sc.dim = dim;
      sc.depth = 2;
      sc.geometry = true;
      sc.angle = deg * M_PI / 180;
      sc.across = n;
      sc.length = 4 * n;
      sc.offset = 0.3;
      const SlotResult r = test::solve_slot(sc);
      std::printf("%dD tilted %+.0f deg, %2d across: error %+.4f %% (%ld nodes, %ld unknowns)\n", dim, deg, n,
                  100 * r.err, long(r.nodes), long(r.unknowns));
      EXPECT_LT(std::abs(r.err), n == 8 ? 0.025 : 0.007);
    }
}

}  // namespace

TEST(CutGeometry, TiltedSlabs2D) { tilted_slabs(2); }

TEST(CutGeometry, TiltedSlabs3D) { tilted_slabs(3); }

TEST(CutGeometry, Slot3DTwentyOffsets) {
  std::printf("3D slot (hexes, tetrahedral slabs), Stokes:\n");
  SlotCase sc;
  sc.dim = 3;
  sc.geometry = true;
  sc.length = 1;
  test::offset_sweep(sc);
}
