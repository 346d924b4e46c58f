// Contact spots and islands (docs/reynolds.md, "Contact and islands"): nodes with a <= a_min are
// impermeable and leave the system, open regions enclosed by contact are dropped.
#include <gtest/gtest.h>

#include <cmath>

#include "reynolds/reynolds_solver.hpp"
#include "reynolds_test_util.hpp"

using namespace fracfsi;

namespace {

constexpr double L = 0.04, W = 0.02, a0 = 2e-4, cx = 0.02, cy = 0.01;

double radius(double x, double y) { return std::hypot(x - cx, y - cy); }

ReynoldsSolution flow_left_to_right(const FractureSurface& s, double a_min = 0) {
  ReynoldsParameters prm;
  prm.contact_aperture = a_min;
  ReynoldsBoundaryConditions bc;
  bc.pressure = {{"left", 500.0}, {"right", 0.0}};
  bc.no_flow = {"bottom", "top"};
  return solve_reynolds(s, prm, bc, "contact");
}

}  // namespace

TEST(ReynoldsContact, ClosedSpotConservesFluxAndCarriesNone) {
  // A closed disk (a = 0) in the middle of open plates.
  const FractureSurface s = test::box_surface(40, 20, L, W, [](double x, double y) { return radius(x, y) < 0.004 ? 0.0 : a0; });
  const ReynoldsSolution sol = flow_left_to_right(s);
  const double q = sol.flow_rate.at("right");
  EXPECT_NEAR(sol.flow_rate.at("left") + q, 0.0, 1e-13 * q);  // inflow = outflow to round-off
  EXPECT_LT(sol.imbalance, 1e-13);
  EXPECT_GT(sol.contact_nodes, 0);
  const double plates = a0 * a0 * a0 * 500 * W / (12e-3 * L);
  EXPECT_GT(q, 0.5 * plates);
  EXPECT_LT(q, plates);  // the spot obstructs the flow
  const CellBlock& t = s.mesh.cell_block();
  for (Index c = 0; c < t.size(); ++c) {
    bool touches = false;
    for (int k = 0; k < 3; ++k) touches = touches || s.aperture[t.conn(c, k)] == 0;
    EXPECT_EQ(sol.open[size_t(c)], touches ? 0 : 1);
    if (touches) {
      EXPECT_EQ(sol.flux.row(c).norm(), 0.0);  // no flow through the spot
    }
  }
  for (Index i = 0; i < s.mesh.num_points(); ++i)
    if (s.aperture[i] == 0) {
      EXPECT_EQ(sol.active[size_t(i)], 0);
    }
}

TEST(ReynoldsContact, BarrierAcrossTheFractureStopsTheFlow) {
  // A contact band across the whole width: no flow at all; the pressure is the inlet's upstream and
  // the outlet's downstream of it.
  const FractureSurface s = test::box_surface(40, 20, L, W, [](double x, double) { return std::abs(x - cx) < 0.0015 ? 0.0 : a0; });
  const ReynoldsSolution sol = flow_left_to_right(s);
  EXPECT_NEAR(sol.flow_rate.at("left"), 0.0, 1e-12 * a0 * a0 * a0 * 500 / 12e-3);
  EXPECT_NEAR(sol.flow_rate.at("right"), 0.0, 1e-12 * a0 * a0 * a0 * 500 / 12e-3);
  for (Index i = 0; i < s.mesh.num_points(); ++i) {
    const double x = s.mesh.points(i, 0);
    if (x < cx - 0.002) {
      EXPECT_NEAR(sol.pressure[i], 500.0, 1e-9);
    } else if (x > cx + 0.002) {
      EXPECT_NEAR(sol.pressure[i], 0.0, 1e-9);
    }
  }
}

TEST(ReynoldsContact, EnclosedIslandIsDropped) {
  // A contact ring 3 mm < r < 5 mm encloses an open disk: without a pressure boundary its pressure
  // is undetermined (a singular system); it is dropped, and the flow is the one of the filled disk.
  const auto ring = [](double x, double y) { const double r = radius(x, y); return r > 0.003 && r < 0.005 ? 0.0 : a0; };
  const auto disk = [](double x, double y) { return radius(x, y) < 0.005 ? 0.0 : a0; };
  const FractureSurface s = test::box_surface(40, 20, L, W, ring);
  const ReynoldsSolution sol = flow_left_to_right(s);
  const ReynoldsSolution filled = flow_left_to_right(test::box_surface(40, 20, L, W, disk));
  EXPECT_EQ(sol.islands, 1);
  EXPECT_EQ(filled.islands, 0);
  Index inside = 0;
  for (Index i = 0; i < s.mesh.num_points(); ++i) {
    const double r = radius(s.mesh.points(i, 0), s.mesh.points(i, 1));
    if (r < 0.003) {
      ++inside;
      EXPECT_EQ(sol.active[size_t(i)], 0);
    }
  }
  EXPECT_EQ(sol.island_nodes, inside);
  EXPECT_EQ(sol.unknowns, filled.unknowns);
  EXPECT_NEAR(sol.flow_rate.at("right") / filled.flow_rate.at("right"), 1.0, 1e-12);
  EXPECT_LT(sol.imbalance, 1e-13);
}

TEST(ReynoldsContact, ContactApertureThresholdClosesSmallApertures) {
  // a_min above the small apertures of the disk closes it like a = 0 would.
  const FractureSurface s = test::box_surface(40, 20, L, W, [](double x, double y) { return radius(x, y) < 0.004 ? 1e-6 : a0; });
  const FractureSurface z = test::box_surface(40, 20, L, W, [](double x, double y) { return radius(x, y) < 0.004 ? 0.0 : a0; });
  const ReynoldsSolution closed = flow_left_to_right(s, 2e-6), zero = flow_left_to_right(z);
  EXPECT_EQ(closed.contact_nodes, zero.contact_nodes);
  EXPECT_NEAR(closed.flow_rate.at("right") / zero.flow_rate.at("right"), 1.0, 1e-12);
  EXPECT_EQ(flow_left_to_right(s, 0).contact_nodes, 0);
}

TEST(ReynoldsContact, AllClosedOrUnknownBoundaryIsAnError) {
  const FractureSurface closed = test::box_surface(4, 4, L, W, [](double, double) { return 0.0; });
  EXPECT_THROW(flow_left_to_right(closed), SolverError);
  const FractureSurface s = test::box_surface(4, 4, L, W, [](double, double) { return a0; });
  ReynoldsBoundaryConditions bc;
  bc.pressure = {{"inlet", 1.0}};
  EXPECT_THROW(solve_reynolds(s, {}, bc, "x"), InputError);
  EXPECT_THROW(solve_reynolds(s, {}, {}, "x"), InputError);
}
