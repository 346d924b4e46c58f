// Route (b) of docs/reynolds.md: the non-mortar surface of a contact pair with its deformed gap as
// the aperture (reynolds/contact_gap_field), and the planar chart of a surface in space for the
// output (reynolds/surface_chart).
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>

#include "base/error.hpp"
#include "mesh/box.hpp"
#include "reynolds/contact_gap_field.hpp"
#include "reynolds/fracture_network.hpp"
#include "reynolds/reynolds_solver.hpp"
#include "reynolds/surface_chart.hpp"
#include "reynolds_test_util.hpp"

using namespace fracfsi;

namespace {

Mesh block(int n) {
  BoxSpec b;
  b.dim = 3;
  b.hi = {0.2, 0.1, 0.1};
  b.n = {2 * n, n, n};
  b.simplex = true;
  return make_box(b);
}

}  // namespace

TEST(ReynoldsContactGap, NonMortarSurfaceInTheDeformedConfiguration) {
  const int n = 4;
  const Mesh m = block(n);
  Eigen::VectorXd gap = Eigen::VectorXd::Constant(m.num_points(), -1e-9);  // clipped to 0 (contact)
  Eigen::MatrixXd u = Eigen::MatrixXd::Zero(m.num_points(), 3);
  for (Index i = 0; i < m.num_points(); ++i) {
    u(i, 1) = 1e-3 * m.points(i, 0);  // a shear: the surface moves in y with x
    if (m.points(i, 0) > 0.1) gap[i] = 2e-4 + m.points(i, 2);
  }
  const FractureSurface s = gap_surface(m, gap, u, "top", "state.h5");
  EXPECT_EQ(s.mesh.num_points(), (2 * n + 1) * (n + 1));  // the top face's nodes only
  EXPECT_EQ(s.mesh.num_cells(), 2 * (2 * n) * n);
  EXPECT_EQ(Index(s.mesh.boundaries.at("rim").size()), 2 * (2 * n + n));  // the face's perimeter edges
  for (Index i = 0; i < s.mesh.num_points(); ++i) {
    const double x = s.mesh.points(i, 0), z = s.mesh.points(i, 2);
    EXPECT_NEAR(s.mesh.points(i, 1), 0.1 + 1e-3 * x, 1e-15);
    EXPECT_EQ(s.aperture[i], x > 0.1 ? 2e-4 + z : 0.0);
  }
  EXPECT_THROW(gap_surface(m, gap, u, "nowhere", "state.h5"), InputError);
}

TEST(ReynoldsContactGap, TwoPairsMergedAtTheirCommonEdge) {
  // The top and the right face of a block share an edge: merged, its nodes appear once.
  const int n = 3;
  const Mesh m = block(n);
  const Eigen::VectorXd gap = Eigen::VectorXd::Constant(m.num_points(), 1e-4);
  const Eigen::MatrixXd u = Eigen::MatrixXd::Zero(m.num_points(), 3);
  const FractureSurface top = gap_surface(m, gap, u, "top", "s"), right = gap_surface(m, gap, u, "right", "s");
  const FractureSurface both = merge_fracture_planes({{"top", top}, {"right", right}}, 1e-12);
  EXPECT_EQ(both.mesh.num_points(), top.mesh.num_points() + right.mesh.num_points() - (n + 1));
  EXPECT_TRUE(both.mesh.boundaries.count("top_rim") && both.mesh.boundaries.count("right_rim"));
}

TEST(ReynoldsContactGap, PlanarChartKeepsLengthsOfAPlaneAndRefusesANetwork) {
  // A plane tilted in space: the chart is an isometry (same triangle areas, positive orientation).
  const Eigen::Vector3d u = Eigen::Vector3d(1, 2, 2) / 3, v = Eigen::Vector3d(2, 1, -2) / 3;
  const FractureSurface s = test::place(test::box_surface(4, 3, 0.4, 0.3, [](double, double) { return 1.0; }),
                                        Eigen::Vector3d(1, 1, 1), u, v);
  Eigen::MatrixXd position;
  const Mesh c = planar_chart(s.mesh, position, "out.h5");
  EXPECT_EQ(c.dim, 2);
  EXPECT_EQ((position - Eigen::MatrixXd(s.mesh.points)).norm(), 0.0);
  const CellBlock& t = c.cell_block();
  for (Index e = 0; e < t.size(); ++e) {
    const Eigen::Vector3d a = c.points.row(t.conn(e, 0)), b = c.points.row(t.conn(e, 1)), d = c.points.row(t.conn(e, 2));
    EXPECT_NEAR(0.5 * (b - a).cross(d - a).z(), 0.5 * 0.1 * 0.1, 1e-15);
  }
  // A T of planes at right angles: the stem projects to nothing.
  std::vector<std::pair<std::string, FractureSurface>> planes;
  for (int k = 0; k < 3; ++k) {
    const double a = k == 2 ? 90.0 : 180.0 * k, r = a * 3.14159265358979323846 / 180;
    planes.emplace_back("p" + std::to_string(k),
                        test::place(test::box_surface(2, 2, 1, 1, [](double, double) { return 1.0; }), Eigen::Vector3d::Zero(),
                                    Eigen::Vector3d(std::cos(r), 0, std::sin(r)), Eigen::Vector3d::UnitY()));
  }
  EXPECT_THROW(planar_chart(merge_fracture_planes(planes, 1e-9).mesh, position, "out.h5"), InputError);
}

TEST(ReynoldsContactGap, PlanarChartOfANarrowNetworkIsItsGraphPlane) {
  // benchmark3d's channels: planes along x at 0, +30 and -40 degrees in the x-z plane, only 0.04
  // wide in y, so the best-fit plane is nearly x-z (the main plane's triangles on their edge); charted
  // over the plane of the longest axis and y instead: every triangle keeps a positive area and the
  // width direction y is kept as it is (its extent 0.04).
  std::vector<std::pair<std::string, FractureSurface>> planes;
  const double deg[3] = {0.0, 150.0, 220.0};
  for (int k = 0; k < 3; ++k) {
    const double r = deg[k] * 3.14159265358979323846 / 180;
    planes.emplace_back("p" + std::to_string(k),
                        test::place(test::box_surface(4, 2, 1, 0.04, [](double, double) { return 1.0; }),
                                    Eigen::Vector3d::Zero(), Eigen::Vector3d(std::cos(r), 0, std::sin(r)),
                                    Eigen::Vector3d::UnitY()));
  }
  const FractureSurface net = merge_fracture_planes(planes, 1e-9);
  Eigen::MatrixXd position;
  const Mesh c = planar_chart(net.mesh, position, "out.h5");
  const CellBlock& t = c.cell_block();
  for (Index e = 0; e < t.size(); ++e) {
    const Eigen::Vector3d a = c.points.row(t.conn(e, 0)), b = c.points.row(t.conn(e, 1)), d = c.points.row(t.conn(e, 2));
    EXPECT_GT(0.5 * (b - a).cross(d - a).z(), 0.1 * 0.25 * 0.02 * 0.5);  // a tenth of the triangle's area
  }
  EXPECT_NEAR(c.points.col(1).maxCoeff() - c.points.col(1).minCoeff(), 0.04, 1e-14);
  for (Index i = 0; i < c.num_points(); ++i)
    EXPECT_NEAR(std::abs(c.points(i, 1) - c.points(0, 1)), std::abs(position(i, 1) - position(0, 1)), 1e-14);
}

TEST(ReynoldsContactGap, NodesWithoutAContactRowTakeTheirNeighboursGap) {
  // solve-contact writes gap 0 at non-mortar nodes that carry no contact row (rim nodes projecting only
  // partly, nodes without a projection: /fields/constrained = 0). That 0 is not contact: such nodes take
  // the mean gap of their defined neighbours (reynolds/gap_extension). Top face (y = 0.1) 0.2 x 0.1 in x-z, h =
  // 0.025, gap linear in x; the rows x = 0 and z = 0.1 undefined. A node of x = 0 (below the corner) has its defined
  // neighbours at x = h: gap exactly 1e-4 (1 + 10 h). A node of z = 0.1 has them at x and x -/+ h: within
  // 1e-4 * 10 h of its own value. The corner has none and takes the next front's value (> 0).
  const int n = 4;
  const double h = 0.025;
  const Mesh m = block(n);
  Eigen::VectorXd gap(m.num_points()), constrained = Eigen::VectorXd::Ones(m.num_points());
  const Eigen::MatrixXd u = Eigen::MatrixXd::Zero(m.num_points(), 3);
  auto undefined = [](double x, double z) { return x < 1e-12 || z > 0.1 - 1e-12; };
  for (Index i = 0; i < m.num_points(); ++i) {
    gap[i] = 1e-4 * (1 + 10 * m.points(i, 0));
    if (undefined(m.points(i, 0), m.points(i, 2))) gap[i] = 0, constrained[i] = 0;
  }
  const FractureSurface plain = gap_surface(m, gap, u, "top", "s");  // without the field: 0 read as contact
  const FractureSurface filled = gap_surface(m, gap, u, "top", "s", constrained);
  int rim = 0;
  for (Index i = 0; i < filled.mesh.num_points(); ++i) {
    const double x = filled.mesh.points(i, 0), z = filled.mesh.points(i, 2);
    if (!undefined(x, z)) {
      EXPECT_EQ(filled.aperture[i], plain.aperture[i]);
      continue;
    }
    ++rim;
    EXPECT_EQ(plain.aperture[i], 0.0);
    if (x < 1e-12 && z < 0.1 - 1e-12) EXPECT_NEAR(filled.aperture[i], 1e-4 * (1 + 10 * h), 1e-18);
    else if (x > 1e-12) EXPECT_NEAR(filled.aperture[i], 1e-4 * (1 + 10 * x), 1e-4 * 10 * h + 1e-18);
    else EXPECT_GT(filled.aperture[i], 0.0);
  }
  EXPECT_EQ(rim, (2 * n + 1) + n);
  EXPECT_THROW(gap_surface(m, gap, u, "top", "s", Eigen::VectorXd::Zero(m.num_points())), InputError);
}
