#include <gtest/gtest.h>

#include <cmath>

#include "base/error.hpp"
#include "fe/assembly.hpp"
#include "fe_test_util.hpp"

using namespace fracfsi;

namespace {

const std::array<double, 3> kHi{2, 1, 1.5};

// Box mesh of a case: plain, perturbed, or perturbed + rotated.
Mesh make_mesh(const test::Case& c, int n, int variant) {
  Mesh m = test::box(c, n, kHi);
  if (variant >= 1) test::perturb_interior(m, kHi, 1.0 / n);
  if (variant >= 2) test::rotate(m, 0.7);
  return m;
}

double sum(const SparseMatrix& A) { return Eigen::RowVectorXd::Ones(A.rows()) * A * Vector::Ones(A.cols()); }

bool symmetric(const SparseMatrix& A, double tol) {
  const SparseMatrix At = A.transpose();
  return (A - At).norm() <= tol * A.norm();
}

}  // namespace

TEST(Assembly, MassMatrixSumsToMeasure) {
  for (const auto& c : test::kAllCases)
    for (int variant = 0; variant < 3; ++variant) {
      const Mesh m = make_mesh(c, 4, variant);
      const double vol = test::box_measure(c.dim, kHi);
      const SparseMatrix M = mass_matrix(m);
      EXPECT_NEAR(sum(M), vol, 1e-12 * vol) << c.name() << " variant " << variant;
      EXPECT_TRUE(symmetric(M, 1e-15)) << c.name();
      for (int k = 0; k < M.outerSize(); ++k)
        for (SparseMatrix::InnerIterator it(M, k); it; ++it)
          if (it.row() == it.col()) { EXPECT_GT(it.value(), 0); }
      // higher-order quadrature gives the same sum
      AssemblyOptions o;
      o.order = 5;
      EXPECT_NEAR(sum(mass_matrix(m, o)), vol, 1e-12 * vol);
    }
}

TEST(Assembly, VectorMassIsComponentwise) {
  for (const auto& c : test::kAllCases) {
    const Mesh m = make_mesh(c, 3, 1);
    AssemblyOptions o;
    o.components = c.dim;
    const SparseMatrix M = mass_matrix(m), Mv = mass_matrix(m, o);
    ASSERT_EQ(Mv.rows(), m.num_points() * c.dim);
    EXPECT_NEAR(sum(Mv), c.dim * test::box_measure(c.dim, kHi), 1e-12);
    Eigen::MatrixXd D = Eigen::MatrixXd(Mv), S = Eigen::MatrixXd(M);
    for (Index i = 0; i < m.num_points(); ++i)
      for (Index j = 0; j < m.num_points(); ++j)
        for (int a = 0; a < c.dim; ++a)
          for (int b = 0; b < c.dim; ++b)
            ASSERT_EQ(D(i * c.dim + a, j * c.dim + b), a == b ? S(i, j) : 0.0) << c.name();
  }
}

TEST(Assembly, StiffnessAnnihilatesConstantsAndIntegratesLinearEnergy) {
  for (const auto& c : test::kAllCases)
    for (int variant = 0; variant < 3; ++variant) {
      const Mesh m = make_mesh(c, 4, variant);
      const SparseMatrix K = stiffness_matrix(m);
      const double diag = K.diagonal().cwiseAbs().maxCoeff();
      EXPECT_LT((K * Vector::Ones(K.cols())).cwiseAbs().maxCoeff(), 1e-12 * diag) << c.name() << " " << variant;
      EXPECT_TRUE(symmetric(K, 1e-14));
      // u = a.x is in the FE space: u^T K u = |a|^2 |Omega|
      const Eigen::Vector3d a(0.3, -1.1, c.dim == 3 ? 0.7 : 0.0);
      Vector u(m.num_points());
      for (Index p = 0; p < m.num_points(); ++p) u[p] = a.dot(m.points.row(p).transpose());
      const double vol = test::box_measure(c.dim, kHi);
      EXPECT_NEAR(u.dot(K * u), a.squaredNorm() * vol, 1e-11 * vol) << c.name() << " " << variant;
      // vector stiffness: each component the scalar one
      AssemblyOptions o;
      o.components = c.dim;
      const SparseMatrix Kv = stiffness_matrix(m, o);
      Vector uv = Vector::Zero(m.num_points() * c.dim);
      for (Index p = 0; p < m.num_points(); ++p) uv[p * c.dim + c.dim - 1] = u[p];
      EXPECT_NEAR(uv.dot(Kv * uv), a.squaredNorm() * vol, 1e-11 * vol);
    }
}

TEST(Assembly, LoadVectors) {
  for (const auto& c : test::kAllCases) {
    const Mesh m = make_mesh(c, 4, 1);
    const double vol = test::box_measure(c.dim, kHi);
    AssemblyOptions o;
    o.order = 3;
    EXPECT_NEAR(load_vector(m, [](const Eigen::Vector3d&) { return 1.0; }, o).sum(), vol, 1e-12);
    // int x dx = (hi_x^2 / 2) * rest
    EXPECT_NEAR(load_vector(m, [](const Eigen::Vector3d& x) { return x.x(); }, o).sum(), vol * kHi[0] / 2, 1e-12);
    // the load of f = 1 equals M * 1
    const Vector f1 = load_vector(m, [](const Eigen::Vector3d&) { return 1.0; });
    EXPECT_LT((f1 - mass_matrix(m) * Vector::Ones(m.num_points())).cwiseAbs().maxCoeff(), 1e-15);
    // vector load: components separately
    o.components = c.dim;
    const Vector fv = vector_load_vector(m, [](const Eigen::Vector3d&) { return Eigen::Vector3d(1, 2, 3); }, o);
    for (int k = 0; k < c.dim; ++k) {
      double s = 0;
      for (Index p = 0; p < m.num_points(); ++p) s += fv[p * c.dim + k];
      EXPECT_NEAR(s, (k + 1) * vol, 1e-12);
    }
  }
}

TEST(Assembly, BoundaryIntegrals) {
  for (const auto& c : test::kAllCases) {
    const Mesh m = make_mesh(c, 4, 1);  // boundary nodes stay on the boundary
    const double side_right = c.dim == 2 ? kHi[1] : kHi[1] * kHi[2];
    const Vector g = boundary_load_vector(m, "right", [](const Eigen::Vector3d&) { return 1.0; });
    EXPECT_NEAR(g.sum(), side_right, 1e-12) << c.name();
    // only nodes on x = 2 are loaded
    for (Index p = 0; p < m.num_points(); ++p)
      if (std::abs(m.points(p, 0) - kHi[0]) > 1e-12) { EXPECT_EQ(g[p], 0.0); }
    // traction t = -n on "top" (y = 1): total force = -area * e_y
    AssemblyOptions o;
    o.components = c.dim;
    const Vector t = boundary_traction_vector(
        m, "top", [](const Eigen::Vector3d&, const Eigen::Vector3d& n) { return Eigen::Vector3d(-n); }, o);
    const double side_top = c.dim == 2 ? kHi[0] : kHi[0] * kHi[2];
    for (int k = 0; k < c.dim; ++k) {
      double s = 0;
      for (Index p = 0; p < m.num_points(); ++p) s += t[p * c.dim + k];
      EXPECT_NEAR(s, k == 1 ? -side_top : 0.0, 1e-12) << c.name();
    }
    // boundary mass matrix sums to the boundary measure
    const SparseMatrix Mb = assemble_boundary_matrix(m, "left", [](const ElementValues& ev, Eigen::MatrixXd& Ke) {
      for (int q = 0; q < ev.num_points(); ++q)
        for (int a = 0; a < ev.num_nodes(); ++a)
          for (int b = 0; b < ev.num_nodes(); ++b) Ke(a, b) += ev.N(q, a) * ev.N(q, b) * ev.JxW(q);
    });
    EXPECT_NEAR(sum(Mb), side_right, 1e-12);
    EXPECT_THROW(boundary_load_vector(m, "nowhere", [](const Eigen::Vector3d&) { return 1.0; }), InputError);
  }
}

TEST(Assembly, GenericKernelRegionAndReassembly) {
  for (const auto& c : test::kAllCases) {
    Mesh m = make_mesh(c, 4, 0);
    // region: cells whose centroid has x < 1 (half the box)
    std::vector<Index> half;
    const CellBlock& b = m.cells[0];
    for (Index r = 0; r < b.size(); ++r)
      if (cell_coordinates(m, b, r).col(0).mean() < 1.0) half.push_back(r);
    m.regions["half"] = half;
    AssemblyOptions o;
    o.region = "half";
    EXPECT_NEAR(sum(mass_matrix(m, o)), test::box_measure(c.dim, kHi) / 2, 1e-12) << c.name();
    // add_matrix into an existing pattern accumulates
    SparseMatrix A = sparsity_pattern(m);
    const Index nnz = A.nonZeros();
    const MatrixKernel k = [](const ElementValues& ev, Eigen::MatrixXd& Ke) {
      for (int q = 0; q < ev.num_points(); ++q) Ke += ev.JxW(q) * ev.grad(q) * ev.grad(q).transpose();
    };
    add_matrix(A, m, k);
    add_matrix(A, m, k);
    EXPECT_EQ(A.nonZeros(), nnz);
    EXPECT_LT((SparseMatrix(A - 2.0 * stiffness_matrix(m))).norm(), 1e-12 * A.norm());
    // pattern: symmetric, every diagonal entry present, coupling only within cells
    SparseMatrix P = sparsity_pattern(m);
    for (int j = 0; j < P.outerSize(); ++j) {
      bool diag = false;
      for (SparseMatrix::InnerIterator it(P, j); it; ++it) diag = diag || it.row() == j;
      EXPECT_TRUE(diag);
    }
    const int per_node = c.dim == 2 ? 9 : 27;  // interior node of the box; Kuhn/diagonal splits couple fewer
    int max_row = 0;
    for (int j = 0; j < P.outerSize(); ++j) max_row = std::max(max_row, int(P.outerIndexPtr()[j + 1] - P.outerIndexPtr()[j]));
    if (c.simplex) {
      EXPECT_LT(max_row, per_node);
    } else {
      EXPECT_EQ(max_row, per_node);
    }
  }
}

TEST(Assembly, ElementValuesInterpolation) {
  for (const auto& c : test::kAllCases) {
    Mesh m = make_mesh(c, 3, 1);
    Vector u(m.num_points() * 2);  // two components: (1 + 2x - y + 0.5z, 3)
    for (Index p = 0; p < m.num_points(); ++p) {
      u[2 * p] = 1 + 2 * m.points(p, 0) - m.points(p, 1) + 0.5 * m.points(p, 2);
      u[2 * p + 1] = 3;
    }
    for_each_element(m, cell_sets(m), 3, [&](const ElementValues& ev) {
      for (int q = 0; q < ev.num_points(); ++q) {
        const Eigen::Vector3d& x = ev.point(q);
        EXPECT_NEAR(ev.value(u, q, 2, 0), 1 + 2 * x.x() - x.y() + 0.5 * x.z(), 1e-13);
        EXPECT_NEAR(ev.value(u, q, 2, 1), 3.0, 1e-13);
        const Eigen::Vector3d gexp(2, -1, c.dim == 3 ? 0.5 : 0.0);
        EXPECT_LT((ev.gradient(u, q, 2, 0) - gexp).norm(), 1e-12);
      }
    });
  }
}
