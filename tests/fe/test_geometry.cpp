#include <gtest/gtest.h>

#include <random>

#include "base/error.hpp"
#include "fe/element_values.hpp"
#include "fe/geometry.hpp"
#include "fe_test_util.hpp"

using namespace fracfsi;

namespace {

// Reference cell scaled, rotated a bit and with every node moved by up to `frac` of its size.
NodeCoords distorted_cell(CellType t, double frac, std::mt19937& g) {
  std::uniform_real_distribution<double> u(-1, 1);
  const Points P = reference_nodes(t);
  const int d = cell_dim(t);
  NodeCoords X(P.rows(), d);
  for (Index a = 0; a < P.rows(); ++a)
    for (int k = 0; k < d; ++k) X(a, k) = 2.0 * P(a, k) + 2.0 * frac * u(g) + 0.3 * k;
  return X;
}

Eigen::Vector3d random_ref(CellType t, std::mt19937& g, double lo = 0, double hi = 1) {
  std::uniform_real_distribution<double> u(lo, hi);
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  do {
    for (int k = 0; k < cell_dim(t); ++k) p[k] = u(g);
  } while (!reference_contains(t, p) && lo >= 0);
  return p;
}

}  // namespace

TEST(Geometry, InverseMapRoundTripOnDistortedCells) {
  std::mt19937 g(3);
  for (CellType t : {CellType::Quadrilateral, CellType::Hexahedron, CellType::Triangle, CellType::Tetrahedron}) {
    int ncell = 0;
    while (ncell < 20) {
      const NodeCoords X = distorted_cell(t, 0.2, g);
      if (!(min_corner_determinant(t, X) > 0)) continue;
      ++ncell;
      for (int i = 0; i < 10; ++i) {
        // inside, and slightly outside the cell
        const Eigen::Vector3d xi = random_ref(t, g, i < 7 ? 0.0 : -0.2, i < 7 ? 1.0 : 1.2);
        const Eigen::Vector3d x = map_to_physical(t, X, xi);
        const ReferencePoint r = map_to_reference(t, X, x);
        ASSERT_TRUE(r.converged) << cell_type_name(t);
        EXPECT_LT((r.xi - xi).norm(), 1e-12) << cell_type_name(t);
        EXPECT_LT(r.residual, 1e-12);
        EXPECT_LE(r.iterations, is_simplex(t) ? 1 : 10);
      }
    }
  }
}

TEST(Geometry, JacobianMatchesFiniteDifferences) {
  std::mt19937 g(5);
  const double h = 1e-6;
  for (CellType t : {CellType::Quadrilateral, CellType::Hexahedron, CellType::Triangle, CellType::Tetrahedron}) {
    const NodeCoords X = distorted_cell(t, 0.2, g);
    const Eigen::Vector3d xi = random_ref(t, g);
    const Jacobian J = jacobian(t, X, xi);
    const int d = cell_dim(t);
    for (int k = 0; k < d; ++k) {
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      e[k] = h;
      const Eigen::Vector3d fd = (map_to_physical(t, X, xi + e) - map_to_physical(t, X, xi - e)) / (2 * h);
      for (int i = 0; i < d; ++i) EXPECT_NEAR(J(i, k), fd[i], 1e-8);
    }
    const Jacobian Ji = jacobian_inverse(J);
    EXPECT_LT((Ji * J - Jacobian::Identity(d, d)).norm(), 1e-13);
  }
}

TEST(Geometry, FacetInverseMapProjectsOntoSurface) {
  // a planar quadrilateral facet z = 0.5 in 3D: off-surface points map to their projection
  NodeCoords X(4, 3);
  X << 0, 0, 0.5, 1.2, 0.1, 0.5, 1.0, 0.9, 0.5, -0.1, 1.1, 0.5;
  const Eigen::Vector3d xi(0.3, 0.6, 0);
  const Eigen::Vector3d x = map_to_physical(CellType::Quadrilateral, X, xi) + Eigen::Vector3d(0, 0, 0.25);
  const ReferencePoint r = map_to_reference(CellType::Quadrilateral, X, x);
  EXPECT_TRUE(r.converged);
  EXPECT_LT((r.xi - xi).norm(), 1e-12);
  EXPECT_NEAR(r.residual, 0.25, 1e-12);
}

TEST(Geometry, BoxFacetNormalsAreOutward) {
  for (const auto& c : test::kAllCases) {
    const std::array<double, 3> hi{2, 1, 1.5};
    Mesh m = test::box(c, 3, hi);
    const Eigen::Vector3d centre(1, 0.5, c.dim == 3 ? 0.75 : 0);
    const std::map<std::string, Eigen::Vector3d> expect = {
        {"left", -Eigen::Vector3d::UnitX()},  {"right", Eigen::Vector3d::UnitX()},
        {"bottom", -Eigen::Vector3d::UnitY()}, {"top", Eigen::Vector3d::UnitY()},
        {"front", -Eigen::Vector3d::UnitZ()}, {"back", Eigen::Vector3d::UnitZ()}};
    int checked = 0;
    for (const auto& [name, ids] : m.boundaries) {
      for (Index id : ids) {
        const auto [b, r] = m.locate_facet(id);
        const CellBlock& fb = m.facets[b];
        const NodeCoords X = cell_coordinates(m, fb, r);
        const Eigen::Vector3d xi = reference_centroid(fb.type);
        const Eigen::Vector3d n = facet_normal(fb.type, X, xi);
        EXPECT_LT((n - expect.at(name)).norm(), 1e-14) << c.name() << " " << name;
        EXPECT_GT(n.dot(map_to_physical(fb.type, X, xi) - centre), 0);
        // reversed node order: facet_normal flips, outward_normal does not
        const Index nn = X.rows();
        NodeCoords Y = X;
        for (Index a = 0; a < nn; ++a) Y.row(a) = X.row(nn == 2 ? 1 - a : (nn - a) % nn);
        EXPECT_LT((facet_normal(fb.type, Y, xi) + expect.at(name)).norm(), 1e-12);
        EXPECT_LT((outward_normal(fb.type, Y, xi, centre) - expect.at(name)).norm(), 1e-12);
        ++checked;
      }
    }
    EXPECT_EQ(checked, m.num_facets());
  }
}

TEST(Geometry, FacetNormalOfDistortedQuadFacetIsUnitAndOrthogonal) {
  NodeCoords X(4, 3);
  X << 0, 0, 0, 1, 0, 0.2, 1.1, 1, 0.5, 0, 0.9, -0.1;
  for (const Eigen::Vector3d& xi : {Eigen::Vector3d(0.2, 0.7, 0), Eigen::Vector3d(0.9, 0.1, 0)}) {
    const Eigen::Vector3d n = facet_normal(CellType::Quadrilateral, X, xi);
    const Jacobian J = jacobian(CellType::Quadrilateral, X, xi);
    EXPECT_NEAR(n.norm(), 1.0, 1e-14);
    EXPECT_NEAR(n.dot(Eigen::Vector3d(J.col(0))), 0.0, 1e-14);
    EXPECT_NEAR(n.dot(Eigen::Vector3d(J.col(1))), 0.0, 1e-14);
    EXPECT_GT(n.z(), 0);  // counter-clockwise seen from +z
  }
}

TEST(Geometry, ElementMeasuresSumToDomainMeasure) {
  for (const auto& c : test::kAllCases) {
    const std::array<double, 3> hi{2, 1, 1.5};
    Mesh m = test::box(c, 4, hi);
    test::perturb_interior(m, hi, 0.25);
    double vol = 0;
    for (Index r = 0; r < m.cells[0].size(); ++r)
      vol += element_measure(m.cells[0].type, cell_coordinates(m, m.cells[0], r));
    EXPECT_NEAR(vol, test::box_measure(c.dim, hi), 1e-12) << c.name();
    double area = 0;
    for (Index r = 0; r < m.facets[0].size(); ++r)
      area += element_measure(m.facets[0].type, cell_coordinates(m, m.facets[0], r));
    const double expect = c.dim == 2 ? 2 * (hi[0] + hi[1]) : 2 * (hi[0] * hi[1] + hi[1] * hi[2] + hi[0] * hi[2]);
    EXPECT_NEAR(area, expect, 1e-12) << c.name();
    EXPECT_TRUE(inverted_cells(m).empty());
  }
}

TEST(Geometry, DetectsInvertedAndDegenerateCells) {
  for (const auto& c : test::kAllCases) {
    Mesh m = test::box(c, 2);
    CellBlock& b = m.cells[0];
    std::swap(b.conn(1, 0), b.conn(1, 1));  // inverts (or folds) cell 1
    const std::vector<Index> bad = inverted_cells(m);
    ASSERT_EQ(bad.size(), 1u) << c.name();
    EXPECT_EQ(bad[0], 1);
    ElementValues ev(m, b, 2);
    EXPECT_NO_THROW(ev.reinit(0));
    EXPECT_THROW(ev.reinit(1), InputError);
  }
  // collapsed triangle
  NodeCoords X(3, 2);
  X << 0, 0, 1, 1, 2, 2;
  EXPECT_LE(min_corner_determinant(CellType::Triangle, X), 0.0);
}
