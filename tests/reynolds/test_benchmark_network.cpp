// The benchmark scenes' channel networks (reynolds/benchmark_network): three channels of constant
// normal aperture a meeting at one junction, exact for P1 (the pressure is linear along each
// channel): c_k = a^3 D / (12 mu L_k) with L_k the channel's length along its centre line (the
// branches XI / cos t, the main channel L - XI) and D the depth (1 m in 2D: flow per unit depth;
// the width W in 3D); p_J = (c_u + c_l) P / (c_u + c_l + c_m), Q_main = c_m p_J, Q_k = c_k (P - p_J).
#include <gtest/gtest.h>

#include <cmath>

#include "base/error.hpp"
#include "reynolds/benchmark_network.hpp"
#include "reynolds/reynolds_solver.hpp"

using namespace fracfsi;

namespace {

constexpr double kPi = 3.14159265358979323846;

void check_closed_form(const BenchmarkNetworkParams& p) {
  const double mu = 1.3e-3, dp = 2.5;
  const BenchmarkNetwork net = benchmark_network(p);
  ReynoldsParameters prm;
  prm.viscosity = mu;
  ReynoldsBoundaryConditions bc;
  bc.pressure = {{"inlet", dp}, {"outlet", 0.0}};
  bc.no_flow = {"front", "back"};
  const ReynoldsSolution sol = solve_reynolds(net.surface, prm, bc, "benchmark");
  const double depth = p.dim == 2 ? 1.0 : p.width, xi = p.x_intersection, a = p.aperture;
  auto c = [&](double len) { return a * a * a * depth / (12 * mu * len); };
  const double cu = c(xi / std::cos(p.angle_upper * kPi / 180)), cl = c(xi / std::cos(p.angle_lower * kPi / 180)),
               cm = c(p.length - xi);
  const double pj = (cu + cl) * dp / (cu + cl + cm);
  const double qm = cm * pj, qu = cu * (dp - pj), ql = cl * (dp - pj);
  // the boundary flows (m^3/s through the strip; in 2D through 1 m, so per unit depth too) and the channels'
  EXPECT_NEAR(sol.flow_rate.at("outlet") / qm, 1.0, 1e-10);
  EXPECT_NEAR(-sol.flow_rate.at("inlet") / qm, 1.0, 1e-10);
  ASSERT_EQ(net.channels.size(), 3u);
  EXPECT_EQ(net.channels[0].name, "main");
  EXPECT_NEAR(channel_flow_rate(net.surface, sol, net.channels[0]) / qm, 1.0, 1e-10);
  EXPECT_EQ(net.channels[1].name, "upper");
  EXPECT_NEAR(channel_flow_rate(net.surface, sol, net.channels[1]) / qu, 1.0, 1e-10);
  EXPECT_EQ(net.channels[2].name, "lower");
  EXPECT_NEAR(channel_flow_rate(net.surface, sol, net.channels[2]) / ql, 1.0, 1e-10);
  // one pressure on the junction line x = XI, z = H/2 (shared by the three planes)
  Index on_line = 0;
  for (Index i = 0; i < net.surface.mesh.num_points(); ++i)
    if (std::abs(net.surface.mesh.points(i, 0) - xi) < 1e-12) {
      ++on_line;
      EXPECT_NEAR(sol.pressure[i], pj, 1e-10 * dp);
      EXPECT_NEAR(net.surface.mesh.points(i, 2), p.height / 2, 1e-15);
    }
  const Index across = p.dim == 2 ? 2 : std::max<Index>(1, std::lround(p.width / a)) + 1;
  EXPECT_EQ(on_line, across);
}

}  // namespace

TEST(ReynoldsBenchmarkNetwork, Benchmark2dIsTheClosedForm1dNetwork) {
  BenchmarkNetworkParams p;  // surf2solid's defaults: L 10 mm, H 5 mm, a 0.3 mm, XI 2 mm, 30/40 degrees
  check_closed_form(p);
  p.aperture = 2e-4, p.x_intersection = 3e-3, p.angle_upper = 20, p.angle_lower = 35;
  check_closed_form(p);
}

TEST(ReynoldsBenchmarkNetwork, Benchmark3dIsTheClosedFormNetworkOverTheWidth) {
  BenchmarkNetworkParams p;
  p.dim = 3, p.width = 4e-4;  // the CI slice
  check_closed_form(p);
  p.width = 5e-3, p.angle_lower = 25;  // the paper's width
  check_closed_form(p);
}

TEST(ReynoldsBenchmarkNetwork, BoundariesAndBadLayouts) {
  BenchmarkNetworkParams p;
  const BenchmarkNetwork net = benchmark_network(p);
  for (const char* b : {"inlet", "outlet", "front", "back", "upper_left", "lower_left", "main_right"})
    EXPECT_TRUE(net.surface.mesh.boundaries.count(b)) << b;
  EXPECT_EQ(net.surface.mesh.boundaries.at("inlet").size(), 2u);  // one facet per branch mouth in 2D
  p.angle_upper = 70;  // the upper branch leaves the 5 mm box
  EXPECT_THROW(benchmark_network(p), InputError);
  p.angle_upper = 30, p.x_intersection = 0.02;
  EXPECT_THROW(benchmark_network(p), InputError);
}
