// Unit tests of lib/solidgeo: the CGAL body checks on hand-made bodies and the benchmark polygons.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "base/error.hpp"
#include "solidgeo/benchmark.hpp"
#include "solidgeo/body.hpp"

using namespace fracfsi;

namespace {
solid::BodySurface cube(double x0, double s, bool flip = false, bool drop_face = false) {
  solid::BodySurface b;
  b.name = "cube";
  for (int k = 0; k < 8; ++k) b.points.push_back({x0 + s * (k & 1), s * ((k >> 1) & 1), s * ((k >> 2) & 1)});
  const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};  // outward
  b.labels = {"all"};
  b.refine_toward = {false};
  for (int f = 0; f < (drop_face ? 5 : 6); ++f) {
    std::array<Index, 3> t1{q[f][0], q[f][1], q[f][2]}, t2{q[f][0], q[f][2], q[f][3]};
    if (flip) std::swap(t1[1], t1[2]), std::swap(t2[1], t2[2]);
    b.tris.push_back(t1), b.tris.push_back(t2);
    b.label.push_back(0), b.label.push_back(0);
  }
  return b;
}
}  // namespace

#ifdef FRACFSI_HAVE_CGAL
TEST(BodyChecks, CubeVariants) {
  const auto ok = solid::check_surface(cube(0, 2));
  EXPECT_TRUE(ok.problem.empty()) << ok.problem;
  EXPECT_TRUE(ok.closed && ok.outward && !ok.self_intersecting);
  EXPECT_NEAR(ok.measure, 8.0, 1e-12);
  EXPECT_NEAR(solid::surface_volume(cube(0, 2)), 8.0, 1e-12);
  const auto in = solid::check_surface(cube(0, 2, true));
  EXPECT_TRUE(in.closed);
  EXPECT_FALSE(in.outward);
  EXPECT_FALSE(in.problem.empty());
  const auto open = solid::check_surface(cube(0, 2, false, true));
  EXPECT_FALSE(open.closed);
  EXPECT_THROW(solid::require_valid(open), SolverError);
  // a vertex pushed through the opposite face: self-intersecting
  auto bad = cube(0, 2);
  bad.points[7] = {-1.0, -1.0, -1.0};
  EXPECT_TRUE(solid::check_surface(bad).self_intersecting || !solid::check_surface(bad).outward);
  // pairwise: overlapping and separate cubes
  EXPECT_EQ(solid::intersecting_surfaces({cube(0, 2), cube(1, 2)}).size(), 1u);
  EXPECT_TRUE(solid::intersecting_surfaces({cube(0, 2), cube(3, 2)}).empty());
}

TEST(BodyChecks, BenchmarkPolygons) {
  for (int dim : {2, 3}) {
    solid::BenchmarkParams p;
    p.dim = dim;
    const auto lay = solid::benchmark_layout(p);
    double a = solid::polygon_area(lay.fluid);
    for (const auto& b : lay.bodies) {
      const auto c = solid::check_polygon(b);
      EXPECT_TRUE(c.problem.empty()) << b.name << ": " << c.problem;
      a += c.measure;
    }
    EXPECT_NEAR(a, p.length * p.height, 1e-18);
    EXPECT_TRUE(solid::intersecting_polygons(lay.bodies).empty());
    EXPECT_TRUE(solid::check_polygon(lay.fluid).problem.empty());
  }
  solid::BenchmarkParams p;
  p.angle_lower = 70;
  EXPECT_THROW(solid::benchmark_layout(p), UsageError);
}
#endif
