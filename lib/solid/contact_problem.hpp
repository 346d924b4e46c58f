// The multibody contact problem in the rhythm of a deal.II tutorial program:
//   setup()    bodies, materials, Dirichlet conditions, loads, contact constraints of all pairs
//   assemble() stiffness K (solid/elasticity.hpp) and external forces f (solid/loads.hpp)
//   solve()    semismooth Newton (solid/semismooth_newton.hpp), rigid motions checked each step
//   output()   fields and results in the HDF5 contract (docs/contact.md)
// Paper: eq_solid_weak, eq_solid_contact_weak, eq_contact_constr_discrete.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "fe/dirichlet.hpp"
#include "io/h5file.hpp"
#include "la/types.hpp"
#include "mesh/mesh.hpp"
#include "solid/bodies.hpp"
#include "solid/contact_constraints.hpp"
#include "solid/loads.hpp"
#include "solid/material.hpp"
#include "solid/semismooth_newton.hpp"
#include "transfer/mortar.hpp"

namespace fracfsi::solid {

struct PairResult {
  std::string name;                              // MORTAR:NONMORTAR
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  // on the non-mortar body, -sum_k mu_k n_k (N; N/m in 2D)
  double area = 0;                               // sum of D_kk over active nodes (m^2; m in 2D)
  Index nodes = 0, active = 0;                   // contact nodes, active ones
  double max_pressure = 0;                       // Pa
  double max_penetration = 0;                    // max_k (n_k . [u]_k - g_k), <= 0 up to rounding
};

struct Reaction {
  std::string boundary;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  // force of the support on the body (N; N/m in 2D)
};

class ContactProblem {
 public:
  explicit ContactProblem(const Mesh& mesh);

  // mortar[p] is the operator of pairs[p] (assemble_mortar, or matching_mortar for conforming interfaces).
  void setup(const MaterialMap& materials, const LoadCase& loads, const std::vector<ContactPair>& pairs,
             const std::vector<MortarOperator>& mortar);
  void assemble();
  // Warm start (load steps): u is num_points x dim, e.g. displacement() of the previous load step.
  // The next solve() starts the semismooth Newton from it: the initial active set is the set of contact
  // nodes whose deformed gap g_k - n_k . [u]_k is <= 0 (to 1e-9 of max(|g|, |u|); without it: g_k <= 0).
  // Each Newton step is an exact linear solve, so u enters only through that set: the solution does not
  // depend on it, the iteration count does (a converged previous step with a small load change typically
  // needs 2 steps). May be called before or after setup()/assemble(); an empty matrix clears it.
  // std::invalid_argument if the shape is not num_points x dim.
  void set_initial_displacement(const Eigen::MatrixXd& u);
  // Replaces the load case's nodal force (num_points x dim; fsi-step's fluid force of the next coupling
  // iteration) and f, keeping K, the constraints and the solver cache (semismooth_newton.hpp): the next
  // solve() equals that of a new problem with this load. After assemble().
  void set_nodal_force(const Eigen::MatrixXd& force);
  void solve(const NewtonOptions& opt, const StepLog& log = {});
  // /fields/{displacement, contact_pressure, active, gap, von_mises} and /results/... (docs/contact.md).
  void output(h5::File& f) const;

  const Bodies& bodies() const { return bodies_; }
  const ContactSystem& contact() const { return contact_; }
  const ContactSolution& solution() const { return solution_; }
  const std::vector<PairResult>& pair_results() const { return pairs_; }
  const std::vector<Reaction>& reactions() const { return reactions_; }
  const ContactSolverCache& solver_cache() const { return cache_; }
  // Point fields (num_points rows).
  Eigen::MatrixXd displacement() const;            // x dim
  Eigen::VectorXd contact_pressure() const;        // mu_k / D_kk, 0 off contact
  Eigen::VectorXd active_indicator() const;        // 1 at active nodes
  Eigen::VectorXd deformed_gap() const;            // g_k - n_k . [u]_k at contact nodes, 0 elsewhere
  Eigen::VectorXd constrained_indicator() const;   // 1 at non-mortar nodes with a contact row (gap defined)
  Eigen::VectorXd von_mises_stress() const;        // per cell

 private:
  void check_supports(const std::vector<char>& active) const;
  void postprocess();

  const Mesh& mesh_;
  int dim_;
  Bodies bodies_;
  std::optional<MaterialMap> materials_;
  LoadCase loads_;
  DirichletBC bc_;
  ContactSystem contact_;
  SparseMatrix K_;
  Vector f_;
  ContactSolution solution_;
  Vector initial_u_;                             // set_initial_displacement (dof-ordered); empty: none
  ContactSolverCache cache_;                     // across solves; cleared by setup() and assemble()
  std::vector<PairResult> pairs_;
  std::vector<Reaction> reactions_;
};

}  // namespace fracfsi::solid
