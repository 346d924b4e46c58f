// Manufactured solution u = prod_k sin(pi x_k) on the unit square/cube, -Lap u = d pi^2 u,
// homogeneous Dirichlet data on all sides; P1 and Q1 in 2D and 3D, solved with CHOLMOD.
// Rates are least-squares slopes of log(error) against log(h).
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <iostream>

#include "fe/assembly.hpp"
#include "fe/dirichlet.hpp"
#include "fe/error_norms.hpp"
#include "fe_test_util.hpp"
#include "la/linear_solver.hpp"

using namespace fracfsi;

namespace {

double slope(const std::vector<double>& h, const std::vector<double>& e) {
  const int n = static_cast<int>(h.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int i = 0; i < n; ++i) {
    const double x = std::log(h[i]), y = std::log(e[i]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

void run(const test::Case& c, const std::vector<int>& ns) {
  const int d = c.dim;
  const double pi = M_PI;
  const auto u = [d, pi](const Eigen::Vector3d& x) {
    double v = 1;
    for (int k = 0; k < d; ++k) v *= std::sin(pi * x[k]);
    return v;
  };
  const auto grad = [d, pi](const Eigen::Vector3d& x) {
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (int k = 0; k < d; ++k) {
      g[k] = pi * std::cos(pi * x[k]);
      for (int l = 0; l < d; ++l)
        if (l != k) g[k] *= std::sin(pi * x[l]);
    }
    return g;
  };
  const auto f = [&u, d, pi](const Eigen::Vector3d& x) { return d * pi * pi * u(x); };
  const std::vector<std::string> all = {"left", "right", "bottom", "top", "front", "back"};

  std::vector<double> hs, el2, eh1;
  for (int n : ns) {
    const Mesh m = test::box(c, n);
    SparseMatrix K = stiffness_matrix(m);
    AssemblyOptions lo;
    lo.order = 4;
    Vector b = load_vector(m, f, lo);
    DirichletBC bc;
    for (int s = 0; s < 2 * d; ++s) bc.add(m, all[s], [](const Eigen::Vector3d&) { return 0.0; });
    apply_dirichlet(K, b, bc);
    auto solver = make_solver("cholmod");
    solver->factorize(K);
    const Vector uh = solver->solve(b);
    hs.push_back(1.0 / n);
    el2.push_back(l2_error(m, uh, u, 6));
    eh1.push_back(h1_seminorm_error(m, uh, grad, 6));
    std::cout << std::setw(6) << c.name() << "  n = " << std::setw(3) << n << "  dofs = " << std::setw(6)
              << m.num_points() << "  L2 = " << std::scientific << std::setprecision(4) << el2.back()
              << "  H1 = " << eh1.back() << std::defaultfloat << "  (" << solver->info().method << ", "
              << solver->info().setup_seconds + solver->info().seconds << " s)\n";
  }
  const double rl2 = slope(hs, el2), rh1 = slope(hs, eh1);
  std::cout << std::setw(6) << c.name() << "  fitted rates: L2 " << std::fixed << std::setprecision(3) << rl2
            << "  H1 " << rh1 << std::defaultfloat << "\n";
  EXPECT_NEAR(rl2, 2.0, 0.1) << c.name();
  EXPECT_NEAR(rh1, 1.0, 0.1) << c.name();
  for (size_t i = 1; i < el2.size(); ++i) {
    EXPECT_LT(el2[i], el2[i - 1]);
    EXPECT_LT(eh1[i], eh1[i - 1]);
  }
}

}  // namespace

TEST(PoissonConvergence, P1_2D) { run({2, true}, {8, 16, 32, 64}); }
TEST(PoissonConvergence, Q1_2D) { run({2, false}, {8, 16, 32, 64}); }
TEST(PoissonConvergence, P1_3D) { run({3, true}, {8, 12, 16, 20}); }
TEST(PoissonConvergence, Q1_3D) { run({3, false}, {4, 8, 16}); }
