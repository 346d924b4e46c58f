#include "fluid/nitsche.hpp"

#include <algorithm>

#include "fe/geometry.hpp"

namespace fracfsi {

namespace {

// Per point: the trace part (N, v, r = v - g, v.n, penalty) from ev, the flux part (N, dN, grad N . n,
// grad v n, p) from flux_ev (= ev for a cell's own flux); n the fluid's outward normal.
struct WallEval {
  Eigen::VectorXd N, Nf, dNn;  // dNn = grad N_f . n
  Eigen::VectorXd v, r, n, gradVn;
  double p = 0, pen = 0, vn = 0;
};

void eval(const ElementValues& ev, const ElementValues& fev, const WallPoint& wp, const Eigen::RowVectorXd& g,
          const NitscheSettings& s, const NsElementState& st, const NsElementState& fst, int q, WallEval& e) {
  const int d = ev.dim();
  e.N = ev.shape_values().row(q).transpose();
  e.Nf = fev.shape_values().row(q).transpose();
  const Eigen::MatrixXd dN = fev.grad(q);
  e.n = -wp.normal.head(d);
  e.dNn = dN * e.n;
  e.v = st.v.transpose() * e.N;
  e.r = e.v - g.head(d).transpose();
  e.gradVn = (fst.v.transpose() * dN) * e.n;
  e.p = fst.p.dot(e.Nf);
  e.vn = e.v.dot(e.n);
  const Eigen::MatrixXd Jinv = jacobian_inverse(ev.jacobian(q));  // d x d
  const double hn = 1.0 / (Jinv.transpose() * e.n).norm();
  e.pen = s.gamma * (s.mu / hn + (s.dt > 0 ? s.rho * hn / (12 * s.dt) : 0.0));
}

}  // namespace

void nitsche_wall(const ElementValues& ev, const ElementValues* flux_ev, const WallPoint* wall,
                  const Eigen::MatrixXd& g, const NitscheSettings& s, const NsElementState& st,
                  const NsElementState* flux_st, Eigen::VectorXd& Fe, Eigen::MatrixXd* Ke) {
  const bool split = flux_ev && flux_st;
  const ElementValues& fev = split ? *flux_ev : ev;
  const NsElementState& fst = split ? *flux_st : st;
  const int nn = ev.num_nodes(), d = ev.dim(), c = d + 1;
  const int off = split ? nn : 0, m = nn + (split ? fev.num_nodes() : 0);  // flux dofs from node `off`
  const bool conv = !s.stokes, newton = !s.stokes && !s.picard;
  Fe.setZero(m * c);
  if (Ke) Ke->setZero(m * c, m * c);
  WallEval e;
  for (int q = 0; q < ev.num_points(); ++q) {
    const WallPoint& wp = wall[q];
    eval(ev, fev, wp, g.row(q), s, st, fst, q, e);
    const double w = wp.w;
    const double beta = conv ? std::min(s.rho * e.vn, 0.0) : 0.0;  // rho min(v.n, 0)
    for (int a = 0; a < nn; ++a)
      for (int i = 0; i < d; ++i)
        Fe[a * c + i] += w * (-(s.mu * e.gradVn[i] - e.p * e.n[i]) + (e.pen - beta) * e.r[i]) * e.N[a];
    for (int a = 0; a < fev.num_nodes(); ++a) {
      const int A = off + a;
      for (int i = 0; i < d; ++i) Fe[A * c + i] -= w * s.mu * e.dNn[a] * e.r[i];
      Fe[A * c + d] += w * (-e.Nf[a] * e.r.dot(e.n));
    }
    if (!Ke) continue;
    Eigen::MatrixXd& K = *Ke;
    for (int a = 0; a < nn; ++a)
      for (int b = 0; b < nn; ++b) {
        const double vv = w * (e.pen - beta) * e.N[a] * e.N[b];
        for (int i = 0; i < d; ++i) {
          K(a * c + i, b * c + i) += vv;
          if (newton && beta < 0)  // d beta / d v_bj = rho n_j N_b
            for (int j = 0; j < d; ++j) K(a * c + i, b * c + j) -= w * s.rho * e.n[j] * e.N[b] * e.r[i] * e.N[a];
        }
      }
    for (int a = 0; a < nn; ++a)  // trace (own) x flux
      for (int b = 0; b < fev.num_nodes(); ++b) {
        const int B = off + b;
        const double vv = -w * s.mu * e.dNn[b] * e.N[a];
        for (int i = 0; i < d; ++i) {
          K(a * c + i, B * c + i) += vv;  // -mu grad v n . w
          K(B * c + i, a * c + i) += vv;  // -mu grad w n . v
          K(a * c + i, B * c + d) += w * e.Nf[b] * e.n[i] * e.N[a];
          K(B * c + d, a * c + i) -= w * e.Nf[b] * e.N[a] * e.n[i];
        }
      }
  }
}

Eigen::MatrixXd nitsche_traction(const ElementValues& ev, const ElementValues* flux_ev, const WallPoint* wall,
                                 const Eigen::MatrixXd& g, const NitscheSettings& s, const NsElementState& st,
                                 const NsElementState* flux_st) {
  const bool split = flux_ev && flux_st;
  const int d = ev.dim();
  Eigen::MatrixXd t = Eigen::MatrixXd::Zero(ev.num_points(), 3);
  WallEval e;
  for (int q = 0; q < ev.num_points(); ++q) {
    eval(ev, split ? *flux_ev : ev, wall[q], g.row(q), s, st, split ? *flux_st : st, q, e);
    const double beta = s.stokes ? 0.0 : std::min(s.rho * e.vn, 0.0);
    for (int i = 0; i < d; ++i) t(q, i) = -(s.mu * e.gradVn[i] - e.p * e.n[i]) + (e.pen - beta) * e.r[i];
  }
  return t;
}

}  // namespace fracfsi
