#include "solid/semismooth_newton.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>

#include "base/error.hpp"
#include "la/linear_solver.hpp"

namespace fracfsi::solid {

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

ContactSolution solve_contact(const SparseMatrix& K, const Vector& f, const DirichletBC& bc, const ContactSystem& cs,
                              int dim, const NewtonOptions& opt, std::vector<char> active, const ActiveSetCheck& check,
                              const StepLog& log) {
  const Index n = K.rows(), nc = Index(cs.nodes.size());
  if (K.cols() != n || f.size() != n) throw std::invalid_argument("solve_contact: size mismatch");
  std::vector<char> dirichlet(std::size_t(n), 0);
  Vector prescribed = Vector::Zero(n);
  for (const auto& [dof, v] : bc.values()) dirichlet[dof] = 1, prescribed[dof] = v;
  std::vector<Index> elim(static_cast<std::size_t>(nc));
  Eigen::VectorXd c(nc);  // complementarity constants c_k = K_ee (N/m)
  for (Index k = 0; k < nc; ++k) {
    const ContactNode& cn = cs.nodes[k];
    elim[k] = cn.node * dim + cn.component;
    c[k] = K.coeff(elim[k], elim[k]);
  }
  if (active.empty()) {
    active.assign(std::size_t(nc), 0);
    for (Index k = 0; k < nc; ++k) active[k] = cs.nodes[k].gap <= 0;
  }
  std::set<std::vector<char>> seen{active};
  ContactSolution sol;
  for (int it = 1; it <= opt.max_iterations; ++it) {
    const double t0 = now();
    if (check) check(active);
    // 1. Unknowns z: dofs neither prescribed nor solved for by an active constraint.
    std::vector<Index> col(std::size_t(n), -1);
    std::vector<char> eliminated(std::size_t(n), 0);
    for (Index k = 0; k < nc; ++k)
      if (active[k]) eliminated[elim[k]] = 1;
    Index nz = 0;
    for (Index i = 0; i < n; ++i)
      if (!dirichlet[i] && !eliminated[i]) col[i] = nz++;
    // 2. u = Q z + h: identity on z, Dirichlet values, and for active k (eq_contact_constr_discrete)
    //    u_e = (g_k + sum_i T_ki n_k . u(i) - sum_{c != e} n_c u_c(k)) / n_e.
    Vector h = prescribed;
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(std::size_t(n));
    for (Index i = 0; i < n; ++i)
      if (col[i] >= 0) trip.emplace_back(int(i), int(col[i]), 1.0);
    auto add = [&](Index e, Index j, double coef) {
      if (dirichlet[j]) h[e] += coef * prescribed[j];
      else if (col[j] >= 0) trip.emplace_back(int(e), int(col[j]), coef);
      else throw std::logic_error("solve_contact: constraint refers to an eliminated dof");
    };
    for (Index k = 0; k < nc; ++k) {
      if (!active[k]) continue;
      const ContactNode& cn = cs.nodes[k];
      const Index e = elim[k];
      const double ne = cn.normal[cn.component];
      h[e] += cn.gap / ne;
      for (int comp = 0; comp < dim; ++comp)
        if (comp != cn.component && cn.normal[comp] != 0) add(e, cn.node * dim + comp, -cn.normal[comp] / ne);
      for (std::size_t j = 0; j < cn.mortar_nodes.size(); ++j)
        for (int comp = 0; comp < dim; ++comp)
          if (cn.normal[comp] != 0) add(e, cn.mortar_nodes[j] * dim + comp, cn.T[j] * cn.normal[comp] / ne);
    }
    SparseMatrix Q(static_cast<int>(n), static_cast<int>(nz));
    Q.setFromTriplets(trip.begin(), trip.end());
    // 3. The SPD step Q^T K Q z = Q^T (f - K h), by CHOLMOD.
    Vector z = Vector::Zero(nz);
    if (nz > 0) {
      const SparseMatrix KQ = K * Q;
      const SparseMatrix A = SparseMatrix(Q.transpose()) * KQ;
      const Vector b = Q.transpose() * (f - K * h);
      auto solver = make_solver(opt.linear_solver);
      try {
        solver->factorize(A);
      } catch (const SolverError& e) {
        throw SolverError(std::string("semismooth Newton step ") + std::to_string(it) +
                          ": the stiffness matrix on the free dofs is singular (zero pivot in the factorisation; "
                          "a body not held against rigid motion?): " + e.what());
      }
      z = solver->solve(b);
      z += solver->solve(b - A * z);  // one step of iterative refinement: stiffness ratios up to 1e6 and beyond
    }
    sol.u = Q * z + h;
    sol.residual = f - K * sol.u;
    // 4. Multipliers and jumps; the new active set from the complementarity function.
    sol.mu = Eigen::VectorXd::Zero(nc);
    sol.jump = Eigen::VectorXd::Zero(nc);
    const double umax = sol.u.size() ? sol.u.cwiseAbs().maxCoeff() : 0.0;
    std::vector<char> next = active;
    NewtonStep step;
    for (Index k = 0; k < nc; ++k) {
      const ContactNode& cn = cs.nodes[k];
      double jump = 0;
      for (int comp = 0; comp < dim; ++comp) {
        double um = 0;
        for (std::size_t j = 0; j < cn.mortar_nodes.size(); ++j) um += cn.T[j] * sol.u[cn.mortar_nodes[j] * dim + comp];
        jump += cn.normal[comp] * (sol.u[cn.node * dim + comp] - um);
      }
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
    step.unknowns = nz;
    step.seconds = now() - t0;
    sol.history.push_back(step);
    sol.iterations = it;
    if (log) log(it, step);
    if (next == active) {
      sol.active = active;
      return sol;
    }
    if (!seen.insert(next).second)
      throw SolverError("semismooth Newton: the active set cycles (step " + std::to_string(it) +
                        " returns to an earlier set of " + std::to_string(std::count(next.begin(), next.end(), 1)) +
                        " active nodes; " + std::to_string(step.entered) + " entered, " + std::to_string(step.left) +
                        " left)");
    active = std::move(next);
  }
  throw SolverError("semismooth Newton: no convergence in " + std::to_string(opt.max_iterations) +
                    " steps (the active set still changes; raise --max-iterations?)");
}

}  // namespace fracfsi::solid
