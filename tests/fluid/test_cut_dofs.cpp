// Cut cells, unknowns (issue 18, docs/fluid.md "Cut cells"): nodes of Solid cells only are
// inactive; a fluid pocket enclosed by rock (cells marked Fluid inside the lower slab, away from
// every inlet and outlet) is detected by reached_from (mesh/components) and pinned, so the solve
// is not singular and the slot's flow is unchanged; hanging nodes through the cut band.
#include <gtest/gtest.h>

#include <cstdio>

#include "cut_slot_case.hpp"

using namespace fracfsi;

namespace {

struct PocketRun {
  double q = 0;
  CutDofs dofs;
  std::vector<std::pair<std::string, std::string>> decisions;
};

PocketRun run(const Mesh& m, CutCells cc) {
  FluidParameters prm;
  prm.viscosity = test::kSlotMu;
  prm.density = 1;
  prm.stokes = true;
  prm.body_force = [](const Eigen::Vector3d&, double) -> Eigen::Vector3d { return {test::kSlotG, 0, 0}; };
  FluidBoundaryConditions bc;
  bc.no_slip = {"bottom"};
  CouplingParameters cp;
  cp.kind = CouplingKind::Cut;
  FluidSolver s(m, prm, bc, cp);
  CutInput in;
  in.cells = std::move(cc);
  s.set_cut(std::move(in));
  s.setup();
  EXPECT_TRUE(s.solve_steady().converged);
  PocketRun r;
  const double L = m.points.col(0).maxCoeff() - m.points.col(0).minCoeff();
  r.q = s.fluid_velocity_integral().x() / L;
  r.dofs = s.cut_dofs();
  r.decisions = s.decisions();
  return r;
}

}  // namespace

TEST(CutDofs, EnclosedPocketIsPinned) {
  const int n = 8;
  const double h = 1.0 / n;
  const Mesh m = test::box2(4 * h, (n + 5) * h, 4, n + 5, false, 0, -2 * h);
  const double a = 0.37 * h;
  CutCells cc = test::half_space_cut_cells(m, test::slot_walls(a, a + 1));
  const PocketRun plain = run(m, cc);
  // Pocket: the two middle cells of the lowest row (y in [-2h, -h]) become fluid; the row above is
  // rock, the bottom side is a wall: no inlet or outlet reaches them.
  for (Index c : {Index(1), Index(2)}) cc.state[size_t(c)] = CutState::Fluid, cc.fluid_fraction[size_t(c)] = 1;
  const PocketRun pocket = run(m, cc);
  std::printf("active nodes %ld of %ld, isolated %ld in %ld region(s); Q %.10f vs %.10f without the pocket\n",
              long(pocket.dofs.num_active), long(m.num_points()), long(pocket.dofs.num_isolated),
              long(pocket.dofs.isolated_regions), pocket.q, plain.q);
  EXPECT_EQ(plain.dofs.num_isolated, 0);
  EXPECT_EQ(pocket.dofs.num_isolated, 6);
  EXPECT_EQ(pocket.dofs.isolated_regions, 1);
  EXPECT_EQ(pocket.dofs.num_active, plain.dofs.num_active + 6);
  EXPECT_NEAR(pocket.q, plain.q, 1e-12);
  bool said = false;
  for (const auto& [what, choice] : pocket.decisions) said = said || what == "cut-off fluid";
  EXPECT_TRUE(said);
  // Inactive: every node of the two rows of rock cells below and the three above except the ones the
  // cut cells share.
  EXPECT_EQ(plain.dofs.num_active, 5 * (n + 2));
}

TEST(CutDofs, HangingNodesThroughTheCutBand) {
  // The cells of the lower half of the slot (with the lower wall's cut cells) refined once: hanging
  // nodes at y = 0.5 inside the fluid and at y = 0 under the cut cells.
  const int n = 8;
  const double h = 1.0 / n;
  const Mesh coarse = test::box2(4 * h, (n + 5) * h, 4, n + 5, false, 0, -2 * h);
  const Mesh m = test::refine_box(coarse, [&](const Eigen::Vector3d& x) { return x.y() > 0 && x.y() < 0.5; });
  const double a = 0.37 * h;
  const PocketRun r = run(m, test::half_space_cut_cells(m, test::slot_walls(a, a + 1)));
  const double qe = test::slot_exact_q(1, 0), err = (r.q - qe) / qe;
  std::printf("refined lower half, %zu hanging nodes: flow-rate error %+.4f %%\n", m.constraints.size(), 100 * err);
  EXPECT_FALSE(m.constraints.empty());
  EXPECT_LT(std::abs(err), 0.025);
}
