// The element Jacobian of ns_element is the derivative of its residual (finite differences), for
// Newton (steady and BDF), Stokes and on distorted Q1 / P1 cells; the tau bounds.
#include <gtest/gtest.h>

#include <random>

#include "fe/element_values.hpp"
#include "fluid/ns_element.hpp"
#include "fluid/stabilization.hpp"
#include "fluid_test_util.hpp"

using namespace fracfsi;

namespace {

double jacobian_mismatch(const Mesh& m, NsElementSettings s, unsigned seed) {
  const CellBlock& b = m.cell_block();
  ElementValues ev(m, b, 3);
  ev.reinit(0);
  const int nn = ev.num_nodes(), d = m.dim, c = d + 1;
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  NsElementState st;
  st.v.resize(nn, d), st.v_old.resize(nn, d), st.v_old2.resize(nn, d), st.p.resize(nn);
  for (int a = 0; a < nn; ++a) {
    for (int i = 0; i < d; ++i) st.v(a, i) = u(gen), st.v_old(a, i) = u(gen), st.v_old2(a, i) = u(gen);
    st.p[a] = u(gen);
  }
  const SpaceTimeVector f = [](const Eigen::Vector3d& x, double) { return Eigen::Vector3d(x.y(), -x.x(), 0.5); };
  s.force = &f;
  Eigen::VectorXd F0, Fp, Fm;
  Eigen::MatrixXd K;
  ns_element(ev, s, st, F0, &K);
  double worst = 0;
  const double h = 1e-6;
  for (int col = 0; col < nn * c; ++col) {
    const int a = col / c, i = col % c;
    auto bump = [&](double e) {
      NsElementState t = st;
      if (i < d) t.v(a, i) += e; else t.p[a] += e;
      return t;
    };
    ns_element(ev, s, bump(h), Fp, nullptr);
    ns_element(ev, s, bump(-h), Fm, nullptr);
    const Eigen::VectorXd fd = (Fp - Fm) / (2 * h);
    worst = std::max(worst, (fd - K.col(col)).norm() / std::max(1.0, K.col(col).norm()));
  }
  return worst;
}

Mesh one_cell(bool simplex, int dim) {
  Mesh m = dim == 2 ? test::box2(1, 1, 1, 1, simplex) : test::box3({0, 0, 0}, {1, 1, 1}, {1, 1, 1}, simplex);
  m.points(m.num_points() - 1, 0) += 0.2;  // distort
  m.points(m.num_points() - 1, 1) += 0.1;
  return m;
}

}  // namespace

TEST(NsElement, JacobianMatchesFiniteDifferences) {
  for (int dim : {2, 3})
    for (bool simplex : {false, true}) {
      const Mesh m = one_cell(simplex, dim);
      NsElementSettings s;
      s.rho = 3, s.mu = 0.05;
      EXPECT_LT(jacobian_mismatch(m, s, 1), 1e-6) << "steady " << dim << "D simplex=" << simplex;
      s.dt = 0.1, s.a0 = 1.5, s.a1 = -2, s.a2 = 0.5;
      EXPECT_LT(jacobian_mismatch(m, s, 2), 1e-6) << "BDF2 " << dim << "D simplex=" << simplex;
      s.stokes = true;
      EXPECT_LT(jacobian_mismatch(m, s, 3), 1e-6) << "Stokes " << dim << "D simplex=" << simplex;
    }
}

TEST(Stabilization, TauIsBoundedOnDegenerateCells) {
  for (double h : {1.0, 1e-3, 1e-8, 1e-14}) {
    Eigen::MatrixXd invJ = Eigen::MatrixXd::Identity(2, 2);
    invJ(1, 1) = 1 / h;  // a sliver: aspect ratio 1/h
    const Tau t = stabilization_tau(element_metric(invJ, 2), Eigen::Vector3d(1, 1, 0), 1e-3, 0, 2);
    EXPECT_TRUE(std::isfinite(t.momentum) && std::isfinite(t.continuity));
    EXPECT_GE(t.momentum, 0);
    EXPECT_LE(t.momentum, 1.0);
  }
  const Tau bad = stabilization_tau(Eigen::Matrix3d::Constant(NAN), Eigen::Vector3d(1, 0, 0), 1, 0, 2);
  EXPECT_EQ(bad.momentum, 0);
  EXPECT_EQ(bad.continuity, 0);
}
