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


namespace {

// Setup: the data fixed over all steps (eliminated dof and complementarity constant of each
// contact node, the bodies, the free-dof numbering, the pattern of Q^T K Q, the contact neighbours).
struct ContactSetup {
  const SparseMatrix& K;
  const Vector* fp = nullptr;  // f of the current solve (the setup does not depend on it)
  const ContactSystem& cs;
  const int dim;
  Index n = 0, nc = 0;
  std::vector<char> dirichlet;
  Vector prescribed;
  std::vector<Index> elim;
  Eigen::VectorXd c;  // complementarity constants c_k = K_ee (N/m); they only scale the hysteresis
  int ncomp = 0;
  std::vector<int> comp;
  std::vector<Index> col;  // fixed unknowns: every dof without a Dirichlet condition, the same in every step
  Index nf = 0;
  SparseMatrix pattern;
  std::vector<std::vector<Index>> neighbours;

  ContactSetup(const SparseMatrix& K_, const DirichletBC& bc, const ContactSystem& cs_, int dim_)
      : K(K_), cs(cs_), dim(dim_), n(K_.rows()), nc(Index(cs_.nodes.size())) {
    if (K.cols() != n) throw std::invalid_argument("solve_contact: size mismatch");
    if (n % dim != 0) throw std::invalid_argument("solve_contact: K is not num_points * dim square");
    dirichlet.assign(std::size_t(n), 0);
    prescribed = Vector::Zero(n);
    for (const auto& [dof, v] : bc.values()) dirichlet[dof] = 1, prescribed[dof] = v;
    elim.resize(static_cast<std::size_t>(nc));
    c.resize(nc);
    for (Index k = 0; k < nc; ++k) {
      const ContactNode& cn = cs.nodes[k];
      elim[k] = cn.node * dim + cn.component;
      c[k] = K.coeff(elim[k], elim[k]);
    }
    comp = node_components(K, dim, ncomp);
    check_translations();
    col.assign(std::size_t(n), -1);
    for (Index i = 0; i < n; ++i)
      if (!dirichlet[i]) col[i] = nf++;
    build_pattern();
    find_neighbours();
  }

  // The shift needs K t = 0 for translations t (true of assembled elasticity, not of any SPD K).
  void check_translations() {
    double kmax = 0;
    for (int j = 0; j < K.outerSize(); ++j)
      for (SparseMatrix::InnerIterator it(K, j); it; ++it) kmax = std::max(kmax, std::abs(it.value()));
    for (int cc = 0; cc < dim && ncomp > 0; ++cc) {
      Vector t = Vector::Zero(n);
      for (Index i = cc; i < n; i += dim) t[i] = 1;
      if (!((K * t).cwiseAbs().maxCoeff() <= 1e-9 * kmax)) ncomp = 0;
    }
  }

  // The constraint row of node k solved for u_e: u_e = h_e + sum coef * u_j (j free or prescribed).
  template <class Fn>
  void for_each_coupling(Index k, Fn&& fn) const {
    const ContactNode& cn = cs.nodes[k];
    const double ne = cn.normal[cn.component];
    for (int cc = 0; cc < dim; ++cc)
      if (cc != cn.component && cn.normal[cc] != 0) fn(cn.node * dim + cc, -cn.normal[cc] / ne);
    for (std::size_t j = 0; j < cn.mortar_nodes.size(); ++j)
      for (int cc = 0; cc < dim; ++cc)
        if (cn.normal[cc] != 0) fn(cn.mortar_nodes[j] * dim + cc, cn.T[j] * cn.normal[cc] / ne);
  }

  // The pattern of Q^T K Q over all active sets: P^T |K| P with P = the union of all Q.
  void build_pattern() {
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

  // Neighbours among the contact nodes (through the pattern of K).
  void find_neighbours() {
    neighbours.resize(static_cast<std::size_t>(nc));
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
};

// Stage 1 of a step: u = Q z + h, identity on the free dofs that no active constraint solves for,
// Dirichlet values, and for active k (eq_contact_constr_discrete)
// u_e = (g_k + sum_i T_ki n_k . u(i) - sum_{c != e} n_c u_c(k)) / n_e.
struct Substitution {
  std::vector<char> eliminated;
  Vector h;
  SparseMatrix Q, Qt;

  Substitution(const ContactSetup& s, const std::vector<char>& active) : eliminated(std::size_t(s.n), 0), h(s.prescribed) {
    for (Index k = 0; k < s.nc; ++k)
      if (active[k]) eliminated[s.elim[k]] = 1;
    std::vector<Triplet> trip;
    trip.reserve(std::size_t(s.nf) + std::size_t(s.nc) * 16);
    for (Index i = 0; i < s.n; ++i)
      if (s.col[i] >= 0 && !eliminated[i]) trip.emplace_back(int(i), int(s.col[i]), 1.0);
    for (Index k = 0; k < s.nc; ++k) {
      if (!active[k]) continue;
      const ContactNode& cn = s.cs.nodes[k];
      const Index e = s.elim[k];
      h[e] += cn.gap / cn.normal[cn.component];
      s.for_each_coupling(k, [&](Index j, double coef) {
        if (s.dirichlet[j]) h[e] += coef * s.prescribed[j];
        else if (eliminated[j]) throw std::logic_error("solve_contact: constraint refers to an eliminated dof");
        else trip.emplace_back(int(e), int(s.col[j]), coef);
      });
    }
    Q = SparseMatrix(static_cast<int>(s.n), static_cast<int>(s.nf));
    Q.setFromTriplets(trip.begin(), trip.end());
    Qt = Q.transpose();
  }
};

// The factor and what it belongs to, kept across solves (ContactSolverCache): the Cholesky factor (or
// the other solver's), the active set whose reduced matrix it factors, the analysis.
struct KeptFactor {
  Cholesky chol;
  std::unique_ptr<LinearSolver> other;
  bool analysed = false, valid = false;  // valid: the factor of `active`'s reduced matrix exists
  std::vector<char> active;
  double last_factor_seconds = 0;
  int analyses = 0, factorizations = 0, reused = 0;
};

// What the Newton steps of one solve pass on: the factor (reused by later steps as CG's
// preconditioner), the previous z, and the timings that decide between reuse and refactorisation.
struct FactorCache {
  KeptFactor& kept;
  bool have_factor = false;  // a factor of this solve's steps (the first step never starts on CG)
  Vector z_prev;
  double cg_seconds = 0;
  Index changed = 0;  // nodes whose state changed in the last update
};

// Stage 2, the Newton step: the SPD system Q^T K Q z = Q^T (f - K h) in the fixed pattern
// (decoupled rows for the eliminated dofs), by conjugate gradients preconditioned with the last
// factor or by a new factorisation, with iterative refinement.
class ReducedStep {
 public:
  ReducedStep(const ContactSetup& s, const Substitution& sub, const std::vector<char>& active, const NewtonOptions& opt,
              FactorCache& fc, NewtonStep& step, int it)
      : s_(s), sub_(sub), active_(active), opt_(opt), fc_(fc), step_(step),
        singular_(std::string("semismooth Newton step ") + std::to_string(it) +
                  ": the stiffness matrix on the free dofs is singular or numerically so (zero pivot in "
                  "the factorisation): a body not held against rigid motion, or loads/displacements so "
                  "large against E * area that the system is badly scaled"),
        ht_(sub.h), tfull_(Vector::Zero(s.n)), zt_(Vector::Zero(s.nf)) {}

  // u of the step and the residual f - K (u - t); t0 = start of the step.
  void solve(double t0, Vector& u, Vector& residual) {
    assemble();
    const double t1 = now();
    step_.assembly_seconds = t1 - t0;
    Vector z = solve_reduced();
    // z holds w now
    const Vector v = sub_.Q * z + ht_;  // u - t
    u = v + tfull_;
    fc_.z_prev = z + zt_;
    if (step_.linear_iterations > 0)
      fc_.cg_seconds = mpi_max(now() - t1 - step_.factor_seconds) / double(step_.linear_iterations);
    check_backward_error(z);
    step_.solve_seconds = now() - t1 - step_.factor_seconds;
    residual = *s_.fp - s_.K * v;
  }

 private:
  void assemble() {
    A_ = sub_.Qt * (s_.K * sub_.Q);
    {
      std::vector<Triplet> d;
      for (Index k = 0; k < s_.nc; ++k)
        if (active_[k]) d.emplace_back(int(s_.col[s_.elim[k]]), int(s_.col[s_.elim[k]]), s_.c[k]);
      SparseMatrix Dg(static_cast<int>(s_.nf), static_cast<int>(s_.nf));
      Dg.setFromTriplets(d.begin(), d.end());
      A_ = A_ + Dg + s_.pattern;
    }
    A_.makeCompressed();
    if (A_.nonZeros() != s_.pattern.nonZeros()) throw std::logic_error("solve_contact: reduced matrix outside its pattern");
  }

  // A kept factor of this active set is the factor of the same matrix A_: it is used as it is.
  void factorize() {
    KeptFactor& k = fc_.kept;
    fc_.have_factor = true;
    if (k.valid && k.active == active_) {
      ++k.reused;
      step_.reused_factor = 1;
      if (opt_.linear_solver == "cholmod") step_.factor_nonzeros = k.chol.factor_nonzeros();
      return;
    }
    k.valid = false;  // until the new factor exists
    const double tf = now();
    if (opt_.linear_solver == "cholmod") {
      if (!k.analysed) k.chol.analyzePattern(A_), k.analysed = true, ++k.analyses;
      k.chol.factorize(A_);
      if (k.chol.info() != Eigen::Success) throw SolverError(singular_);
      step_.factor_nonzeros = k.chol.factor_nonzeros();
    } else {
      if (!k.other) k.other = make_solver(opt_.linear_solver);
      try {
        k.other->factorize(A_);
      } catch (const SolverError& e) {
        throw SolverError(singular_ + ": " + e.what());
      }
    }
    k.active = active_;
    k.valid = true;
    ++k.factorizations;
    ++step_.factorizations;
    k.last_factor_seconds = mpi_max(now() - tf);  // timing decisions agree over the ranks
    step_.factor_seconds += k.last_factor_seconds;
  }

  Vector precondition(const Vector& r) {
    if (opt_.linear_solver != "cholmod") return fc_.kept.other->solve(r);
    Vector x = fc_.kept.chol.solve(r);
    if (fc_.kept.chol.info() != Eigen::Success || !x.allFinite()) throw SolverError(singular_);
    return x;
  }

  // The unknowns are solved for as w = z - z_t, u = Q w + h_t + t: t is the mean translation of each
  // body (K t = 0), z_t its free part and h_t = Q z_t + h - t, so that a stiff body moving almost
  // rigidly is represented by a small w without the rounding of |u| (stiffness ratios 1e6).
  Vector residual_w(const Vector& ww) const { return sub_.Qt * (*s_.fp - s_.K * (sub_.Q * ww + ht_)); }

  // Solves A w = Q^T (f - K (Q w + h_t)) by iterative refinement, each correction by conjugate gradients
  // preconditioned with the current factorisation (one iteration when it is A's own). false if a
  // correction needs more than `max_cg` iterations or `budget` seconds.
  bool refine(Vector& ww, int max_cg, double budget, int max_outer) {
    const double start = now();
    double last = -1;
    for (int outer = 0; outer < max_outer; ++outer) {
      const Vector r0 = residual_w(ww);
      const double rn = r0.norm();
      if (rn == 0 || (outer >= 1 + opt_.refinement_steps && last >= 0 && rn > 0.25 * last)) break;
      last = rn;
      Vector dw;
      if (!pcg(r0, rn, max_cg, budget, start, dw)) return false;
      ww += dw;
    }
    return true;
  }

  // PCG on A dw = r0 to |r| <= 1e-10 |r0|; false when out of iterations or time.
  bool pcg(const Vector& r0, double rn, int max_cg, double budget, double start, Vector& dw) {
    dw = Vector::Zero(s_.nf);
    Vector r = r0, y = precondition(r), p = y;
    double ry = r.dot(y);
    for (int k = 0; k < max_cg && mpi_max(now() - start) <= budget; ++k) {
      const Vector Ap = A_ * p;
      const double pAp = p.dot(Ap);
      if (!(pAp > 0)) throw SolverError(singular_);
      const double alpha = ry / pAp;
      dw += alpha * p;
      r -= alpha * Ap;
      ++step_.linear_iterations;
      if (r.norm() <= 1e-10 * rn) return true;
      y = precondition(r);
      const double ry1 = r.dot(y);
      p = y + (ry1 / ry) * p;
      ry = ry1;
    }
    return false;
  }

  void shift(Vector& zz) {  // z -> w about the translations of u = Q z + h
    if (s_.ncomp == 0) return;
    tfull_ = remove_translations(Vector(sub_.Q * zz + sub_.h), s_.comp, s_.ncomp, s_.dim);
    tfull_ = Vector(sub_.Q * zz + sub_.h) - tfull_;
    zt_.setZero();
    for (Index i = 0; i < s_.n; ++i)
      if (s_.col[i] >= 0 && !sub_.eliminated[i]) zt_[s_.col[i]] = tfull_[i];
    ht_ = sub_.Q * zt_ + sub_.h - tfull_;
    zz -= zt_;
  }

  // CG with the previous factor while cheaper than refactorising, else a new factorisation.
  Vector solve_reduced() {
    const int full = 2 + opt_.refinement_steps + 4;
    // warm start: the previous step's z (the dofs the new active set solves for are decoupled: 0)
    const bool warm = fc_.z_prev.size() == s_.nf;
    Vector z = warm ? fc_.z_prev : Vector::Zero(s_.nf);
    for (Index k = 0; k < s_.nc; ++k)
      if (active_[k]) z[s_.col[s_.elim[k]]] = 0;
    bool ok = false;
    // the correction has about 8 times the number of changed nodes CG iterations (rank of the change)
    if (fc_.have_factor && opt_.reuse_factorization &&
        8.0 * double(fc_.changed) * fc_.cg_seconds < 0.5 * fc_.kept.last_factor_seconds) {
      Vector trial = z;
      shift(trial);
      // worth it while cheaper than refactorising: at most half the last factorisation's time
      ok = refine(trial, opt_.max_cg_iterations, 0.5 * fc_.kept.last_factor_seconds, full);
      if (ok) z = trial;
    }
    if (!ok) {
      factorize();
      ht_ = sub_.h, tfull_.setZero(), zt_.setZero();
      if (!warm && !refine(z, 50, 1e300, 1)) throw SolverError(singular_ + ": the solve does not converge");
      shift(z);
      if (!refine(z, 50, 1e300, full)) throw SolverError(singular_ + ": iterative refinement does not converge");
    }
    return z;
  }

  // A solve that did not reduce the residual to rounding level: singular or nearly so.
  void check_backward_error(const Vector& z) const {
    const Vector res = residual_w(z);
    const double bnorm = (sub_.Qt * (*s_.fp - s_.K * ht_)).cwiseAbs().maxCoeff() + (A_.cwiseAbs() * z.cwiseAbs()).maxCoeff();
    if (!(res.cwiseAbs().maxCoeff() <= 1e-8 * std::max(bnorm, 1e-300)))
      throw SolverError(singular_ + ": backward error " + std::to_string(res.cwiseAbs().maxCoeff() / bnorm));
  }

  const ContactSetup& s_;
  const Substitution& sub_;
  const std::vector<char>& active_;
  const NewtonOptions& opt_;
  FactorCache& fc_;
  NewtonStep& step_;
  const std::string singular_;
  SparseMatrix A_;
  Vector ht_, tfull_, zt_;
};

// Stage 3, the active-set update: multipliers and jumps; the new active set from the
// complementarity function (with the hysteresis of opt.tolerance).
std::vector<char> update_active_set(const ContactSetup& s, const NewtonOptions& opt, const std::vector<char>& active,
                                    NewtonStep& step, ContactSolution& sol) {
  sol.mu = Eigen::VectorXd::Zero(s.nc);
  sol.jump = Eigen::VectorXd::Zero(s.nc);
  const double umax = sol.u.size() ? sol.u.cwiseAbs().maxCoeff() : 0.0;
  std::vector<char> next = active;
  for (Index k = 0; k < s.nc; ++k) {
    const ContactNode& cn = s.cs.nodes[k];
    const double jump = jump_of(cn, sol.u, s.dim);
    sol.jump[k] = jump;
    if (active[k]) sol.mu[k] = sol.residual[s.elim[k]] / cn.normal[cn.component];
    const double chi = sol.mu[k] + s.c[k] * (jump - cn.gap);
    const double tol = opt.tolerance * s.c[k] * umax;
    if (chi > tol) next[k] = 1;
    else if (chi < -tol) next[k] = 0;
    step.active += active[k];
    step.entered += next[k] && !active[k];
    step.left += !next[k] && active[k];
  }
  step.unknowns = s.nf - Index(std::count(active.begin(), active.end(), 1));
  return next;
}

// Stage 4, the convergence record: the sets seen (a repeat is a cycle) and the release
// extrapolation (a step that only releases nodes also releases as many further ones, those with
// the smallest pressure mu_k / D_kk among the nodes that stay active).
class ActiveSetPath {
 public:
  ActiveSetPath(const std::vector<char>& initial, bool extrapolate) : seen_{initial}, extrapolate_(extrapolate) {}

  // Throws SolverError if `next` returns to an earlier set of the plain method.
  void check_cycle(int it, const std::vector<char>& next, const NewtonStep& step) {
    if (seen_.count(next) && extrapolated_any_) {
      // the path went through extrapolated sets: not a cycle of the plain method; restart its record
      seen_.clear();
      extrapolate_ = extrapolated_any_ = false;
    }
    if (seen_.count(next))
      throw SolverError("semismooth Newton: the active set cycles (step " + std::to_string(it) +
                        " returns to an earlier set of " + std::to_string(std::count(next.begin(), next.end(), 1)) +
                        " active nodes; " + std::to_string(step.entered) + " entered, " + std::to_string(step.left) +
                        " left)");
  }

  void extrapolate(const ContactSetup& s, const std::vector<char>& active, std::vector<char>& next, NewtonStep& step,
                   const ContactSolution& sol) {
    if (extrapolated_last_ && step.entered > 0) extrapolate_ = false;  // it overshot: plain steps from here
    extrapolated_last_ = false;
    const bool releasing = extrapolate_ && step.entered == 0 && step.left > 0;
    // only while the released band is at least two nodes wide: a narrower band is within the mesh
    // resolution of the contact rim and its extrapolation would overshoot
    std::size_t want = 0;
    if (releasing && step.left >= 2 * rim(s, active, next)) want = std::size_t(step.left);
    if (want == 0) return;
    std::vector<std::pair<double, Index>> keep;
    for (Index k = 0; k < s.nc; ++k)
      if (next[k]) keep.emplace_back(sol.mu[k] / std::max(s.cs.nodes[k].weight, 1e-300), k);
    const std::size_t extra = std::min<std::size_t>(want, keep.size() > 0 ? keep.size() - 1 : 0);
    std::partial_sort(keep.begin(), keep.begin() + std::ptrdiff_t(extra), keep.end());
    std::vector<char> trial = next;
    for (std::size_t a = 0; a < extra; ++a) trial[keep[a].second] = 0;
    if (extra > 0 && !seen_.count(trial)) {
      next = std::move(trial);
      step.extrapolated = Index(extra);
      extrapolated_last_ = extrapolated_any_ = true;
    }
  }

  void insert(const std::vector<char>& next) { seen_.insert(next); }

 private:
  // Nodes that stay active next to a released one (the rim of the released band).
  static Index rim(const ContactSetup& s, const std::vector<char>& active, const std::vector<char>& next) {
    Index r = 0;
    for (Index k = 0; k < s.nc; ++k) {
      if (!next[k]) continue;
      bool near = false;
      for (Index m : s.neighbours[k]) near = near || (active[m] && !next[m]);
      r += near;
    }
    return r;
  }

  std::set<std::vector<char>> seen_;
  bool extrapolate_, extrapolated_last_ = false, extrapolated_any_ = false;
};

// Output of a step: its time and the history.
void record_step(int it, double t0, NewtonStep& step, ContactSolution& sol, const StepLog& log) {
  step.seconds = now() - t0;
  sol.history.push_back(step);
  sol.iterations = it;
  if (log) log(it, step);
}

}  // namespace

struct ContactSolverCache::Impl {
  const SparseMatrix* K = nullptr;  // the matrix the setup was built for
  std::string linear_solver;
  std::unique_ptr<ContactSetup> setup;
  std::unique_ptr<KeptFactor> factor;
  int setups = 0;
};

ContactSolverCache::Impl& cache_impl(ContactSolverCache& c) {
  if (!c.impl_) c.impl_ = std::make_unique<ContactSolverCache::Impl>();
  return *c.impl_;
}

ContactSolverCache::ContactSolverCache() = default;
ContactSolverCache::~ContactSolverCache() = default;
ContactSolverCache::ContactSolverCache(ContactSolverCache&&) noexcept = default;
ContactSolverCache& ContactSolverCache::operator=(ContactSolverCache&&) noexcept = default;
void ContactSolverCache::clear() { impl_.reset(); }
int ContactSolverCache::setups() const { return impl_ ? impl_->setups : 0; }
int ContactSolverCache::analyses() const { return impl_ && impl_->factor ? impl_->factor->analyses : 0; }
int ContactSolverCache::factorizations() const { return impl_ && impl_->factor ? impl_->factor->factorizations : 0; }
int ContactSolverCache::reused_factors() const { return impl_ && impl_->factor ? impl_->factor->reused : 0; }

ContactSolution solve_contact(const SparseMatrix& K, const Vector& f, const DirichletBC& bc, const ContactSystem& cs,
                              int dim, const NewtonOptions& opt, std::vector<char> active, const ActiveSetCheck& check,
                              const StepLog& log, ContactSolverCache* cache) {
  if (f.size() != K.rows()) throw std::invalid_argument("solve_contact: size mismatch");
  const Index nc = Index(cs.nodes.size());
  if (active.empty()) {
    active.assign(std::size_t(nc), 0);
    for (Index k = 0; k < nc; ++k) active[k] = cs.nodes[k].gap <= 0;
  }
  if (Index(active.size()) != nc) throw std::invalid_argument("solve_contact: initial active set size");
  ContactSolverCache local;
  ContactSolverCache::Impl& kept = cache_impl(cache ? *cache : local);
  if (!kept.setup || kept.K != &K || kept.linear_solver != opt.linear_solver ||
      kept.setup->n != K.rows() || kept.setup->nc != nc) {
    kept.setup.reset();
    kept.factor = std::make_unique<KeptFactor>();
    kept.setup = std::make_unique<ContactSetup>(K, bc, cs, dim);
    kept.K = &K;
    kept.linear_solver = opt.linear_solver;
    ++kept.setups;
  }
  ContactSetup& setup = *kept.setup;
  setup.fp = &f;
  FactorCache fc{*kept.factor, false, Vector(), 0.0, 0};
  ActiveSetPath path(active, opt.extrapolate);
  ContactSolution sol;
  for (int it = 1; it <= opt.max_iterations; ++it) {
    const double t0 = now();
    if (check) check(active);
    NewtonStep step;
    const Substitution sub(setup, active);
    Vector u = sub.h;
    if (setup.nf > 0) ReducedStep(setup, sub, active, opt, fc, step, it).solve(t0, u, sol.residual);
    else sol.residual = f - K * remove_translations(u, setup.comp, setup.ncomp, dim);
    sol.u = u;
    std::vector<char> next = update_active_set(setup, opt, active, step, sol);
    if (next == active) {
      record_step(it, t0, step, sol, log);
      sol.active = active;
      return sol;
    }
    path.check_cycle(it, next, step);
    path.extrapolate(setup, active, next, step, sol);
    record_step(it, t0, step, sol, log);
    path.insert(next);
    fc.changed = 0;
    for (Index k = 0; k < setup.nc; ++k) fc.changed += next[k] != active[k];
    active = std::move(next);
  }
  throw SolverError("semismooth Newton: no convergence in " + std::to_string(opt.max_iterations) +
                    " steps (the active set still changes; raise --max-iterations?)");
}

}  // namespace fracfsi::solid
