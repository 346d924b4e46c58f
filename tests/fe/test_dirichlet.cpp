#include <gtest/gtest.h>

#include "base/error.hpp"
#include "fe/assembly.hpp"
#include "fe/dirichlet.hpp"
#include "fe/error_norms.hpp"
#include "fe_test_util.hpp"
#include "la/linear_solver.hpp"

using namespace fracfsi;

namespace {
const std::vector<std::string> kSides2 = {"left", "right", "bottom", "top"};
const std::vector<std::string> kSides3 = {"left", "right", "bottom", "top", "front", "back"};
const std::vector<std::string>& sides(int dim) { return dim == 2 ? kSides2 : kSides3; }
}  // namespace

TEST(Dirichlet, BoundaryNodes) {
  for (const auto& c : test::kAllCases) {
    const int n = 4;
    const Mesh m = test::box(c, n);
    const Index all = m.num_points();
    const Index inner = c.dim == 2 ? (n - 1) * (n - 1) : (n - 1) * (n - 1) * (n - 1);
    const std::vector<Index> bn = boundary_nodes(m, sides(c.dim));
    EXPECT_EQ(Index(bn.size()), all - inner) << c.name();
    EXPECT_TRUE(std::is_sorted(bn.begin(), bn.end()));
    const std::vector<Index> left = boundary_nodes(m, "left");
    EXPECT_EQ(Index(left.size()), c.dim == 2 ? n + 1 : (n + 1) * (n + 1));
    for (Index p : left) EXPECT_EQ(m.points(p, 0), 0.0);
    EXPECT_THROW(boundary_nodes(m, "nowhere"), InputError);
  }
}

TEST(Dirichlet, SymmetricEliminationKeepsSpdAndImposesValues) {
  const Mesh m = test::box({2, false}, 5);
  const SparseMatrix K0 = stiffness_matrix(m) + mass_matrix(m);
  const Vector b0 = load_vector(m, [](const Eigen::Vector3d& x) { return 1 + x.x(); });
  DirichletBC bc;
  bc.add(m, "left", [](const Eigen::Vector3d& x) { return 2 + x.y(); });
  bc.add(m, "bottom", [](const Eigen::Vector3d& x) { return -1 + x.x(); });  // overwrites the shared corner
  const Index corner = 0;                                                     // node (0,0)
  EXPECT_EQ(bc.values().at(corner), -1.0);
  SparseMatrix K = K0;
  Vector b = b0;
  apply_dirichlet(K, b, bc);
  const SparseMatrix Kt = K.transpose();
  EXPECT_EQ((K - Kt).norm(), 0.0);
  for (Index d : bc.dofs()) {
    EXPECT_EQ(K.coeff(d, d), 1.0);
    EXPECT_EQ(K.col(d).norm(), 1.0);
  }
  const Vector x = solve_linear(K, b, "cholmod");
  for (const auto& [d, v] : bc.values()) EXPECT_NEAR(x[d], v, 1e-14);
  // same as solving the reduced system: free rows of K0 x = b0 hold
  const Vector r = K0 * x - b0;
  std::vector<char> fixed(x.size(), 0);
  for (Index d : bc.dofs()) fixed[d] = 1;
  for (Index i = 0; i < x.size(); ++i)
    if (!fixed[i]) { EXPECT_NEAR(r[i], 0.0, 1e-12); }
  // rhs-only variant with the original matrix gives the same b
  Vector b2 = b0;
  apply_dirichlet_rhs(K0, b2, bc);
  EXPECT_LT((b2 - b).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Dirichlet, VectorComponentsAndMissingDiagonal) {
  const Mesh m = test::box({3, true}, 2);
  DirichletBC bc;
  bc.add_vector(m, "left", [](const Eigen::Vector3d& x) { return Eigen::Vector3d(1, x.y(), x.z()); }, 3);
  for (Index p : boundary_nodes(m, "left")) {
    EXPECT_EQ(bc.values().at(3 * p), 1.0);
    EXPECT_EQ(bc.values().at(3 * p + 2), m.points(p, 2));
  }
  SparseMatrix A(4, 4);  // no diagonal entries at all
  A.insert(0, 1) = 1;
  A.insert(1, 0) = 1;
  A.makeCompressed();
  Vector b = Vector::Ones(4);
  DirichletBC d;
  d.set(2, 5.0);
  apply_dirichlet(A, b, d, 3.0);
  EXPECT_EQ(A.coeff(2, 2), 3.0);
  EXPECT_EQ(b[2], 15.0);
}

// Linear exact solution, Dirichlet data on all sides, perturbed mesh: reproduced to rounding.
TEST(Dirichlet, LinearPatchTest) {
  const std::array<double, 3> hi{1, 1, 1};
  for (const auto& c : test::kAllCases) {
    const int n = c.dim == 2 ? 8 : 5;
    Mesh m = test::box(c, n, hi);
    test::perturb_interior(m, hi, 1.0 / n);
    const auto u = [](const Eigen::Vector3d& x) { return 1 + 2 * x.x() - 3 * x.y() + 0.5 * x.z(); };
    SparseMatrix K = stiffness_matrix(m);
    Vector b = Vector::Zero(m.num_points());
    DirichletBC bc;
    for (const auto& s : sides(c.dim)) bc.add(m, s, u);
    apply_dirichlet(K, b, bc);
    SolveInfo info;
    const Vector uh = solve_linear(K, b, "cholmod", &info);
    double err = 0;
    for (Index p = 0; p < m.num_points(); ++p) err = std::max(err, std::abs(uh[p] - u(m.points.row(p).transpose())));
    EXPECT_LT(err, 1e-10) << c.name();
    EXPECT_LT(l2_error(m, uh, u), 1e-10) << c.name();
    EXPECT_LT(h1_seminorm_error(m, uh, [&](const Eigen::Vector3d&) {
                return Eigen::Vector3d(2, -3, c.dim == 3 ? 0.5 : 0.0);
              }),
              1e-9)
        << c.name();
  }
}
