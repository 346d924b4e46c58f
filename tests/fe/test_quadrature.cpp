#include <gtest/gtest.h>

#include <cmath>

#include "fe/lagrange.hpp"
#include "fe/quadrature.hpp"

using namespace fracfsi;

namespace {

double factorial(int n) { return std::tgamma(n + 1.0); }

// Exact integral of x^a y^b z^c over the reference cell.
double exact_monomial(CellType t, int a, int b, int c) {
  switch (t) {
    case CellType::Line: return 1.0 / (a + 1);
    case CellType::Quadrilateral: return 1.0 / ((a + 1.0) * (b + 1.0));
    case CellType::Hexahedron: return 1.0 / ((a + 1.0) * (b + 1.0) * (c + 1.0));
    case CellType::Triangle: return factorial(a) * factorial(b) / factorial(a + b + 2);
    case CellType::Tetrahedron: return factorial(a) * factorial(b) * factorial(c) / factorial(a + b + c + 3);
    default: return NAN;
  }
}

double integrate_monomial(const QuadratureRule& r, int a, int b, int c) {
  double s = 0;
  for (Index q = 0; q < r.size(); ++q)
    s += r.weights[q] * std::pow(r.points(q, 0), a) * std::pow(r.points(q, 1), b) * std::pow(r.points(q, 2), c);
  return s;
}

const CellType kShapes[] = {CellType::Line, CellType::Triangle, CellType::Quadrilateral, CellType::Tetrahedron,
                            CellType::Hexahedron};

}  // namespace

TEST(Quadrature, ExactForAllMonomialsUpToOrder) {
  for (CellType t : kShapes) {
    const int d = cell_dim(t);
    for (int order = 0; order <= 14; ++order) {
      const QuadratureRule r = rule(t, order);
      EXPECT_EQ(r.order, order);
      const bool tensor = !is_simplex(t) && t != CellType::Line;
      // simplices: total degree <= order; tensor cells: degree <= order in each variable
      for (int a = 0; a <= order; ++a)
        for (int b = 0; b <= (d >= 2 ? order : 0); ++b)
          for (int c = 0; c <= (d >= 3 ? order : 0); ++c) {
            if (!tensor && a + b + c > order) continue;
            const double ex = exact_monomial(t, a, b, c);
            EXPECT_NEAR(integrate_monomial(r, a, b, c), ex, 1e-14 + 1e-13 * ex)
                << cell_type_name(t) << " order " << order << " monomial " << a << b << c;
          }
    }
  }
}

TEST(Quadrature, PositiveInteriorWeightsSumToMeasure) {
  for (CellType t : kShapes)
    for (int order : {0, 1, 2, 3, 5, 8, 13, 20, kMaxQuadratureOrder}) {
      const QuadratureRule r = rule(t, order);
      EXPECT_NEAR(r.weights.sum(), reference_measure(t), 1e-14) << cell_type_name(t) << " " << order;
      for (Index q = 0; q < r.size(); ++q) {
        EXPECT_GT(r.weights[q], 0);
        EXPECT_TRUE(reference_contains(t, r.points.row(q).transpose(), 0.0)) << cell_type_name(t);
        for (int k = cell_dim(t); k < 3; ++k) EXPECT_EQ(r.points(q, k), 0.0);
      }
    }
}

TEST(Quadrature, HighOrderSimplexAndLine) {
  // total degree 30 on triangle and tetrahedron, 41 on the line
  const QuadratureRule tri = rule(CellType::Triangle, 30), tet = rule(CellType::Tetrahedron, 30);
  for (int a = 0; a <= 30; a += 5) {
    const int b = 30 - a;
    const double ex2 = exact_monomial(CellType::Triangle, a, b, 0);
    EXPECT_NEAR(integrate_monomial(tri, a, b, 0), ex2, 1e-12 * ex2);
    const double ex3 = exact_monomial(CellType::Tetrahedron, a / 2, b / 2, 30 - a / 2 - b / 2);
    EXPECT_NEAR(integrate_monomial(tet, a / 2, b / 2, 30 - a / 2 - b / 2), ex3, 1e-12 * ex3);
  }
  const QuadratureRule line = rule(CellType::Line, kMaxQuadratureOrder);
  EXPECT_NEAR(integrate_monomial(line, kMaxQuadratureOrder, 0, 0), 1.0 / (kMaxQuadratureOrder + 1), 1e-14);
}

TEST(Quadrature, GaussJacobiWeights) {
  for (int alpha = 0; alpha <= 2; ++alpha)
    for (int n = 1; n <= 12; ++n) {
      std::vector<double> t, w;
      gauss_jacobi(n, alpha, t, w);
      for (int k = 0; k <= 2 * n - 1; ++k) {
        double s = 0;
        for (int i = 0; i < n; ++i) s += w[i] * std::pow(t[i], k);
        const double ex = factorial(k) * factorial(alpha) / factorial(k + alpha + 1);  // Beta(k+1, alpha+1)
        EXPECT_NEAR(s, ex, 1e-14 + 1e-13 * ex) << "alpha " << alpha << " n " << n << " k " << k;
      }
    }
}

TEST(Quadrature, VertexAndBadOrders) {
  const QuadratureRule v = rule(CellType::Vertex, 3);
  EXPECT_EQ(v.size(), 1);
  EXPECT_EQ(v.weights[0], 1.0);
  EXPECT_THROW(rule(CellType::Triangle, -1), std::invalid_argument);
  EXPECT_THROW(rule(CellType::Triangle, kMaxQuadratureOrder + 1), std::invalid_argument);
}
