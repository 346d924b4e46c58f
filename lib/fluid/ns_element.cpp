#include "fluid/ns_element.hpp"

#include "fe/geometry.hpp"
#include "fluid/stabilization.hpp"

namespace fracfsi {

void ns_element(const ElementValues& ev, const NsElementSettings& s, const NsElementState& st, Eigen::VectorXd& Fe,
                Eigen::MatrixXd* Ke) {
  const int nn = ev.num_nodes(), d = ev.dim(), c = d + 1;
  const bool transient = s.dt > 0, newton = !s.picard && !s.stokes;
  const double rho = s.rho, mu = s.mu, nu = mu / rho;
  Fe.setZero(nn * c);
  if (Ke) Ke->setZero(nn * c, nn * c);
  Eigen::VectorXd N(nn), ugN(nn);
  Eigen::MatrixXd gradV(d, d);
  Eigen::VectorXd v(d), vdot(d), conv(d), gp(d), f(d), rM(d), adv(d);
  Eigen::Vector3d adv3;
  for (int q = 0; q < ev.num_points(); ++q) {
    const auto& dN = ev.grad(q);  // nn x d
    const double w = ev.JxW(q);
    N = ev.shape_values().row(q).transpose();
    v = st.v.transpose() * N;
    gradV = st.v.transpose() * dN;  // (i, j) = d v_i / d x_j
    const double p = st.p.dot(N);
    gp = dN.transpose() * st.p;
    vdot.setZero();
    if (transient) {
      vdot = s.a0 * v + s.a1 * (st.v_old.transpose() * N);
      if (s.a2 != 0) vdot += s.a2 * (st.v_old2.transpose() * N);
      vdot /= s.dt;
    }
    adv = s.stokes ? Eigen::VectorXd::Zero(d) : v;
    conv = gradV * adv;
    f.setZero();
    if (s.force && *s.force) f = (*s.force)(ev.point(q), s.time).head(d);
    rM = rho * (vdot + conv) + gp - f;
    if (st.grad_proj.size())  // mu div(G_h) ~ mu lap v
      for (int i = 0; i < d; ++i)
        for (int j = 0; j < d; ++j) rM[i] -= mu * dN.col(j).dot(st.grad_proj.col(i * d + j));
    const double div = gradV.trace();
    adv3.setZero();
    adv3.head(d) = adv;
    const Eigen::MatrixXd Jinv = jacobian_inverse(ev.jacobian(q));
    const Eigen::Matrix3d G = element_metric(Jinv, d);
    const Tau tau = stabilization_tau(G, adv3, nu, s.dt, d, s.reaction);
    const double tM = tau.momentum, tC = tau.continuity;
    ugN = dN * adv;
    // d tau_M / d v_bj = -tau_M^3 (G v)_j N_b, d tau_C = -(tau_C / tau_M) d tau_M (exact Newton).
    Eigen::VectorXd Gv = Eigen::VectorXd::Zero(d);
    if (newton && tM > 0) Gv = -tM * tM * tM * (G.topLeftCorner(d, d) * adv);
    const double rC = tM > 0 ? tC / tM : 0.0;

    // Residual.
    for (int a = 0; a < nn; ++a) {
      for (int i = 0; i < d; ++i)
        Fe[a * c + i] += w * (N[a] * (rho * (vdot[i] + conv[i]) - f[i]) + mu * dN.row(a).dot(gradV.row(i)) -
                              p * dN(a, i) + tM * ugN[a] * rM[i] + tC * rho * div * dN(a, i));
      Fe[a * c + d] += w * (N[a] * div + (tM / rho) * dN.row(a).dot(rM));
    }
    if (!Ke) continue;

    // Jacobian (tau frozen).
    Eigen::MatrixXd& K = *Ke;
    const double m0 = transient ? rho * s.a0 / s.dt : 0.0;
    for (int a = 0; a < nn; ++a)
      for (int b = 0; b < nn; ++b) {
        const double mb = m0 * N[b] + rho * ugN[b];  // d rM_i / d v_bi (diagonal part)
        const double lap = mu * dN.row(a).dot(dN.row(b));
        const double test = N[a] + tM * ugN[a];  // Galerkin + SUPG test weight
        for (int i = 0; i < d; ++i) {
          for (int j = 0; j < d; ++j) {
            double dR = newton ? rho * N[b] * gradV(i, j) : 0.0;  // d rM_i / d v_bj, off-diagonal part
            if (i == j) dR += mb;
            double k = test * dR + tC * rho * dN(a, i) * dN(b, j);
            if (i == j) k += lap;
            if (newton) {
              k += tM * N[b] * dN(a, j) * rM[i];  // SUPG test function v . grad w
              const double dtM = Gv[j] * N[b];           // tau_M(v)
              k += dtM * ugN[a] * rM[i] - rC * dtM * rho * div * dN(a, i);
            }
            K(a * c + i, b * c + j) += w * k;
          }
          K(a * c + i, b * c + d) += w * (-N[b] * dN(a, i) + tM * ugN[a] * dN(b, i));
        }
        for (int j = 0; j < d; ++j) {
          double k = N[a] * dN(b, j) + (tM / rho) * dN(a, j) * mb;
          if (newton) k += tM * N[b] * dN.row(a).dot(gradV.col(j)) + Gv[j] * N[b] / rho * dN.row(a).dot(rM);
          K(a * c + d, b * c + j) += w * k;
        }
        K(a * c + d, b * c + d) += w * (tM / rho) * dN.row(a).dot(dN.row(b));
      }
  }
}

}  // namespace fracfsi
