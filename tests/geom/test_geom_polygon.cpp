// 2D kernels: Sutherland-Hodgman clipping of triangles / quads, degenerate configurations.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "test_geom_util.hpp"

using namespace geomtest;

namespace {

const Vec2 kSquare[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};

void expect_clean(const Polygon2& p, double area_value) {
  EXPECT_TRUE(std::isfinite(area_value));
  EXPECT_GE(area_value, 0.0);
  if (p.n == 0) return;
  EXPECT_GE(p.n, 3);
  EXPECT_GT(area(p), 0.0);  // counter-clockwise
  for (int i = 0; i < p.n; ++i) {
    const Vec2 d = p.v[(i + 1) % p.n] - p.v[i];
    EXPECT_GT(norm(d), 0.0) << "duplicate vertex " << i;
  }
}

}  // namespace

TEST(GeomPolygon, AreaAndConvexity) {
  EXPECT_DOUBLE_EQ(signed_area(kSquare, 4), 1.0);
  const Vec2 cw[4] = {kSquare[3], kSquare[2], kSquare[1], kSquare[0]};
  EXPECT_DOUBLE_EQ(signed_area(cw, 4), -1.0);
  EXPECT_TRUE(is_convex(kSquare, 4));
  EXPECT_TRUE(is_convex(cw, 4));
  const Vec2 dart[4] = {{0, 0}, {2, 1}, {0, 2}, {0.5, 1}};
  EXPECT_FALSE(is_convex(dart, 4));
}

TEST(GeomPolygon, TriangleTriangle) {
  const Vec2 a[3] = {{0, 0}, {1, 0}, {0, 1}};
  Polygon2 r;
  // identical (coincident vertices, shared edges)
  EXPECT_NEAR(intersect_triangles(a, a, r), 0.5, 1e-16);
  expect_clean(r, 0.5);
  EXPECT_EQ(r.n, 3);
  // clockwise input gives the same
  const Vec2 acw[3] = {a[0], a[2], a[1]};
  EXPECT_NEAR(intersect_triangles(acw, a, r), 0.5, 1e-16);
  // neighbour across the hypotenuse: shared edge only
  const Vec2 b[3] = {{1, 0}, {1, 1}, {0, 1}};
  double s = intersect_triangles(a, b, r);
  EXPECT_EQ(s, 0.0);
  EXPECT_EQ(r.n, 0);
  // star of David: hexagon of area 2/3 of the triangle
  const double h = std::sqrt(3.0) / 2;
  const Vec2 t1[3] = {{0, 0}, {1, 0}, {0.5, h}}, t2[3] = {{0, 2 * h / 3}, {0.5, -h / 3}, {1, 2 * h / 3}};
  s = intersect_triangles(t1, t2, r);
  EXPECT_NEAR(s, (2.0 / 3.0) * (h / 2), 1e-15);
  EXPECT_EQ(r.n, 6);
  expect_clean(r, s);
  // vertex of one on the edge of the other
  const Vec2 c[3] = {{0.5, 0}, {1.5, 0}, {1, -1}};  // below, touching at x-axis
  EXPECT_EQ(intersect_triangles(a, c, r), 0.0);
  const Vec2 d[3] = {{0.25, 0.25}, {0.5, 0.5}, {0.25, 0.5}};  // vertex (0.5,0.5) on hypotenuse
  s = intersect_triangles(a, d, r);
  EXPECT_NEAR(s, 0.5 * 0.25 * 0.25, 1e-16);
  expect_clean(r, s);
}

TEST(GeomPolygon, TriangleQuadAndQuadQuad) {
  Polygon2 r;
  const Vec2 t[3] = {{-0.5, 0.5}, {1.5, 0.5}, {0.5, 2.5}};
  // triangle (apex up) cut by the unit square: trapezoid 0.5 * (1 + 0.5) * 0.5 ... computed exactly
  const double s = intersect_triangle_quad(t, kSquare, r);
  // y in [0.5, 1]: width(y) = 2 - (y - 0.5), clipped to [0,1] => width 1
  EXPECT_NEAR(s, 0.5, 1e-15);
  expect_clean(r, s);
  // square rotated by 45 degrees about the centre: regular octagon 2 (sqrt 2 - 1)
  Vec2 q[4];
  for (int i = 0; i < 4; ++i) {
    const Vec2 x = kSquare[i] - Vec2{0.5, 0.5};
    const double c = std::cos(M_PI / 4), sn = std::sin(M_PI / 4);
    q[i] = Vec2{0.5, 0.5} + Vec2{c * x.x - sn * x.y, sn * x.x + c * x.y};
  }
  const double o = intersect_quads(kSquare, q, r);
  EXPECT_NEAR(o, 2 * (std::sqrt(2.0) - 1), 1e-15);
  EXPECT_EQ(r.n, 8);
  expect_clean(r, o);
  // identical squares offset by 1e-14
  Vec2 sh[4];
  for (int i = 0; i < 4; ++i) sh[i] = kSquare[i] + Vec2{1e-14, -1e-14};
  const double so = intersect_quads(kSquare, sh, r);
  EXPECT_NEAR(so, 1.0, 3e-14);
  expect_clean(r, so);
  // neighbour square offset into this one by 1e-14: sliver, never negative
  for (int i = 0; i < 4; ++i) sh[i] = kSquare[i] + Vec2{1 - 1e-14, 0};
  const double sl = intersect_quads(kSquare, sh, r);
  EXPECT_GE(sl, 0.0);
  EXPECT_LE(sl, 2e-14);
  expect_clean(r, sl);
  // neighbour square exactly touching
  for (int i = 0; i < 4; ++i) sh[i] = kSquare[i] + Vec2{1, 0.3};
  EXPECT_EQ(intersect_quads(kSquare, sh, r), 0.0);
}

TEST(GeomPolygon, DegenerateInputs) {
  Polygon2 r;
  // coincident nodes: zero-area triangle
  const Vec2 z[3] = {{0.2, 0.2}, {0.2, 0.2}, {0.7, 0.3}};
  double s = intersect_triangle_quad(z, kSquare, r);
  EXPECT_EQ(s, 0.0);
  EXPECT_EQ(r.n, 0);
  s = clip_convex(kSquare, 4, z, 3, r);
  EXPECT_EQ(s, 0.0);
  // quad with two coincident nodes is a triangle
  const Vec2 q3[4] = {{0, 0}, {1, 0}, {1, 0}, {0, 1}};
  s = clip_convex(kSquare, 4, q3, 4, r);
  EXPECT_NEAR(s, 0.5, 1e-16);
  expect_clean(r, s);
  // all collinear
  const Vec2 line[3] = {{0, 0}, {0.5, 0.5}, {1, 1}};
  EXPECT_EQ(clip_convex(kSquare, 4, line, 3, r), 0.0);
  // huge coordinates offset, tiny cells: the inputs themselves carry only ~1e-7 relative
  // precision of the cell geometry; check robustness (finite, positive, close)
  Vec2 a[4], b[4];
  for (int i = 0; i < 4; ++i) {
    a[i] = Vec2{1e6, -1e6} + 1e-3 * kSquare[i];
    b[i] = Vec2{1e6 + 0.5e-3, -1e6} + 1e-3 * kSquare[i];
  }
  s = intersect_quads(a, b, r);
  EXPECT_NEAR(s, 0.5e-6, 1e-12);
  expect_clean(r, s);
}

TEST(GeomPolygon, RandomTrianglesNeverNegativeAndAdditive) {
  // splitting the clipper into two halves gives the same total area
  std::mt19937 gen(11);
  std::uniform_real_distribution<double> U(0, 1);
  Polygon2 r;
  for (int it = 0; it < 5000; ++it) {
    Vec2 t[3], q[4];
    for (auto& p : t) p = {U(gen), U(gen)};
    // random convex quad: perturbed square
    for (int i = 0; i < 4; ++i) q[i] = Vec2{0.25, 0.25} + 0.5 * kSquare[i] + Vec2{0.1 * U(gen), 0.1 * U(gen)};
    const double whole = intersect_triangle_quad(t, q, r);
    expect_clean(r, whole);
    const Vec2 h1[3] = {q[0], q[1], q[2]}, h2[3] = {q[0], q[2], q[3]};
    const double a1 = intersect_triangles(t, h1, r), a2 = intersect_triangles(t, h2, r);
    EXPECT_NEAR(whole, a1 + a2, 1e-14);
  }
}

TEST(GeomPolygon, NonConvexQuadPieces) {
  const Vec2 dart[4] = {{0, 0}, {2, 1}, {0, 2}, {0.5, 1}};
  Polygon2 p[2];
  const int n = convex_pieces(dart, 4, p);
  EXPECT_EQ(n, 2);
  EXPECT_NEAR(area(p[0]) + area(p[1]), signed_area(dart, 4), 1e-15);
  // the cell-level API handles it: intersection with a big square = the dart's area
  CellPieces2 a, b;
  make_pieces_2d(dart, 4, a);
  const Vec2 big[4] = {{-1, -1}, {3, -1}, {3, 3}, {-1, 3}};
  make_pieces_2d(big, 4, b);
  EXPECT_NEAR(intersect(a, b, nullptr), signed_area(dart, 4), 1e-15);
  // bow-tie is rejected
  const Vec2 bow[4] = {{0, 0}, {1, 1}, {1, 0}, {0, 1}};
  EXPECT_EQ(convex_pieces(bow, 4, p), 0);
}

TEST(GeomPolygon, TriangulationAndQuadrature) {
  // integrate x^2 y over the octagon = integral over the octagon by independent polar formula:
  // use symmetry: the octagon is symmetric, so check area and first moments instead
  Vec2 q[4];
  for (int i = 0; i < 4; ++i) {
    const Vec2 x = kSquare[i] - Vec2{0.5, 0.5};
    q[i] = Vec2{0.5, 0.5} + Vec2{(x.x - x.y) / std::sqrt(2.0), (x.x + x.y) / std::sqrt(2.0)};
  }
  Polygon2 r;
  intersect_quads(kSquare, q, r);
  Triangle2 tris[kMaxPolygonVertices];
  const int nt = triangulate(r, tris);
  EXPECT_EQ(nt, r.n - 2);
  std::vector<QuadPoint> qp;
  append_quadrature(tris, std::size_t(nt), 2, qp);
  double m0 = 0, mx = 0, my = 0;
  for (const auto& p : qp) {
    m0 += p.w;
    mx += p.w * p.x.x;
    my += p.w * p.x.y;
  }
  EXPECT_NEAR(m0, 2 * (std::sqrt(2.0) - 1), 1e-15);
  EXPECT_NEAR(mx / m0, 0.5, 1e-15);
  EXPECT_NEAR(my / m0, 0.5, 1e-15);
}
