// Cut cells (issue 18, docs/fluid.md "Cut cells"): plane Poiseuille flow in a slot whose two walls
// fall between the grid lines of a uniform quad box (exact cut data: cut_fixture.hpp), driven by a
// body force G along the slot with do-nothing ends (the exact solution u = G/(2 mu) s (gap - s),
// p = 0 satisfies them): the flow rate against the cubic law Q = G gap^3 / (12 mu) per unit width,
// for 20 offsets of the walls across one cell, under refinement, tilted, and at moderate Re.
#include <gtest/gtest.h>

#include <cstdio>
#include <iomanip>
#include <iostream>

#include "cut_fixture.hpp"
#include "fluid/cut_quadrature.hpp"
#include "fluid_test_util.hpp"

using namespace fracfsi;

namespace {

constexpr double kGap = 1.0, kMu = 1.0, kG = 1.0;

struct SlotCase {
  int across = 8;        // cells across the gap
  double offset = 0.3;   // lower wall at offset * h above a grid line
  double angle = 0;      // tilt (radians)
  double rho = 1;
  bool stokes = true;
  int length = 4;        // cells along x (tilted: more)
  CouplingParameters cp = [] {
    CouplingParameters c;
    c.kind = CouplingKind::Cut;
    return c;
  }();
};

struct SlotResult {
  double q = 0, q_exact = 0, err = 0;  // flow rate, exact, relative error
  Eigen::Vector3d force_lower, force_upper;
  double force_expected = 0;           // G * gap * L per wall, along the slot
  NonlinearReport rep;
  Index cut_cells = 0;
  double min_fraction = 1;
};

SlotResult solve_slot(const SlotCase& sc) {
  const double h = kGap / sc.across;
  const double tilt_rise = std::abs(std::tan(sc.angle)) * sc.length * h;
  const int below = 2 + int(std::ceil(tilt_rise / h)), above = 3 + int(std::ceil(tilt_rise / h));
  const Mesh m = test::box2(sc.length * h, (sc.across + below + above) * h, sc.length, sc.across + below + above, false,
                            0, -below * h);
  const double a = sc.offset * h, x_mid = 0.5 * sc.length * h;
  const auto walls = test::slot_walls(a, a + kGap / std::cos(sc.angle), sc.angle, x_mid);
  CutInput in;
  in.cells = test::half_space_cut_cells(m, walls);
  const Eigen::Vector3d t(std::cos(sc.angle), std::sin(sc.angle), 0);
  FluidParameters prm;
  prm.density = sc.rho;
  prm.viscosity = kMu;
  prm.stokes = sc.stokes;
  prm.body_force = [t](const Eigen::Vector3d&, double) -> Eigen::Vector3d { return kG * t; };
  FluidBoundaryConditions bc;  // every side do-nothing
  FluidSolver s(m, prm, bc, sc.cp);
  SlotResult r;
  for (CutState st : in.cells.state) r.cut_cells += st == CutState::Cut;
  for (size_t k = 0; k < in.cells.state.size(); ++k)
    if (in.cells.state[k] == CutState::Cut) r.min_fraction = std::min(r.min_fraction, in.cells.fluid_fraction[k]);
  s.set_cut(std::move(in));
  s.setup();
  r.rep = s.solve_steady();
  EXPECT_TRUE(r.rep.converged);
  // Flow rate: int_F v . t over the middle half (x) of the slot divided by its length along t.
  std::vector<char> mask(size_t(m.num_cells()), 0);
  const CellBlock& cb = m.cell_block();
  double x0 = 1e300, x1 = -1e300;
  for (Index c = 0; c < cb.size(); ++c) {
    const Eigen::Vector3d ctr = vertex_centroid(cell_coordinates(m, cb, c));
    const double L = sc.length * h;
    if (sc.angle == 0 || (ctr.x() > 0.25 * L && ctr.x() < 0.75 * L)) {
      mask[size_t(c)] = 1;
      x0 = std::min(x0, ctr.x() - 0.5 * h), x1 = std::max(x1, ctr.x() + 0.5 * h);
    }
  }
  const Eigen::Vector3d I = fluid_velocity_integral(m, *s.cut_cells(), s.velocity(), 3, mask);
  r.q = I.dot(t) / ((x1 - x0) / std::cos(sc.angle));
  r.q_exact = kG * kGap * kGap * kGap / (12 * kMu);
  r.err = (r.q - r.q_exact) / r.q_exact;
  const auto F = s.solid_region_forces();
  r.force_lower = F.at("lower"), r.force_upper = F.at("upper");
  r.force_expected = kG * kGap * sc.length * h / std::cos(sc.angle) / 2;
  return r;
}

}  // namespace

TEST(CutSlot, Explore) {
  for (int n : {8, 16}) {
    for (int k = 0; k < 20; ++k) {
      SlotCase sc;
      sc.across = n;
      sc.offset = k / 20.0;
      const SlotResult r = solve_slot(sc);
      std::printf("n %d offset %.2f err %+.4f %% it %d  F %.4f %.4f (exp %.4f) cut %ld minfrac %.3g\n", n, sc.offset,
                  100 * r.err, r.rep.iterations, r.force_lower.x(), r.force_upper.x(), r.force_expected,
                  long(r.cut_cells), r.min_fraction);
    }
  }
}
