// The wall force on sliver cuts (docs/fsi.md "Cut mode", lib/fluid/cut_force.hpp WallCell): the slot
// of cut_slot_case.hpp (Poiseuille flow, Stokes, body force; exact wall shear tau = G gap / 2, p = 0)
// with the lower wall a fraction theta of a cell below a grid line, so that the cells above it are
// slivers of fluid fraction theta; the slabs are a simplex mesh (compute_cut_cells) and the force is
// cut_solid_force's, on the slab's nodes. Default settings (gamma_u = 0.01, gamma_N = 20).
// Asserted for theta = 1e-6 ... 0.5: the velocity block of the Jacobian is positive definite (its
// smallest eigenvalue > 0: the symmetric Nitsche form is coercive on the sliver), the traction at the
// wall points within 5 % of tau and the nodal forces within 2.5 % of tau times their tributary length.
// Before the slivers took their normal flux from a neighbour: the smallest eigenvalue was negative
// below theta = 0.04 (-8.5e-3 at 0.03, -3.2e-2 at 1e-6), and the traction error 7.0e-2 at 0.03 (next
// to the fraction where the form is singular).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cstdio>

#include "cut_slot_case.hpp"
#include "fluid/cut_force.hpp"

using namespace fracfsi;

namespace {

struct SliverForce {
  double t_err = 0, f_err = 0, lam_min = 0;  // traction and nodal force errors / tau, velocity block's
};

SliverForce sliver(double theta, double gu, double gn) {
  const int across = 8;
  const int length = 4, below = 2, above = 3, ny = across + below + above;
  const double h = test::kSlotGap / across, L = length * h;
  const Mesh m = test::box2(L, ny * h, length, ny, false, 0, -below * h);
  const double a = (1 - theta) * h, b = a + test::kSlotGap;
  const Mesh slabs = test::slot_slabs(2, a, b, 0, 0, L, 0.5 * L, (ny + 2) * h, 1);
  CutInput in;
  in.cells = compute_cut_cells(m, slabs);
  in.solid = &slabs;
  FluidParameters prm;
  prm.viscosity = test::kSlotMu;
  prm.stokes = true;
  prm.body_force = [](const Eigen::Vector3d&, double) -> Eigen::Vector3d { return Eigen::Vector3d(test::kSlotG, 0, 0); };
  CouplingParameters cp;
  cp.kind = CouplingKind::Cut;
  cp.ghost_penalty_velocity = gu;
  cp.nitsche_penalty = gn;
  FluidSolver s(m, prm, FluidBoundaryConditions{}, cp);
  s.set_cut(std::move(in));
  s.setup();
  EXPECT_TRUE(s.solve_steady().converged);
  const double tau = test::kSlotG * test::kSlotGap / 2;
  NitscheSettings ns;
  ns.mu = prm.viscosity, ns.stokes = true, ns.gamma = gn;
  const CutForce cf = cut_solid_force(m, *s.cut_cells(), s.velocity(), s.pressure(), slabs, {}, ns);
  SliverForce r;
  // Nodal: the lower slab's nodes on its top face (y = a), exact tau times the tributary length.
  for (Index p = 0; p < slabs.num_points(); ++p) {
    if (std::abs(slabs.points(p, 1) - a) > 1e-12) continue;
    const double x = slabs.points(p, 0);
    const double trib = (x < 1e-12 || x > L - 1e-12) ? L / 10 : L / 5;
    r.f_err = std::max(r.f_err, (cf.nodal.row(p) - Eigen::RowVector2d(tau * trib, 0)).norm() / (tau * L / 5));
  }
  // Traction at the lower wall's points.
  const CutCells& cc = *s.cut_cells();
  const Eigen::MatrixXd v = s.velocity();
  const Eigen::VectorXd p = s.pressure();
  auto state = [&](const CellBlock& blk, Index row) {
    NsElementState st;
    st.v.resize(4, 2), st.p.resize(4);
    for (int k = 0; k < 4; ++k) st.v.row(k) = v.row(blk.conn(row, k)).head(2), st.p[k] = p[blk.conn(row, k)];
    return st;
  };
  const Eigen::MatrixXd g0 = Eigen::MatrixXd::Zero(Index(cc.wall.size()), 3);
  for_each_cut_wall_cell(m, cc, [&](const WallCell& wc) {
    const NsElementState fst = wc.split() ? state(*wc.flux_block, wc.flux_row) : NsElementState{};
    const Eigen::MatrixXd t = wall_cell_traction(wc, cc, g0, ns, state(*wc.block, wc.row), &fst);
    for (Index q = 0; q < wc.w1 - wc.w0; ++q)
      if (std::abs(cc.wall[size_t(wc.w0 + q)].x.y() - a) < 1e-12)
        r.t_err = std::max(r.t_err, (t.row(q).head(2) - Eigen::RowVector2d(tau, 0)).norm() / tau);
  });
  // Smallest eigenvalue of the velocity block's symmetric part (dofs a * 3 + i, i < 2).
  const SparseMatrix J = s.condensed_jacobian();
  std::vector<Index> vel;
  for (Index i = 0; i < J.rows(); ++i)
    if (i % 3 < 2) vel.push_back(i);
  Eigen::MatrixXd A = Eigen::MatrixXd(J);
  Eigen::MatrixXd Av(Index(vel.size()), Index(vel.size()));
  for (size_t i = 0; i < vel.size(); ++i)
    for (size_t j = 0; j < vel.size(); ++j) Av(Index(i), Index(j)) = A(vel[i], vel[j]);
  Eigen::MatrixXd As = 0.5 * (Av + Av.transpose());
  r.lam_min = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(As, Eigen::EigenvaluesOnly).eigenvalues()[0];
  return r;
}

}  // namespace

TEST(CutSliverForce, BoundedAsTheSliverShrinks) {
  const CouplingParameters def;
  std::printf("slot, 8 across, sliver of fraction theta at the lower wall (default cut settings):\n");
  for (double th : {0.0, 1e-6, 1e-4, 1e-3, 0.01, 0.02, 0.03, 0.035, 0.04, 0.045, 0.05, 0.07, 0.09, 0.11, 0.2, 0.5}) {
    const SliverForce r = sliver(th, def.ghost_penalty_velocity, def.nitsche_penalty);
    std::printf("  theta %-7.3g: traction error %.3e, nodal force error %.3e, smallest eigenvalue %.3e\n", th, r.t_err,
                r.f_err, r.lam_min);
    EXPECT_GT(r.lam_min, 0) << "theta " << th;
    EXPECT_LT(r.t_err, 0.05) << "theta " << th;
    EXPECT_LT(r.f_err, 0.025) << "theta " << th;
  }
}
