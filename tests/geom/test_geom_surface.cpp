// Surface support: coplanar polygon intersection in 3D and segment overlap on a line in 2D.
#include <gtest/gtest.h>

#include <cmath>

#include "geom/surface.hpp"
#include "test_geom_util.hpp"

using namespace geomtest;

namespace {

// Map local plane coordinates (u, v) to a tilted plane in 3D.
struct Tilted {
  Vec3 o{0.3, -0.2, 1.1}, e1, e2;
  Tilted() {
    const Vec3 a{1, 2, 2}, b{2, -2, 1};  // orthogonal, |a| = |b| = 3
    e1 = (1.0 / 3) * a;
    e2 = (1.0 / 3) * b;
  }
  Vec3 operator()(double u, double v) const { return o + u * e1 + v * e2; }
};

}  // namespace

TEST(GeomSurface, CoplanarSquaresInTiltedPlane) {
  const Tilted P;
  const Vec3 a[4] = {P(0, 0), P(1, 0), P(1, 1), P(0, 1)};
  Vec3 b[4];
  const double c = std::cos(M_PI / 4), s = std::sin(M_PI / 4);
  const double uv[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (int i = 0; i < 4; ++i) {
    const double x = uv[i][0] - 0.5, y = uv[i][1] - 0.5;
    b[i] = P(0.5 + c * x - s * y, 0.5 + s * x + c * y);
  }
  Polygon3 out;
  std::vector<Triangle3> tris;
  const double area_ab = intersect_coplanar(a, 4, b, 4, &out, &tris);
  EXPECT_NEAR(area_ab, 2 * (std::sqrt(2.0) - 1), 1e-14);
  EXPECT_EQ(out.n, 8);
  // result lies on the plane
  const PlaneFrame f = plane_frame(a, 4);
  for (int i = 0; i < out.n; ++i) EXPECT_NEAR(dot(out.v[i] - P.o, f.n), 0.0, 1e-14);
  // quadrature of a linear function = area * value at the centroid (0.5, 0.5)
  std::vector<QuadPoint> qp;
  append_quadrature(tris.data(), tris.size(), 1, qp);
  double w = 0;
  Vec3 m{0, 0, 0};
  for (const auto& q : qp) {
    w += q.w;
    m = m + q.w * q.x;
  }
  EXPECT_NEAR(w, area_ab, 1e-14);
  const Vec3 cen = P(0.5, 0.5);
  EXPECT_NEAR(norm((1.0 / w) * m - cen), 0.0, 1e-14);
  // triangle vs quad, opposite orientation, one vertex off the plane by round-off
  const Vec3 t[3] = {P(0.5, -1), P(2, 0.5), P(0.5, 2) + 1e-15 * f.n};
  EXPECT_NEAR(intersect_coplanar(a, 4, t, 3, nullptr, nullptr), 0.5, 1e-14);
  // touching squares: zero; identical: area
  const Vec3 nb[4] = {P(1, 0), P(2, 0), P(2, 1), P(1, 1)};
  EXPECT_EQ(intersect_coplanar(a, 4, nb, 4, nullptr, nullptr), 0.0);
  EXPECT_NEAR(intersect_coplanar(a, 4, a, 4, nullptr, nullptr), 1.0, 1e-14);
}

TEST(GeomSurface, TriangleInQuadExact) {
  const Tilted P;
  const Vec3 a[4] = {P(0, 0), P(1, 0), P(1, 1), P(0, 1)};
  // triangle (0.5,-1), (0.5, 2), (2, 0.5): the part with u in [0.5, 1] and inside the square
  const Vec3 t[3] = {P(0.5, -1), P(0.5, 2), P(2, 0.5)};
  // at u in [0.5, 1] the triangle spans v in [-1 + (u-0.5), 2 - (u-0.5)] ⊇ [0, 1]: area 0.5
  EXPECT_NEAR(intersect_coplanar(a, 4, t, 3, nullptr, nullptr), 0.5, 1e-14);
  // explicit frame with a given normal gives the same
  const PlaneFrame f = plane_frame(P.o, cross(P.e1, P.e2));
  EXPECT_NEAR(intersect_coplanar(a, 4, t, 3, f, nullptr, nullptr), 0.5, 1e-14);
}

TEST(GeomSurface, SegmentOverlap) {
  Segment2 s;
  EXPECT_NEAR(segment_overlap({0, 0}, {2, 0}, {1, 0}, {3, 0}, &s), 1.0, 1e-16);
  EXPECT_NEAR(s.a.x, 1.0, 1e-16);
  EXPECT_NEAR(s.b.x, 2.0, 1e-16);
  // reversed b, on a diagonal line
  const double r = std::sqrt(2.0);
  EXPECT_NEAR(segment_overlap({0, 0}, {1, 1}, {2, 2}, {0.5, 0.5}, &s), 0.5 * r, 1e-15);
  // touching, disjoint, contained, degenerate
  EXPECT_EQ(segment_overlap({0, 0}, {1, 0}, {1, 0}, {2, 0}, &s), 0.0);
  EXPECT_EQ(segment_overlap({0, 0}, {1, 0}, {2, 0}, {3, 0}, &s), 0.0);
  EXPECT_NEAR(segment_overlap({0, 0}, {4, 0}, {1, 0}, {2, 0}, &s), 1.0, 1e-16);
  EXPECT_EQ(segment_overlap({0, 0}, {0, 0}, {-1, 0}, {1, 0}, &s), 0.0);
  // quadrature on the overlap
  std::vector<QuadPoint> qp;
  segment_overlap({0, 0}, {4, 0}, {1, 0}, {3, 0}, &s);
  append_quadrature(s, 3, qp);
  double i3 = 0;
  for (const auto& q : qp) i3 += q.w * q.x.x * q.x.x * q.x.x;
  EXPECT_NEAR(i3, (81.0 - 1.0) / 4, 1e-13);
}
