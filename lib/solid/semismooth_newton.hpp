// Frictionless contact by the primal-dual active set method = semismooth Newton (Hüeber &
// Wohlmuth 2005) on the complementarity function of each contact node k (eq_neg_sigma_n,
// eq_nonpen, eq_compl, eq_nofriction):
//   C_k(u, mu) = mu_k - max(0, mu_k + c_k (n_k . [u]_k - g_k)) = 0,   [u]_k = u(k) - sum_i T_ki u(i).
// Each step: active nodes get the equality n_k . [u]_k = g_k, inactive ones mu_k = 0. The active
// equalities and the Dirichlet conditions are eliminated by the substitution u = Q z + h (change of
// basis, paper Sec. "Algorithm and Discretization"), so the step solves the SPD system
//   Q^T K Q z = Q^T (f - K h)   by CHOLMOD,
// and mu_k = (f - K u)_(k, component) / n_k,component >= 0 is the normal contact force of node k
// (N; N/m in 2D), mu_k / D_kk the contact pressure lambda_C. The method stops when the active set
// repeats the previous one (the step is then the exact solution); a set seen earlier is a cycle.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "fe/dirichlet.hpp"
#include "la/types.hpp"
#include "solid/contact_constraints.hpp"

namespace fracfsi::solid {

struct NewtonOptions {
  int max_iterations = 50;
  std::string linear_solver = "cholmod";
  // relative hysteresis of the active-set test |C_k| <= tol * c_k * max|u|: such nodes keep their state
  double tolerance = 1e-12;
  // release extrapolation of the shrinking phase (see above); false: the plain primal-dual active set method
  bool extrapolate = true;
  // steps of iterative refinement (translation-shifted residual) after each solve
  int refinement_steps = 2;
  // Steps after the first solve try conjugate gradients preconditioned by the last Cholesky factor (the
  // active set changes the reduced matrix only near the contact surface, and the previous step's solution
  // is the start); a step whose CG correction needs more than max_cg_iterations, or longer than half the
  // last factorisation took, refactorises. The accuracy is the same either way (same refinement stopping
  // test). false: factorise every step.
  bool reuse_factorization = true;
  int max_cg_iterations = 200;
};

struct NewtonStep {
  Index active = 0;           // active-set size used by the step
  Index entered = 0, left = 0;  // nodes that became active / inactive after it
  Index unknowns = 0;         // size of the reduced SPD system
  double seconds = 0;         // wall time of the step (assembly of Q^T K Q, factorisation, solve)
  double assembly_seconds = 0;  // building Q and Q^T K Q
  double factor_seconds = 0;    // factorisation (with the symbolic analysis in the first step)
  double solve_seconds = 0;     // triangular solves and iterative refinement
  double factor_nonzeros = 0;   // entries of the Cholesky factor (cholmod; 0 for other solvers)
  Index extrapolated = 0;       // nodes released by the extrapolation after this step
  int factorizations = 0;       // 1 if the step factorised, 0 if it reused the previous factor
  int reused_factor = 0;        // 1 if it solved with a kept factor of its own active set (ContactSolverCache)
  int linear_iterations = 0;    // preconditioned CG iterations of the step (1 per refinement with its own factor)
};

struct ContactSolution {
  Vector u;                   // displacements (dof = node * dim + component)
  Vector residual;            // f - K u: reactions at Dirichlet dofs, contact forces at contact nodes
  Eigen::VectorXd mu;         // normal contact force per contact node (>= 0)
  Eigen::VectorXd jump;       // n_k . [u]_k per contact node
  std::vector<char> active;   // per contact node
  int iterations = 0;         // linear solves
  std::vector<NewtonStep> history;
};

// What solve_contact keeps between calls on the same K, Dirichlet conditions and contact system in
// which only f and the start change (fsi-step's coupling iterations, docs/scale.md): the setup (the
// free-dof numbering, the pattern of Q^T K Q over all active sets, the bodies), CHOLMOD's symbolic
// analysis of that pattern, and the last factor with the active set it is the factor of. A step whose
// active set is that one solves with it instead of factorising the same matrix again, so the results
// equal those of a fresh cache; any other set refactorises on the kept analysis. The caller clears it
// when K, the conditions or the contact system change (ContactProblem::setup/assemble do).
class ContactSolverCache {
 public:
  ContactSolverCache();
  ~ContactSolverCache();
  ContactSolverCache(ContactSolverCache&&) noexcept;
  ContactSolverCache& operator=(ContactSolverCache&&) noexcept;
  void clear();
  int setups() const;          // setups built (1 while it is kept)
  int analyses() const;        // symbolic analyses (cholmod)
  int factorizations() const;  // numeric factorisations
  int reused_factors() const;  // steps that solved with the kept factor of their own active set
  struct Impl;

 private:
  friend Impl& cache_impl(ContactSolverCache&);
  std::unique_ptr<Impl> impl_;
};

// Called with the active set before each factorisation; throws to stop (rigid-motion check).
using ActiveSetCheck = std::function<void(const std::vector<char>& active)>;
using StepLog = std::function<void(int iteration, const NewtonStep& step)>;

// `initial` (per contact node; empty: active where g_k <= 0). SolverError on cycling, on no
// convergence within max_iterations, and on a failed factorisation.
ContactSolution solve_contact(const SparseMatrix& K, const Vector& f, const DirichletBC& bc, const ContactSystem& cs,
                              int dim, const NewtonOptions& opt, std::vector<char> initial = {},
                              const ActiveSetCheck& check = {}, const StepLog& log = {},
                              ContactSolverCache* cache = nullptr);

// The initial active set from a displacement u0 (dof = node * dim + component; e.g. the previous load
// step's solution): node k is active where its deformed gap g_k - n_k . [u0]_k <= tol, tol = 1e-9 times
// the largest of |g|, |u0| (so the nodes that were active in u0, where that gap is 0 up to rounding, stay
// active).
std::vector<char> active_set_from_displacement(const ContactSystem& cs, int dim, const Vector& u0);

}  // namespace fracfsi::solid
