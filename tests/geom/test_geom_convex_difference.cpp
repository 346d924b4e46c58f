// Convex piece minus convex set (lib/geom/convex_difference.hpp): measures of the difference
// against closed forms and against |P| - |P ∩ C| from the intersection kernels, the three overlap
// cases, successive subtraction of overlapping sets removing their union once, the capacity
// split, and the 3D polygon / segment clippers.
#include <gtest/gtest.h>

#include <random>

#include "geom/cell_intersect.hpp"
#include "geom/convex_difference.hpp"

using namespace fracfsi::geom;

namespace {

constexpr double kTol = 1e-14;

Polygon2 square(double lo, double hi) {
  Polygon2 p;
  p.n = 4;
  p.v[0] = {lo, lo}, p.v[1] = {hi, lo}, p.v[2] = {hi, hi}, p.v[3] = {lo, hi};
  return p;
}

// inward lines of a counter-clockwise triangle
void tri_lines(const Vec2 t[3], Line2 l[3]) {
  for (int i = 0; i < 3; ++i) l[i] = line_left_of(t[i], t[(i + 1) % 3]);
}

double total(const std::vector<Polygon2>& v) {
  double a = 0;
  for (const Polygon2& p : v) a += area(p);
  return a;
}
double total(const std::vector<Polyhedron>& v) {
  double a = 0;
  for (const Polyhedron& p : v) a += p.volume();
  return a;
}

void tet_planes(const Vec3 t[4], Plane pl[4]) {
  for (int i = 0; i < 4; ++i) {
    const Vec3 a = t[(i + 1) % 4], b = t[(i + 2) % 4], c = t[(i + 3) % 4];
    Vec3 n = cross(b - a, c - a);
    if (dot(n, t[i] - a) < 0) n = -1.0 * n;
    pl[i] = plane_from_normal(n, a);
  }
}

}  // namespace

TEST(ConvexDifference, PolygonCasesAndKernelAgreement) {
  const Polygon2 sq = square(0, 1);
  std::vector<Polygon2> out;
  const Vec2 far[3] = {{2, 2}, {3, 2}, {2, 3}};
  Line2 l[3];
  tri_lines(far, l);
  EXPECT_EQ(subtract(sq, l, 3, kTol, 0, out), Overlap::Disjoint);
  EXPECT_EQ(out.size(), 1u);
  out.clear();
  const Vec2 big[3] = {{-1, -1}, {4, -1}, {-1, 4}};
  tri_lines(big, l);
  EXPECT_EQ(subtract(sq, l, 3, kTol, 0, out), Overlap::Contained);
  EXPECT_TRUE(out.empty());
  // random triangles: |P \ T| = |P| - |P ∩ T|
  std::mt19937 gen(11);
  std::uniform_real_distribution<double> U(-0.5, 1.5);
  for (int k = 0; k < 200; ++k) {
    Vec2 t[3] = {{U(gen), U(gen)}, {U(gen), U(gen)}, {U(gen), U(gen)}};
    if (signed_area(t, 3) < 0) std::swap(t[1], t[2]);
    tri_lines(t, l);
    out.clear();
    subtract(sq, l, 3, kTol, 0, out);
    Polygon2 cap;
    const double inter = clip_convex(sq.v, 4, t, 3, cap);
    EXPECT_NEAR(total(out), 1.0 - inter, 1e-14) << k;
    for (const Polygon2& p : out) EXPECT_GT(area(p), 0);
  }
}

TEST(ConvexDifference, OverlappingSetsRemovedOnce) {
  // the unit square minus two overlapping half-squares [0, 0.6] x [0, 1] and [0.4, 1] x [0, 0.5]
  const Polygon2 sq = square(0, 1);
  std::vector<Polygon2> a, b;
  const Line2 A[1] = {{{-1, 0}, 0.6}};
  const Line2 B[2] = {{{1, 0}, -0.4}, {{0, -1}, 0.5}};
  subtract(sq, A, 1, kTol, 0, a);
  for (const Polygon2& p : a) subtract(p, B, 2, kTol, 0, b);
  EXPECT_NEAR(total(b), 1 - 0.6 - 0.4 * 0.5, 1e-15);
}

TEST(ConvexDifference, PolyhedronAgreesWithClipping) {
  const Vec3 c[8] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  Polyhedron cube;
  cube.init_hex(c);
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> U(-0.5, 1.5);
  std::vector<Polyhedron> out;
  int cut = 0;
  for (int k = 0; k < 200; ++k) {
    const Vec3 t[4] = {{U(gen), U(gen), U(gen)}, {U(gen), U(gen), U(gen)}, {U(gen), U(gen), U(gen)},
                       {U(gen), U(gen), U(gen)}};
    Plane pl[4];
    tet_planes(t, pl);
    out.clear();
    cut += subtract(cube, pl, 4, kTol, 0, out) == Overlap::Cut;
    Polyhedron cap = cube;
    const double inter = cap.clip(pl, 4) ? cap.volume() : 0.0;
    EXPECT_NEAR(total(out), 1.0 - inter, 1e-14) << k;
  }
  EXPECT_GT(cut, 50);
  // split_large: the pieces become tets of the same total volume
  std::vector<Polyhedron> big = {cube};
  split_large(big, 4, 0);
  EXPECT_GT(big.size(), 1u);
  for (const Polyhedron& p : big) EXPECT_EQ(p.num_vertices(), 4);
  EXPECT_NEAR(total(big), 1.0, 1e-15);
}

TEST(ConvexDifference, PolygonInSpaceAndSegment) {
  // a triangle in the plane x + y + z = 1 clipped by z >= 0.5 keeps a corner triangle of 1/4 its area
  Polygon3 t;
  t.n = 3;
  t.v[0] = {1, 0, 0}, t.v[1] = {0, 1, 0}, t.v[2] = {0, 0, 1};
  const double full = measure(t);
  EXPECT_NEAR(full, std::sqrt(3.0) / 2, 1e-15);
  Polygon3 c = t;
  ASSERT_TRUE(clip(c, Plane{{0, 0, 1}, -0.5}, kTol));
  EXPECT_NEAR(measure(c), full / 4, 1e-15);
  // minus the slab z <= 0.5 (one plane): the same corner
  std::vector<Polygon3> out;
  const Plane below[1] = {{{0, 0, -1}, 0.5}};
  subtract(t, below, 1, kTol, 0, out);
  double a = 0;
  for (const Polygon3& p : out) a += measure(p);
  EXPECT_NEAR(a, full / 4, 1e-15);
  std::vector<Triangle3> tris;
  triangulate(out[0], 0, tris);
  double ta = 0;
  for (const Triangle3& x : tris) ta += x.area;
  EXPECT_NEAR(ta, full / 4, 1e-15);
  // segment [0, 1] minus [0.25, 0.5]: two pieces of total length 0.75
  std::vector<Segment2> s;
  const Line2 mid[2] = {{{1, 0}, -0.25}, {{-1, 0}, 0.5}};
  EXPECT_EQ(subtract(Segment2{{0, 0}, {1, 0}}, mid, 2, kTol, 0, s), Overlap::Cut);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_NEAR(measure(s[0]) + measure(s[1]), 0.75, 1e-15);
}
