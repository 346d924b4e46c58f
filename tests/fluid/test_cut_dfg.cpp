// DFG 2D-1 (Schaefer & Turek 1996, Re 20) with --coupling cut: a structured quad box, the cylinder as
// a triangulated polygonal disc (cut cells by compute_cut_cells), the drag and lift coefficients
// from the Nitsche-flux force (reference cD = 5.57953523384, cL = 0.010618948146).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fluid_test_util.hpp"
#include "transfer/cut_cells.hpp"

using namespace fracfsi;

namespace {

Mesh polygon_disc(Eigen::Vector3d c, double r, int n) {
  Mesh m;
  m.dim = 2;
  m.points = Points::Zero(n + 1, 3);
  m.points.row(0) = c.transpose();
  for (int k = 0; k < n; ++k)
    m.points.row(k + 1) << c.x() + r * std::cos(2 * M_PI * k / n), c.y() + r * std::sin(2 * M_PI * k / n), 0;
  CellBlock t;
  t.type = CellType::Triangle;
  t.conn.resize(n, 3);
  std::vector<Index> ids;
  for (int k = 0; k < n; ++k) t.conn.row(k) << 0, 1 + k, 1 + (k + 1) % n, ids.push_back(k);
  m.cells.push_back(t);
  m.regions["cylinder"] = ids;
  return m;
}

}  // namespace

// About 40 s of CPU (22 Newton steps, 36 k nodes): not in the suite; run it with
//   build/tests/fluid_test_cut_dfg --gtest_also_run_disabled_tests
TEST(CutDfg, DISABLED_Dfg2D1) {
  const double D = 0.1, H = 0.41, Lx = 2.2;
  const int per_d = 20;
  const double h = D / per_d;
  const Mesh m = test::box2(Lx, H, int(std::lround(Lx / h)), int(std::lround(H / h)));
  const Mesh disc = polygon_disc({0.2, 0.2, 0}, D / 2, 256);
  CutInput in;
  in.cells = compute_cut_cells(m, disc);
  FluidParameters prm;
  prm.density = 1;
  prm.viscosity = 1e-3;
  FluidBoundaryConditions bc;
  bc.no_slip = {"bottom", "top"};
  bc.parabolic_inflow = {{"left", 0.3}};
  CouplingParameters cp;
  cp.kind = CouplingKind::Cut;
  FluidSolver s(m, prm, bc, cp);
  s.set_cut(std::move(in));
  s.setup();
  const NonlinearReport rep = s.solve_steady();
  ASSERT_TRUE(rep.converged);
  const Eigen::Vector3d F = s.solid_region_forces().at("cylinder");
  const double Um = 0.2, scale = 2 / (prm.density * Um * Um * D);
  const double cd = F.x() * scale, cl = F.y() * scale;
  std::printf("DFG 2D-1, D/h = %d: cD = %.5f (ref 5.57954, %+.3f %%), cL = %.5f (ref 0.010619), %d Newton iterations\n",
              per_d, cd, 100 * (cd / 5.57953523384 - 1), cl, rep.iterations);
  EXPECT_NEAR(cd, 5.57953523384, 0.01 * 5.57953523384);
}
