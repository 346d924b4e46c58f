// experimental: sliver traction sweep
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cstdio>

#include "cut_slot_case.hpp"
#include "fluid/cut_force.hpp"

using namespace fracfsi;

namespace {

struct SliverForce {
  double t_err = 0, f_err = 0, q_err = 0, lam_min = 0;
};

SliverForce sliver(double theta, double gu, double gn, int across = 8) {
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
  if (gu == 0) cp.ghost_penalty_pressure = 0;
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
  // nodal: the lower slab's top face nodes (y = a)
  for (Index p = 0; p < slabs.num_points(); ++p) {
    if (std::abs(slabs.points(p, 1) - a) > 1e-12) continue;
    const double x = slabs.points(p, 0);
    const double trib = (x < 1e-12 || x > L - 1e-12) ? L / 10 : L / 5;
    r.f_err = std::max(r.f_err, (cf.nodal.row(p) - Eigen::RowVector2d(tau * trib, 0)).norm() / (tau * L / 5));
  }
  // pointwise traction at the lower wall's points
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
  r.q_err = 0;
  // smallest eigenvalue of the velocity block (Stokes: symmetric)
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

TEST(CutSliverForce, Sweep) {
  for (auto [gu, gn] : std::vector<std::pair<double, double>>{{0.01, 20}}) {
    std::printf("gamma_u %g gamma_N %g\n", gu, gn);
    for (double th : {0.0, 1e-9, 1e-6, 1e-3, 0.01, 0.03, 0.05, 0.09, 0.11, 0.2, 0.5}) {
      const SliverForce r = sliver(th, gu, gn);
      std::printf("  theta %.0e: traction err %.3e  nodal err %.3e  lambda_min %.3e\n", th, r.t_err, r.f_err, r.lam_min);
    }
  }
}
