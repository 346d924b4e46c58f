#include <gtest/gtest.h>

#include <random>

#include "fe/lagrange.hpp"

using namespace fracfsi;

namespace {
const CellType kShapes[] = {CellType::Line, CellType::Triangle, CellType::Quadrilateral, CellType::Tetrahedron,
                            CellType::Hexahedron};

// random point in the reference cell
Eigen::Vector3d random_point(CellType t, std::mt19937& g) {
  std::uniform_real_distribution<double> u(0, 1);
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  do {
    for (int k = 0; k < cell_dim(t); ++k) p[k] = u(g);
  } while (!reference_contains(t, p));
  return p;
}
}  // namespace

TEST(Lagrange, KroneckerAtNodes) {
  for (CellType t : kShapes) {
    const Points P = reference_nodes(t);
    ASSERT_EQ(P.rows(), nodes_per_cell(t));
    for (Index b = 0; b < P.rows(); ++b) {
      const ShapeVector N = shape_values(t, P.row(b).transpose());
      for (Index a = 0; a < P.rows(); ++a) EXPECT_NEAR(N[a], a == b ? 1.0 : 0.0, 1e-15) << cell_type_name(t);
    }
  }
}

TEST(Lagrange, HexNodeOrderIsGmsh) {
  const Points P = reference_nodes(CellType::Hexahedron);
  const double expect[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  for (int a = 0; a < 8; ++a)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(P(a, k), expect[a][k]);
}

TEST(Lagrange, PartitionOfUnityAndLinearReproduction) {
  std::mt19937 g(7);
  for (CellType t : kShapes) {
    const Points P = reference_nodes(t);
    for (int i = 0; i < 20; ++i) {
      const Eigen::Vector3d xi = random_point(t, g);
      const ShapeVector N = shape_values(t, xi);
      const NodeMatrix G = shape_gradients(t, xi);
      EXPECT_NEAR(N.sum(), 1.0, 1e-14);
      EXPECT_LT(G.colwise().sum().cwiseAbs().maxCoeff(), 1e-14);
      // sum_a X_a N_a(xi) = xi and sum_a X_a grad N_a = I
      for (int k = 0; k < cell_dim(t); ++k) {
        EXPECT_NEAR(N.dot(P.col(k)), xi[k], 1e-14);
        for (int l = 0; l < cell_dim(t); ++l) EXPECT_NEAR(G.col(l).dot(P.col(k)), k == l ? 1.0 : 0.0, 1e-14);
      }
    }
  }
}

TEST(Lagrange, GradientsMatchFiniteDifferences) {
  std::mt19937 g(11);
  const double h = 1e-6;
  for (CellType t : kShapes)
    for (int i = 0; i < 10; ++i) {
      const Eigen::Vector3d xi = random_point(t, g);
      const NodeMatrix G = shape_gradients(t, xi);
      ASSERT_EQ(G.rows(), nodes_per_cell(t));
      ASSERT_EQ(G.cols(), cell_dim(t));
      for (int k = 0; k < cell_dim(t); ++k) {
        Eigen::Vector3d e = Eigen::Vector3d::Zero();
        e[k] = h;
        const ShapeVector fd = (shape_values(t, xi + e) - shape_values(t, xi - e)) / (2 * h);
        for (int a = 0; a < G.rows(); ++a) EXPECT_NEAR(G(a, k), fd[a], 1e-8) << cell_type_name(t);
      }
    }
}

TEST(Lagrange, ReferenceContains) {
  EXPECT_TRUE(reference_contains(CellType::Triangle, {0.5, 0.5, 0}));
  EXPECT_FALSE(reference_contains(CellType::Triangle, {0.6, 0.5, 0}));
  EXPECT_TRUE(reference_contains(CellType::Quadrilateral, {1, 1, 7}));  // z ignored
  EXPECT_FALSE(reference_contains(CellType::Hexahedron, {0.5, 0.5, 1.1}));
  EXPECT_FALSE(reference_contains(CellType::Tetrahedron, {-0.01, 0.2, 0.2}));
}
