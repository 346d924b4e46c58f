#include "solid/semismooth_newton.hpp"

#include <Eigen/CholmodSupport>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <set>

#include "base/error.hpp"
#include "base/parallel.hpp"
#include "la/linear_solver.hpp"

namespace fracfsi::solid {

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

using Triplet = Eigen::Triplet<double>;

// CHOLMOD supernodal Cholesky with access to the factor's size.
class Cholesky : public Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower> {
 public:
  // METIS nested dissection: on the 3D elasticity systems here the default ordering of CHOLMOD (as set
  // up by Eigen) gave 3.5 times the fill (bench/contact: 2.6e7 against 7.5e6 entries at 5 517 nodes).
  Cholesky() {
    cholmod().print = 0;
    cholmod().nmethods = 1;
    cholmod().method[0].ordering = CHOLMOD_METIS;
    cholmod().postorder = 1;
  }
  double factor_nonzeros() const {
    if (!m_cholmodFactor) return 0;
    return m_cholmodFactor->is_super ? double(m_cholmodFactor->xsize) : double(m_cholmodFactor->nzmax);
  }
};

// The connected components of the node graph of K (dof = node * dim + component): the bodies.
std::vector<int> node_components(const SparseMatrix& K, int dim, int& count) {
  const Index nn = K.rows() / dim;
  std::vector<Index> parent(static_cast<std::size_t>(nn));
  std::iota(parent.begin(), parent.end(), Index(0));
  auto root = [&](Index i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (int j = 0; j < K.outerSize(); ++j)
    for (SparseMatrix::InnerIterator it(K, j); it; ++it) {
      const Index a = root(it.row() / dim), b = root(j / dim);
      if (a != b) parent[a] = b;
    }
  std::vector<int> comp(static_cast<std::size_t>(nn), -1), id(static_cast<std::size_t>(nn), -1);
  count = 0;
  for (Index i = 0; i < nn; ++i) {
    const Index r = root(i);
    if (id[r] < 0) id[r] = count++;
    comp[i] = id[r];
  }
  return comp;
}

// u minus the mean translation of each component (K annihilates it exactly in exact arithmetic).
Vector remove_translations(const Vector& u, const std::vector<int>& comp, int ncomp, int dim) {
  if (ncomp == 0) return u;  // K does not annihilate translations: no shift
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(ncomp, dim);
  Eigen::VectorXd cnt = Eigen::VectorXd::Zero(ncomp);
  const Index nn = Index(comp.size());
  for (Index i = 0; i < nn; ++i) {
    cnt[comp[i]] += 1;
    for (int c = 0; c < dim; ++c) sum(comp[i], c) += u[i * dim + c];
  }
  Vector w = u;
  for (Index i = 0; i < nn; ++i)
    for (int c = 0; c < dim; ++c) w[i * dim + c] -= sum(comp[i], c) / cnt[comp[i]];
  return w;
}

double jump_of(const ContactNode& cn, const Vector& u, int dim) {
  double jump = 0;
  for (int comp = 0; comp < dim; ++comp) {
    double um = 0;
    for (std::size_t j = 0; j < cn.mortar_nodes.size(); ++j) um += cn.T[j] * u[cn.mortar_nodes[j] * dim + comp];
    jump += cn.normal[comp] * (u[cn.node * dim + comp] - um);
  }
  return jump;
}

}  // namespace

std::vector<char> active_set_from_displacement(const ContactSystem& cs, int dim, const Vector& u0) {
  const Index nc = Index(cs.nodes.size());
  double scale = u0.size() ? u0.cwiseAbs().maxCoeff() : 0.0;
  for (const ContactNode& cn : cs.nodes) scale = std::max(scale, std::abs(cn.gap));
  const double tol = 1e-9 * scale;
  std::vector<char> active(static_cast<std::size_t>(nc), 0);
  for (Index k = 0; k < nc; ++k) active[k] = cs.nodes[k].gap - jump_of(cs.nodes[k], u0, dim) <= tol;
  return active;
}

ContactSolution solve_contact(const SparseMatrix& K, const Vector& f, const DirichletBC& bc, const ContactSystem& cs,
                              int dim, const NewtonOptions& opt, std::vector<char> active, const ActiveSetCheck& check,
                              const StepLog& log) {
  const Index n = K.rows(), nc = Index(cs.nodes.size());
  if (K.cols() != n || f.size() != n) throw std::invalid_argument("solve_contact: size mismatch");
  if (n % dim != 0) throw std::invalid_argument("solve_contact: K is not num_points * dim square");
  std::vector<char> dirichlet(std::size_t(n), 0);
  Vector prescribed = Vector::Zero(n);
  for (const auto& [dof, v] : bc.values()) dirichlet[dof] = 1, prescribed[dof] = v;
  std::vector<Index> elim(static_cast<std::size_t>(nc));
  Eigen::VectorXd c(nc);  // complementarity constants c_k = K_ee (N/m); they only scale the hysteresis
  for (Index k = 0; k < nc; ++k) {
    const ContactNode& cn = cs.nodes[k];
    elim[k] = cn.node * dim + cn.component;
    c[k] = K.coeff(elim[k], elim[k]);
  }
  if (active.empty()) {
    active.assign(std::size_t(nc), 0);
    for (Index k = 0; k < nc; ++k) active[k] = cs.nodes[k].gap <= 0;
  }
  if (Index(active.size()) != nc) throw std::invalid_argument("solve_contact: initial active set size");
  int ncomp = 0;
  std::vector<int> comp = node_components(K, dim, ncomp);
  {
    // the shift needs K t = 0 for translations t (true of assembled elasticity, not of any SPD K)
    double kmax = 0;
    for (int j = 0; j < K.outerSize(); ++j)
      for (SparseMatrix::InnerIterator it(K, j); it; ++it) kmax = std::max(kmax, std::abs(it.value()));
    for (int cc = 0; cc < dim && ncomp > 0; ++cc) {
      Vector t = Vector::Zero(n);
      for (Index i = cc; i < n; i += dim) t[i] = 1;
      if (!((K * t).cwiseAbs().maxCoeff() <= 1e-9 * kmax)) ncomp = 0;
    }
  }

  // Fixed unknowns: every dof without a Dirichlet condition (col), the same in every step.
  std::vector<Index> col(std::size_t(n), -1);
  Index nf = 0;
  for (Index i = 0; i < n; ++i)
    if (!dirichlet[i]) col[i] = nf++;
  // The constraint row of node k solved for u_e: u_e = h_e + sum coef * u_j (j free or prescribed).
  auto for_each_coupling = [&](Index k, auto&& fn) {
    const ContactNode& cn = cs.nodes[k];
    const double ne = cn.normal[cn.component];
    for (int cc = 0; cc < dim; ++cc)
      if (cc != cn.component && cn.normal[cc] != 0) fn(cn.node * dim + cc, -cn.normal[cc] / ne);
    for (std::size_t j = 0; j < cn.mortar_nodes.size(); ++j)
      for (int cc = 0; cc < dim; ++cc)
        if (cn.normal[cc] != 0) fn(cn.mortar_nodes[j] * dim + cc, cn.T[j] * cn.normal[cc] / ne);
  };
  // 0. The pattern of Q^T K Q over all active sets: P^T |K| P with P = the union of all Q.
  SparseMatrix pattern;
  {
    std::vector<Triplet> trip;
    trip.reserve(std::size_t(nf) + std::size_t(nc) * 16);
    for (Index i = 0; i < n; ++i)
      if (col[i] >= 0) trip.emplace_back(int(i), int(col[i]), 1.0);
    for (Index k = 0; k < nc; ++k)
      for_each_coupling(k, [&](Index j, double) {
        if (col[j] >= 0) trip.emplace_back(int(elim[k]), int(col[j]), 1.0);
      });
    SparseMatrix P(static_cast<int>(n), static_cast<int>(nf));
    P.setFromTriplets(trip.begin(), trip.end());
    const SparseMatrix absK = K.cwiseAbs();
    const SparseMatrix KP = absK * P;
    pattern = SparseMatrix(P.transpose()) * KP;
    pattern.makeCompressed();
    std::fill(pattern.valuePtr(), pattern.valuePtr() + pattern.nonZeros(), 0.0);
  }

  // neighbours among the contact nodes (through the pattern of K)
  std::vector<std::vector<Index>> neighbours(static_cast<std::size_t>(nc));
  {
    std::vector<Index> contact_of(std::size_t(n / dim), -1);
    for (Index k = 0; k < nc; ++k) contact_of[cs.nodes[k].node] = k;
    for (Index k = 0; k < nc; ++k) {
      const Index dof = cs.nodes[k].node * dim;
      for (SparseMatrix::InnerIterator it(K, int(dof)); it; ++it) {
        const Index m = contact_of[it.row() / dim];
        if (m >= 0 && m != k && (neighbours[k].empty() || neighbours[k].back() != m)) neighbours[k].push_back(m);
      }
    }
  }
  const bool use_cholmod = opt.linear_solver == "cholmod";
  Cholesky chol;
  bool analysed = false, have_factor = false;
  Vector z_prev;
  double last_factor_seconds = 0, cg_seconds = 0;
  Index changed = 0;  // nodes whose state changed in the last update
  std::set<std::vector<char>> seen{active};
  bool extrapolate = opt.extrapolate, extrapolated_last = false, extrapolated_any = false;
  ContactSolution sol;
  for (int it = 1; it <= opt.max_iterations; ++it) {
    const double t0 = now();
    if (check) check(active);
    NewtonStep step;
    // 1. u = Q z + h: identity on the free dofs that no active constraint solves for, Dirichlet values,
    //    and for active k (eq_contact_constr_discrete) u_e = (g_k + sum_i T_ki n_k . u(i) - sum_{c != e} n_c u_c(k)) / n_e.
    std::vector<char> eliminated(std::size_t(n), 0);
    for (Index k = 0; k < nc; ++k)
      if (active[k]) eliminated[elim[k]] = 1;
    Vector h = prescribed;
    std::vector<Triplet> trip;
    trip.reserve(std::size_t(nf) + std::size_t(nc) * 16);
    for (Index i = 0; i < n; ++i)
      if (col[i] >= 0 && !eliminated[i]) trip.emplace_back(int(i), int(col[i]), 1.0);
    for (Index k = 0; k < nc; ++k) {
      if (!active[k]) continue;
      const ContactNode& cn = cs.nodes[k];
      const Index e = elim[k];
      h[e] += cn.gap / cn.normal[cn.component];
      for_each_coupling(k, [&](Index j, double coef) {
        if (dirichlet[j]) h[e] += coef * prescribed[j];
        else if (eliminated[j]) throw std::logic_error("solve_contact: constraint refers to an eliminated dof");
        else trip.emplace_back(int(e), int(col[j]), coef);
      });
    }
    SparseMatrix Q(static_cast<int>(n), static_cast<int>(nf));
    Q.setFromTriplets(trip.begin(), trip.end());
    const SparseMatrix Qt = Q.transpose();
    // 2. The SPD step Q^T K Q z = Q^T (f - K h) in the fixed pattern; decoupled rows for eliminated dofs.
    Vector z;
    Vector u = h;
    if (nf > 0) {
      SparseMatrix A = Qt * (K * Q);
      {
        std::vector<Triplet> d;
        for (Index k = 0; k < nc; ++k)
          if (active[k]) d.emplace_back(int(col[elim[k]]), int(col[elim[k]]), c[k]);
        SparseMatrix Dg(static_cast<int>(nf), static_cast<int>(nf));
        Dg.setFromTriplets(d.begin(), d.end());
        A = A + Dg + pattern;
      }
      A.makeCompressed();
      if (A.nonZeros() != pattern.nonZeros()) throw std::logic_error("solve_contact: reduced matrix outside its pattern");
      const double t1 = now();
      step.assembly_seconds = t1 - t0;
      const std::string singular = std::string("semismooth Newton step ") + std::to_string(it) +
                                   ": the stiffness matrix on the free dofs is singular (zero pivot in the "
                                   "factorisation; a body not held against rigid motion?)";
      std::unique_ptr<LinearSolver> other;
      auto factorize = [&]() {
        const double tf = now();
        if (use_cholmod) {
          if (!analysed) chol.analyzePattern(A), analysed = true;
          chol.factorize(A);
          if (chol.info() != Eigen::Success) throw SolverError(singular);
          step.factor_nonzeros = chol.factor_nonzeros();
        } else {
          other = make_solver(opt.linear_solver);
          try {
            other->factorize(A);
          } catch (const SolverError& e) {
            throw SolverError(singular + ": " + e.what());
          }
        }
        have_factor = true;
        ++step.factorizations;
        last_factor_seconds = mpi_max(now() - tf);  // timing decisions agree over the ranks
        step.factor_seconds += last_factor_seconds;
      };
      auto precondition = [&](const Vector& r) -> Vector {
        if (!use_cholmod) return other->solve(r);
        Vector x = chol.solve(r);
        if (chol.info() != Eigen::Success || !x.allFinite()) throw SolverError(singular);
        return x;
      };
      // The unknowns are solved for as w = z - z_t, u = Q w + h_t + t: t is the mean translation of each
      // body (K t = 0), z_t its free part and h_t = Q z_t + h - t, so that a stiff body moving almost
      // rigidly is represented by a small w without the rounding of |u| (stiffness ratios 1e6).
      Vector ht = h, tfull = Vector::Zero(n), zt = Vector::Zero(nf);
      auto residual_w = [&](const Vector& ww) -> Vector { return Qt * (f - K * (Q * ww + ht)); };
      // Solves A w = Q^T (f - K (Q w + h_t)) by iterative refinement, each correction by conjugate gradients
      // preconditioned with the current factorisation (one iteration when it is A's own). false if a
      // correction needs more than `max_cg` iterations or `budget` seconds.
      auto refine = [&](Vector& ww, int max_cg, double budget, int max_outer) -> bool {
        const double start = now();
        double last = -1;
        for (int outer = 0; outer < max_outer; ++outer) {
          const Vector r0 = residual_w(ww);
          const double rn = r0.norm();
          if (rn == 0 || (outer >= 1 + opt.refinement_steps && last >= 0 && rn > 0.25 * last)) break;
          last = rn;
          // PCG on A dw = r0
          Vector dw = Vector::Zero(nf), r = r0, y = precondition(r), p = y;
          double ry = r.dot(y);
          bool done = false;
          for (int k = 0; k < max_cg && mpi_max(now() - start) <= budget; ++k) {
            const Vector Ap = A * p;
            const double pAp = p.dot(Ap);
            if (!(pAp > 0)) throw SolverError(singular);
            const double alpha = ry / pAp;
            dw += alpha * p;
            r -= alpha * Ap;
            ++step.linear_iterations;
            if (r.norm() <= 1e-10 * rn) {
              done = true;
              break;
            }
            y = precondition(r);
            const double ry1 = r.dot(y);
            p = y + (ry1 / ry) * p;
            ry = ry1;
          }
          if (!done) return false;
          ww += dw;
        }
        return true;
      };
      const int full = 2 + opt.refinement_steps + 4;
      auto shift = [&](Vector& zz) {  // z -> w about the translations of u = Q z + h
        if (ncomp == 0) return;
        tfull = remove_translations(Vector(Q * zz + h), comp, ncomp, dim);
        tfull = Vector(Q * zz + h) - tfull;
        zt.setZero();
        for (Index i = 0; i < n; ++i)
          if (col[i] >= 0 && !eliminated[i]) zt[col[i]] = tfull[i];
        ht = Q * zt + h - tfull;
        zz -= zt;
      };
      // warm start: the previous step's z (the dofs the new active set solves for are decoupled: 0)
      const bool warm = z_prev.size() == nf;
      z = warm ? z_prev : Vector::Zero(nf);
      for (Index k = 0; k < nc; ++k)
        if (active[k]) z[col[elim[k]]] = 0;
      bool ok = false;
      // the correction has about 8 times the number of changed nodes CG iterations (rank of the change)
      if (have_factor && opt.reuse_factorization &&
          8.0 * double(changed) * cg_seconds < 0.5 * last_factor_seconds) {
        Vector trial = z;
        shift(trial);
        // worth it while cheaper than refactorising: at most half the last factorisation's time
        ok = refine(trial, opt.max_cg_iterations, 0.5 * last_factor_seconds, full);
        if (ok) z = trial;
      }
      if (!ok) {
        factorize();
        ht = h, tfull.setZero(), zt.setZero();
        if (!warm && !refine(z, 50, 1e300, 1)) throw SolverError(singular + ": the solve does not converge");
        shift(z);
        if (!refine(z, 50, 1e300, full)) throw SolverError(singular + ": iterative refinement does not converge");
      }
      // z holds w now
      const Vector v = Q * z + ht;  // u - t
      u = v + tfull;
      z_prev = z + zt;
      if (step.linear_iterations > 0)
        cg_seconds = mpi_max(now() - t1 - step.factor_seconds) / double(step.linear_iterations);
      // a solve that did not reduce the residual to rounding level: singular or nearly so
      const Vector res = residual_w(z);
      const double bnorm = (Qt * (f - K * ht)).cwiseAbs().maxCoeff() + (A.cwiseAbs() * z.cwiseAbs()).maxCoeff();
      if (!(res.cwiseAbs().maxCoeff() <= 1e-8 * std::max(bnorm, 1e-300)))
        throw SolverError(singular + ": backward error " + std::to_string(res.cwiseAbs().maxCoeff() / bnorm));
      step.solve_seconds = now() - t1 - step.factor_seconds;
      sol.residual = f - K * v;
    } else {
      sol.residual = f - K * remove_translations(u, comp, ncomp, dim);
    }
    sol.u = u;
    // 3. Multipliers and jumps; the new active set from the complementarity function.
    sol.mu = Eigen::VectorXd::Zero(nc);
    sol.jump = Eigen::VectorXd::Zero(nc);
    const double umax = sol.u.size() ? sol.u.cwiseAbs().maxCoeff() : 0.0;
    std::vector<char> next = active;
    for (Index k = 0; k < nc; ++k) {
      const ContactNode& cn = cs.nodes[k];
      const double jump = jump_of(cn, sol.u, dim);
      sol.jump[k] = jump;
      if (active[k]) sol.mu[k] = sol.residual[elim[k]] / cn.normal[cn.component];
      const double chi = sol.mu[k] + c[k] * (jump - cn.gap);
      const double tol = opt.tolerance * c[k] * umax;
      if (chi > tol) next[k] = 1;
      else if (chi < -tol) next[k] = 0;
      step.active += active[k];
      step.entered += next[k] && !active[k];
      step.left += !next[k] && active[k];
    }
    step.unknowns = nf - Index(std::count(active.begin(), active.end(), 1));
    if (next == active) {
      step.seconds = now() - t0;
      sol.history.push_back(step);
      sol.iterations = it;
      if (log) log(it, step);
      sol.active = active;
      return sol;
    }
    if (seen.count(next) && extrapolated_any) {
      // the path went through extrapolated sets: not a cycle of the plain method; restart its record
      seen.clear();
      extrapolate = extrapolated_any = false;
    }
    if (seen.count(next))
      throw SolverError("semismooth Newton: the active set cycles (step " + std::to_string(it) +
                        " returns to an earlier set of " + std::to_string(std::count(next.begin(), next.end(), 1)) +
                        " active nodes; " + std::to_string(step.entered) + " entered, " + std::to_string(step.left) +
                        " left)");
    // 4. Release extrapolation: a step that only releases nodes also releases as many further ones, those
    //    with the smallest pressure mu_k / D_kk among the nodes that stay active.
    if (extrapolated_last && step.entered > 0) extrapolate = false;  // it overshot: plain steps from here
    extrapolated_last = false;
    Index rim = 0;  // nodes that stay active next to a released one (the rim of the released band)
    if (extrapolate && step.entered == 0 && step.left > 0) {
      for (Index k = 0; k < nc; ++k) {
        if (!next[k]) continue;
        bool near = false;
        for (Index m : neighbours[k]) near = near || (active[m] && !next[m]);
        rim += near;
      }
    }
    // only while the released band is at least two nodes wide: a narrower band is within the mesh
    // resolution of the contact rim and its extrapolation would overshoot
    std::size_t want = 0;
    if (extrapolate && step.entered == 0 && step.left > 0 && step.left >= 2 * rim) want = std::size_t(step.left);
    if (want > 0) {
      std::vector<std::pair<double, Index>> keep;
      for (Index k = 0; k < nc; ++k)
        if (next[k]) keep.emplace_back(sol.mu[k] / std::max(cs.nodes[k].weight, 1e-300), k);
      const std::size_t extra = std::min<std::size_t>(want, keep.size() > 0 ? keep.size() - 1 : 0);
      std::partial_sort(keep.begin(), keep.begin() + std::ptrdiff_t(extra), keep.end());
      std::vector<char> trial = next;
      for (std::size_t a = 0; a < extra; ++a) trial[keep[a].second] = 0;
      if (extra > 0 && !seen.count(trial)) {
        next = std::move(trial);
        step.extrapolated = Index(extra);
        extrapolated_last = extrapolated_any = true;
      }
    }
    step.seconds = now() - t0;
    sol.history.push_back(step);
    sol.iterations = it;
    if (log) log(it, step);
    seen.insert(next);
    changed = 0;
    for (Index k = 0; k < nc; ++k) changed += next[k] != active[k];
    active = std::move(next);
  }
  throw SolverError("semismooth Newton: no convergence in " + std::to_string(opt.max_iterations) +
                    " steps (the active set still changes; raise --max-iterations?)");
}

}  // namespace fracfsi::solid
