// The rough3 scene's network (reynolds/rough3_network): with constant vertical apertures per plane
// it is three channels in series/parallel, exact for P1: the branches (in-plane length XI/cos t,
// normal aperture a cos t) from p = DP at x = 0 to the junction, the main one (LX - XI) to p = 0.
#include <gtest/gtest.h>

#include <cmath>

#include "base/error.hpp"
#include "reynolds/hydraulic_aperture.hpp"
#include "reynolds/reynolds_solver.hpp"
#include "reynolds/rough3_network.hpp"

using namespace fracfsi;

namespace {

rough::Heightfield constant(double a) {
  rough::Heightfield h;
  h.nx = 41, h.ny = 21, h.dx = 0.1 / 40, h.dy = 0.05 / 20;
  h.z.assign(size_t(h.nx * h.ny), a);
  h.source = "grid";
  return h;
}

}  // namespace

TEST(ReynoldsRough3Network, ThreeConstantPlanesMatchTheChannelNetwork) {
  Rough3NetworkParams p;
  p.lx = 0.08, p.ly = 0.04, p.lz = 0.04, p.angle_upper = 15, p.angle_lower = 25;
  const double am = 4e-4, au = 3e-4, al = 2e-4, mu = 1e-3, dp = 100;
  const FractureSurface s = rough3_network(p, {constant(am), constant(au), constant(al)});
  const double xi = 0.4 * p.lx, pi = 3.14159265358979323846;
  ReynoldsParameters prm;
  ReynoldsBoundaryConditions bc;
  bc.pressure = {{"left", dp}, {"right", 0.0}};
  bc.no_flow = {"front", "back"};
  const ReynoldsSolution sol = solve_reynolds(s, prm, bc, "rough3");
  auto c = [&](double a, double len) { return a * a * a * p.ly / (12 * mu * len); };
  const double tu = p.angle_upper * pi / 180, tl = p.angle_lower * pi / 180;
  const double cu = c(au * std::cos(tu), xi / std::cos(tu)), cl = c(al * std::cos(tl), xi / std::cos(tl)),
               cm = c(am, p.lx - xi);
  const double pj = (cu + cl) * dp / (cu + cl + cm), q = cm * pj;
  EXPECT_NEAR(sol.flow_rate.at("right") / q, 1.0, 1e-10);
  EXPECT_NEAR(sol.flow_rate.at("left") / q, -1.0, 1e-10);
  Index on_line = 0;
  for (Index i = 0; i < s.mesh.num_points(); ++i)
    if (std::abs(s.mesh.points(i, 0) - xi) < 1e-12) {
      ++on_line;
      EXPECT_NEAR(sol.pressure[i], pj, 1e-10 * dp);
      EXPECT_NEAR(s.mesh.points(i, 2), p.lz / 2, 1e-15);
    }
  EXPECT_EQ(on_line, 17);  // one junction line (0.04 / 0.0025 + 1 nodes), shared by the three planes
  const HydraulicAperture h = hydraulic_aperture(s, prm, bc, sol);
  EXPECT_NEAR(h.width, 2 * p.ly, 1e-12);  // both branches' inlets
  const double dz = xi * (std::tan(tu) - std::tan(tl)) / 2;  // the inlet's centroid: between the branch ends
  EXPECT_NEAR(h.length, std::hypot(p.lx, dz), 1e-12);
}

TEST(ReynoldsRough3Network, BoxOutsideTheGridsOrBranchesOutsideTheBoxAreErrors) {
  Rough3NetworkParams p;
  p.lx = 0.2, p.ly = 0.04, p.lz = 0.04;  // longer than the 0.1 m grids
  EXPECT_THROW(rough3_network(p, {constant(1e-4), constant(1e-4), constant(1e-4)}), InputError);
  p.lx = 0.08, p.lz = 0.005, p.angle_upper = 60;  // the upper branch leaves the box
  EXPECT_THROW(rough3_network(p, {constant(1e-4), constant(1e-4), constant(1e-4)}), InputError);
}
