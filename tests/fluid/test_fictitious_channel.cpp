// Fictitious domain: the plane Poiseuille channel formed by two rigid plates (P1 triangle meshes,
// at rest) immersed in the unit box of Q1 cells, coupled through T_fsi = D^-1 B
// (assemble_volume_transfer) by eq_coupling_weak on the nodes with T_fsi 1 > t (eq_indicator).
// Pressure drop 1 Pa left -> right; cubic law Q = w^3 dp / (12 mu L).
#include <gtest/gtest.h>

#include <iomanip>
#include <iostream>

#include "fluid/diagnostics.hpp"
#include "fluid_test_util.hpp"
#include "transfer/transfer.hpp"

using namespace fracfsi;

namespace {

struct FdResult {
  double q = 0, q_exact = 0;
  std::map<std::string, Eigen::Vector3d> forces;
  double violation = 0;
  int iterations = 0, uzawa = 0;
  size_t indicated = 0;
};

// Plates [0,1] x [0, a] and [0,1] x [b, 1]; fluid n x n; solid 24 x 6 triangles per plate.
FdResult run(int n, double a, double b, CouplingKind kind, double eps = 1e-4, double mu = 1, double rho = 1,
             bool simplex_fluid = false) {
  const Mesh fluid = test::box2(1, 1, n, n, simplex_fluid);
  const Mesh solid = test::merge({test::box2(1, a, 24, 6, true), test::box2(1, 1 - b, 24, 6, true, 0, b)},
                                 {"bottom_plate", "top_plate"});
  FsiCouplingInput in;
  in.solid = &solid;
  in.transfer = assemble_volume_transfer(solid, fluid, {});
  in.regions = solid.regions;
  FluidParameters prm;
  prm.density = rho;
  prm.viscosity = mu;
  FluidBoundaryConditions bc;
  bc.no_slip = {"bottom", "top"};
  bc.pressure = {{"left", 1.0}, {"right", 0.0}};
  FluidSolver s(fluid, prm, bc, {kind, eps});
  s.set_coupling(in);
  s.setup();
  const NonlinearReport rep = s.solve_steady();
  EXPECT_TRUE(rep.converged);
  FdResult r;
  const double w = b - a;
  r.q_exact = w * w * w / (12 * mu);
  r.q = plane_flow_rate(fluid, s.velocity(), {"mid", Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(1, 0, 0)});
  r.forces = s.solid_region_forces();
  r.violation = rep.constraint_violation;
  r.iterations = rep.iterations;
  r.uzawa = rep.uzawa_updates;
  r.indicated = s.coupling()->nodes.size();
  return r;
}

double err(const FdResult& r) { return (r.q - r.q_exact) / r.q_exact; }

}  // namespace

TEST(FictitiousChannel, AlignedPlatesMatchTheCubicLawAndConverge) {
  std::vector<double> hs, es;
  std::cout << "immersed plates, walls on fluid grid lines (w = 0.5):\n";
  for (int n : {20, 40, 80}) {
    FdResult r = run(n, 0.25, 0.75, CouplingKind::Augmented);
    hs.push_back(1.0 / n);
    es.push_back(std::abs(err(r)));
    std::cout << "  " << std::setw(2) << n * 0.5 << " cells across: Q error " << std::fixed << std::setprecision(3)
              << 100 * err(r) << " %, F_x bottom/top plate = " << std::setprecision(4) << r.forces["bottom_plate"].x()
              << " / " << r.forces["top_plate"].x() << " N, " << r.iterations << " it, " << r.uzawa << " Uzawa, "
              << r.indicated << " coupled nodes\n";
    EXPECT_LT(std::abs(err(r)), 0.03);
    // Momentum balance: the plates carry the whole 1 Pa x 1 m drop (shear + the inlet traction on their ends).
    EXPECT_NEAR(r.forces["bottom_plate"].x() + r.forces["top_plate"].x(), 1.0, 0.01);
    EXPECT_NEAR(r.forces["bottom_plate"].x(), r.forces["top_plate"].x(), 1e-6);
  }
  const double rate = test::slope(hs, es);
  std::cout << "  flow-rate error rate = " << std::setprecision(2) << rate << "\n";
  EXPECT_GT(rate, 1.5);
}

TEST(FictitiousChannel, UnalignedPlatesConverge) {
  std::vector<double> hs, es;
  std::cout << "immersed plates, walls between grid lines (w = 0.54, plate edges at 4.6, 9.2, 18.4 cells):\n";
  for (int n : {20, 40, 80}) {
    const FdResult r = run(n, 0.23, 0.77, CouplingKind::Augmented);
    hs.push_back(1.0 / n);
    es.push_back(std::abs(err(r)));
    std::cout << "  " << std::setw(4) << std::setprecision(1) << n * 0.54 << " cells across: Q error "
              << std::setprecision(3) << 100 * err(r) << " %\n";
  }
  std::cout << "  flow-rate error rate = " << std::setprecision(2) << test::slope(hs, es) << "\n";
  EXPECT_LT(es.back(), es.front());
  EXPECT_LT(es.back(), 0.10);
}

TEST(FictitiousChannel, CouplingVariantsAgree) {
  const FdResult m = run(20, 0.25, 0.75, CouplingKind::Multiplier);
  const FdResult a = run(20, 0.25, 0.75, CouplingKind::Augmented, 1e-2);
  const FdResult p = run(20, 0.25, 0.75, CouplingKind::Penalty, 1e-8);
  std::cout << "coupling variants, 10 cells across: Q error multiplier " << std::setprecision(4) << 100 * err(m)
            << " %, augmented(eps 1e-2, " << a.uzawa << " Uzawa updates) " << 100 * err(a) << " %, penalty(1e-8) "
            << 100 * err(p) << " %\n";
  EXPECT_NEAR(a.q, m.q, 1e-8 * m.q_exact);
  EXPECT_NEAR(p.q, m.q, 1e-5 * m.q_exact);
  EXPECT_NEAR(a.forces.at("bottom_plate").x(), m.forces.at("bottom_plate").x(), 1e-6);
  EXPECT_NEAR(p.forces.at("bottom_plate").x(), m.forces.at("bottom_plate").x(), 1e-4);
}

TEST(FictitiousChannel, PenaltyExtremes) {
  std::cout << "relative penalty sweep (coupling penalty), 10 cells across:\n";
  const FdResult m = run(20, 0.25, 0.75, CouplingKind::Multiplier);
  for (double eps : {1e-2, 1e-4, 1e-6, 1e-8, 1e-10, 1e-12}) {
    FdResult p = run(20, 0.25, 0.75, CouplingKind::Penalty, eps);
    std::cout << "  eps = " << std::scientific << std::setprecision(0) << eps << ": Q error " << std::fixed
              << std::setprecision(4) << 100 * err(p) << " %, slip on the solid " << std::scientific
              << std::setprecision(2) << p.violation << ", F_x " << std::fixed << std::setprecision(4)
              << p.forces["bottom_plate"].x() + p.forces["top_plate"].x() << " N, " << p.iterations << " it\n";
    EXPECT_LT(p.violation, 10 * eps);
    EXPECT_NEAR(p.q, m.q, std::max(3 * eps, 1e-7) * m.q_exact);
  }
}
