#include "fluid/nitsche.hpp"

#include <algorithm>

#include "fe/geometry.hpp"

namespace fracfsi {

namespace {

// Per point: N, physical dN, normal n (fluid outward), penalty, slip r = v - g, v.n.
struct WallEval {
  Eigen::VectorXd N, dNn;  // dNn = grad N . n
  Eigen::MatrixXd dN;
  Eigen::VectorXd v, r, n, gradVn;
  double p = 0, pen = 0, vn = 0;
};

void eval(const ElementValues& ev, const WallPoint& wp, const Eigen::RowVectorXd& g, const NitscheSettings& s,
          const NsElementState& st, int q, WallEval& e) {
  const int d = ev.dim();
  e.N = ev.shape_values().row(q).transpose();
  e.dN = ev.grad(q);
  e.n = -wp.normal.head(d);
  e.dNn = e.dN * e.n;
  e.v = st.v.transpose() * e.N;
  e.r = e.v - g.head(d).transpose();
  e.gradVn = (st.v.transpose() * e.dN) * e.n;
  e.p = st.p.dot(e.N);
  e.vn = e.v.dot(e.n);
  const Eigen::MatrixXd Jinv = jacobian_inverse(ev.jacobian(q));  // d x d
  const double hn = 1.0 / (Jinv.transpose() * e.n).norm();
  e.pen = s.gamma * (s.mu / hn + (s.dt > 0 ? s.rho * hn / (12 * s.dt) : 0.0));
}

}  // namespace

void nitsche_wall(const ElementValues& ev, const WallPoint* wall, const Eigen::MatrixXd& g, const NitscheSettings& s,
                  const NsElementState& st, Eigen::VectorXd& Fe, Eigen::MatrixXd* Ke) {
  const int nn = ev.num_nodes(), d = ev.dim(), c = d + 1;
  const bool conv = !s.stokes, newton = !s.stokes && !s.picard;
  Fe.setZero(nn * c);
  if (Ke) Ke->setZero(nn * c, nn * c);
  WallEval e;
  for (int q = 0; q < ev.num_points(); ++q) {
    const WallPoint& wp = wall[q];
    eval(ev, wp, g.row(q), s, st, q, e);
    const double w = wp.w;
    const double beta = conv ? std::min(s.rho * e.vn, 0.0) : 0.0;  // rho min(v.n, 0)
    for (int a = 0; a < nn; ++a) {
      for (int i = 0; i < d; ++i)
        Fe[a * c + i] += w * (-(s.mu * e.gradVn[i] - e.p * e.n[i]) * e.N[a] - s.mu * e.dNn[a] * e.r[i] +
                              (e.pen - beta) * e.r[i] * e.N[a]);
      Fe[a * c + d] += w * (-e.N[a] * e.r.dot(e.n));
    }
    if (!Ke) continue;
    Eigen::MatrixXd& K = *Ke;
    for (int a = 0; a < nn; ++a)
      for (int b = 0; b < nn; ++b) {
        const double vv = w * (-s.mu * e.dNn[b] * e.N[a] - s.mu * e.dNn[a] * e.N[b] + (e.pen - beta) * e.N[a] * e.N[b]);
        for (int i = 0; i < d; ++i) {
          K(a * c + i, b * c + i) += vv;
          if (newton && beta < 0)  // d beta / d v_bj = rho n_j N_b
            for (int j = 0; j < d; ++j) K(a * c + i, b * c + j) -= w * s.rho * e.n[j] * e.N[b] * e.r[i] * e.N[a];
          K(a * c + i, b * c + d) += w * e.N[b] * e.n[i] * e.N[a];
          K(a * c + d, b * c + i) -= w * e.N[a] * e.N[b] * e.n[i];
        }
      }
  }
}

Eigen::MatrixXd nitsche_traction(const ElementValues& ev, const WallPoint* wall, const Eigen::MatrixXd& g,
                                 const NitscheSettings& s, const NsElementState& st) {
  const int d = ev.dim();
  Eigen::MatrixXd t = Eigen::MatrixXd::Zero(ev.num_points(), 3);
  WallEval e;
  for (int q = 0; q < ev.num_points(); ++q) {
    eval(ev, wall[q], g.row(q), s, st, q, e);
    const double beta = s.stokes ? 0.0 : std::min(s.rho * e.vn, 0.0);
    for (int i = 0; i < d; ++i) t(q, i) = -(s.mu * e.gradVn[i] - e.p * e.n[i]) + (e.pen - beta) * e.r[i];
  }
  return t;
}

}  // namespace fracfsi
