// Quadrature on intersections: reference rules are exact, and integrating polynomials over all
// cell-pair intersections of two meshes gives the exact integral over the overlap region.
#include <gtest/gtest.h>

#include <cmath>

#include "test_geom_util.hpp"

using namespace geomtest;

namespace {

double factorial(int n) { return n <= 1 ? 1.0 : n * factorial(n - 1); }

// int over [lo, hi] of x^a
double mono1d(double lo, double hi, int a) { return (std::pow(hi, a + 1) - std::pow(lo, a + 1)) / (a + 1); }

}  // namespace

TEST(GeomQuadrature, ReferenceRulesAreExact) {
  for (int p = 0; p <= 8; ++p) {
    const SimplexRule& t = triangle_rule(p);
    const SimplexRule& T = tet_rule(p);
    double st = 0, sT = 0;
    for (double w : t.w) st += w;
    for (double w : T.w) sT += w;
    EXPECT_NEAR(st, 1.0, 1e-14);
    EXPECT_NEAR(sT, 1.0, 1e-14);
    // int_{unit simplex} x^a y^b (z^c) = a! b! c! / (a+b+c+d)!, normalised by 1/d!
    for (int a = 0; a <= p; ++a)
      for (int b = 0; a + b <= p; ++b) {
        double q = 0;
        for (int i = 0; i < t.size(); ++i) q += t.w[i] * std::pow(t.bary[3 * i + 1], a) * std::pow(t.bary[3 * i + 2], b);
        EXPECT_NEAR(q, 2.0 * factorial(a) * factorial(b) / factorial(a + b + 2), 1e-14) << p << a << b;
        for (int c = 0; a + b + c <= p; ++c) {
          double Q = 0;
          for (int i = 0; i < T.size(); ++i)
            Q += T.w[i] * std::pow(T.bary[4 * i + 1], a) * std::pow(T.bary[4 * i + 2], b) *
                 std::pow(T.bary[4 * i + 3], c);
          EXPECT_NEAR(Q, 6.0 * factorial(a) * factorial(b) * factorial(c) / factorial(a + b + c + 3), 1e-14);
        }
      }
    const SimplexRule& L = line_rule(p);
    for (int a = 0; a <= p; ++a) {
      double q = 0;
      for (int i = 0; i < L.size(); ++i) q += L.w[i] * std::pow(L.bary[2 * i + 1], a);
      EXPECT_NEAR(q, 1.0 / (a + 1), 1e-14);
    }
  }
  EXPECT_EQ(tet_rule(2).size(), 4);
  EXPECT_EQ(tet_rule(4).size(), 14);
  EXPECT_EQ(tet_rule(5).size(), 14);
  for (double w : tet_rule(5).w) EXPECT_GT(w, 0);
  EXPECT_EQ(triangle_rule(2).size(), 3);
}

TEST(GeomQuadrature, PolynomialsOverMeshIntersections2D) {
  const std::array<double, 3> alo{0, 0, 0}, ahi{1, 1, 0}, blo{0.15, -0.2, 0}, bhi{1.3, 0.8, 0};
  for (bool sa : {true, false})
    for (bool sb : {true, false}) {
      Mesh a = box(2, alo, ahi, {5, 4, 1}, sa);
      Mesh b = box(2, blo, bhi, {4, 6, 1}, sb);
      perturb_interior(a, alo, ahi, 0.04, 8);
      for (int p : {1, 2, 3, 5}) {
        for (int i = 0; i <= p; ++i) {
          const int j = p - i;
          double integral = 0;
          mesh_overlap(a, b, p, [&](Vec3 x) { return std::pow(x.x, i) * std::pow(x.y, j); }, &integral);
          const double exact = mono1d(0.15, 1.0, i) * mono1d(0.0, 0.8, j);
          EXPECT_NEAR(integral, exact, 1e-12 * std::abs(exact)) << sa << sb << " p=" << p << " i=" << i;
        }
      }
    }
}

TEST(GeomQuadrature, PolynomialsOverMeshIntersections3D) {
  const std::array<double, 3> alo{0, 0, 0}, ahi{1, 1, 1}, blo{0.15, -0.2, 0.3}, bhi{1.3, 0.8, 1.2};
  for (bool sa : {true, false})
    for (bool sb : {true, false}) {
      Mesh a = box(3, alo, ahi, {3, 4, 3}, sa);
      Mesh b = box(3, blo, bhi, {3, 3, 4}, sb);
      perturb_interior(a, alo, ahi, 0.03, 9);  // warped hexes exercise the 24-tet split
      for (int p : {1, 2, 4}) {
        const int i = p / 2, j = p - i - (p > 1 ? 1 : 0), k = p - i - j;
        double integral = 0;
        mesh_overlap(a, b, p, [&](Vec3 x) { return std::pow(x.x, i) * std::pow(x.y, j) * std::pow(x.z, k); },
                     &integral);
        const double exact = mono1d(0.15, 1.0, i) * mono1d(0.0, 0.8, j) * mono1d(0.3, 1.0, k);
        EXPECT_NEAR(integral, exact, 1e-12 * std::abs(exact)) << sa << sb << " p=" << p;
      }
    }
}

TEST(GeomQuadrature, WeightsOfCellIntersectionsArePositive) {
  Mesh a = box(3, {0, 0, 0}, {1, 1, 1}, {3, 3, 3}, true);
  rotate(a, {0.5, 0.5, 0.5}, {1, 1, 0}, 0.4);
  const Mesh b = box(3, {0, 0, 0}, {1, 1, 1}, {4, 4, 4}, false);
  BucketGrid grid(cell_boxes(b));
  CellPieces3 pa, pb;
  std::vector<Tet> tets;
  std::vector<QuadPoint> qp;
  for (Index c = 0; c < a.num_cells(); ++c) {
    cell_pieces(a, c, pa);
    grid.for_each(pa.box, [&](Index j) {
      cell_pieces(b, j, pb);
      tets.clear();
      const double v = intersect(pa, pb, &tets);
      EXPECT_GE(v, 0.0);
      qp.clear();
      append_quadrature(tets.data(), tets.size(), 3, qp);
      double s = 0;
      for (const auto& q : qp) {
        EXPECT_GT(q.w, 0.0);
        EXPECT_TRUE(std::isfinite(q.x.x + q.x.y + q.x.z));
        s += q.w;
      }
      EXPECT_NEAR(s, v, 1e-15);
    });
  }
}
