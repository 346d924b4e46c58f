// The closure of a contact solve superposed on a grid aperture (reynolds/closure_field): the closure
// g_ref - g is linear on the non-mortar facets projected to x-y, so a linear closure is sampled
// exactly anywhere on the surface and by the nearest node beyond it; the aperture is max(a - c, 0).
#include <gtest/gtest.h>

#include <cmath>

#include "base/error.hpp"
#include "mesh/box.hpp"
#include "reynolds/closure_field.hpp"
#include "reynolds_test_util.hpp"

using namespace fracfsi;

namespace {

// A block whose boundary "back" (z = 0.1) is the non-mortar surface, a graph over x-y.
Mesh block() {
  BoxSpec b;
  b.dim = 3;
  b.hi = {0.2, 0.1, 0.1};
  b.n = {6, 3, 2};
  b.simplex = true;
  return make_box(b);
}

}  // namespace

TEST(ReynoldsClosure, LinearClosureIsSampledExactly) {
  const Mesh m = block();
  Eigen::VectorXd g0(m.num_points()), g(m.num_points());
  for (Index i = 0; i < m.num_points(); ++i) {
    const double x = m.points(i, 0), y = m.points(i, 1);
    g0[i] = 3e-4 + 1e-3 * x;
    g[i] = 1e-4 + 5e-4 * x - 2e-4 * y;  // closure 2e-4 + 5e-4 x + 2e-4 y
  }
  const ClosureSampler c(m, g0, g, "back", "state.h5");
  for (double x : {0.0, 0.013, 0.1, 0.1777, 0.2})
    for (double y : {0.0, 0.031, 0.05, 0.1}) EXPECT_NEAR(c(x, y), 2e-4 + 5e-4 * x + 2e-4 * y, 1e-16) << x << "," << y;
  // beyond the surface: the nearest node's value, here a node at x = 0.2, y = 0.1/3 or 0.2/3 (equidistant)
  const double v = c(0.3, 0.05), v1 = 2e-4 + 5e-4 * 0.2 + 2e-4 * 0.1 / 3, v2 = 2e-4 + 5e-4 * 0.2 + 2e-4 * 0.2 / 3;
  EXPECT_TRUE(std::abs(v - v1) < 1e-16 || std::abs(v - v2) < 1e-16) << v;
  EXPECT_THROW(ClosureSampler(m, g0, g, "nowhere", "state.h5"), InputError);
}

TEST(ReynoldsClosure, SuperposedApertureClipsToContact) {
  const Mesh m = block();
  Eigen::VectorXd g0 = Eigen::VectorXd::Zero(m.num_points()), g(m.num_points());
  for (Index i = 0; i < m.num_points(); ++i) g[i] = -1e-3 * m.points(i, 0);  // closure 1e-3 x
  const std::vector<ClosureSampler> c{ClosureSampler(m, g0, g, "back", "state.h5")};
  FractureSurface s = test::box_surface(20, 5, 0.2, 0.1, [](double, double) { return 1e-4; });
  superpose_closure(s, c);
  for (Index i = 0; i < s.mesh.num_points(); ++i) {
    const double x = s.mesh.points(i, 0);
    EXPECT_NEAR(s.aperture[i], std::max(1e-4 - 1e-3 * x, 0.0), 1e-18);
  }
  const std::vector<ClosureSampler> none;
  EXPECT_THROW(superpose_closure(s, none), InputError);
}

TEST(ReynoldsClosure, NodesWithoutAContactRowTakeTheirNeighboursClosure) {
  // Nodes of x = 0 carry no contact row (gap 0 in both states, constrained 0): their closure is not
  // 0 - 0 but their defined neighbours' (at x = h, closure 2e-4 + 5e-4 h there as y does not enter).
  const Mesh m = block();
  const double h = 0.2 / 6;
  Eigen::VectorXd g0(m.num_points()), g(m.num_points()), constrained = Eigen::VectorXd::Ones(m.num_points());
  for (Index i = 0; i < m.num_points(); ++i) {
    const double x = m.points(i, 0);
    g0[i] = 3e-4 + 1e-3 * x;
    g[i] = 1e-4 + 5e-4 * x;  // closure 2e-4 + 5e-4 x
    if (x < 1e-12) g0[i] = g[i] = 0, constrained[i] = 0;
  }
  const ClosureSampler plain(m, g0, g, "back", "s"), filled(m, g0, g, "back", "s", constrained);
  EXPECT_NEAR(plain(0.0, 0.05), 0.0, 1e-18);  // the old reading: no closure at the rim
  EXPECT_NEAR(filled(0.0, 0.05), 2e-4 + 5e-4 * h, 1e-16);
  EXPECT_NEAR(filled(0.1, 0.05), 2e-4 + 5e-4 * 0.1, 1e-16);  // defined nodes unchanged
}
