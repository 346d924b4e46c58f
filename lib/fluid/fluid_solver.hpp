// The fluid solver (issue 4, docs/fluid.md): stabilised equal-order incompressible Navier-Stokes
// on P1/Q1 meshes with hanging nodes, steady or BDF2, Newton with line search (Picard start),
// optionally coupled to an immersed solid by the fictitious-domain constraint of eq_coupling_weak
// (rows F and C of eq_discrete_system; fsi_coupling.hpp).
//
// Rhythm of a deal.II tutorial program:
//   FluidSolver s(mesh, parameters, conditions, coupling_parameters);
//   s.set_coupling(...);            // optional
//   s.setup();                      // dofs, sparsity pattern, Neumann data, constraints
//   s.solve_steady();  or  s.set_initial(...); for (...) s.advance();
//   s.velocity(), s.pressure(), s.fsi_multiplier(), ...   // output
// Unknowns: (v_1..v_d, p) interleaved per mesh node (dof = node * (d+1) + comp); under the cut
// coupling per node with unknowns only (dof = index * (d+1) + comp, cut_dofs.hpp: nodes inside the
// rock or cut off carry none). The public results are in mesh-node numbering either way.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fe/hanging_constraints.hpp"
#include "fluid/fluid_problem.hpp"
#include "fluid/fsi_coupling.hpp"
#include "fluid/ns_element.hpp"
#include "fe/sparsity.hpp"
#include "fluid/cut_dofs.hpp"
#include "la/linear_solver.hpp"
#include "transfer/cut_cells.hpp"
#include "mesh/partition.hpp"
#include "mesh/mesh.hpp"

namespace fracfsi {

struct NonlinearReport {
  bool converged = false;
  int iterations = 0;                   // Newton/Picard iterations (all Uzawa rounds)
  int picard_iterations = 0;
  int uzawa_updates = 0;                // augmented coupling: multiplier updates
  std::vector<double> residuals;        // |R| (condensed) before each iteration and at the end
  std::vector<double> linear_residuals; // relative residual of each linear solve
  std::vector<int> linear_iterations;   // iterations of each linear solve (0: direct)
  std::vector<double> step_lengths;     // line-search factor of each step
  double constraint_violation = 0;      // coupling: max |v - g| / velocity scale
  std::string linear_method;
  double seconds_assembly = 0, seconds_linear = 0;
};

// The cut coupling (CouplingKind::Cut, docs/fluid.md "Cut cells"): the fluid part of each cell and
// the wall (transfer/cut_cells.hpp), and the solid's velocity for the wall condition.
struct CutInput {
  CutCells cells;
  const Mesh* solid = nullptr;     // with solid_velocity: g at a wall point from WallPoint::bary
  Eigen::MatrixXd solid_velocity;  // n_solid x dim (empty: the solid is at rest)
};

class FluidSolver {
 public:
  // `coupling`: how an immersed solid given by set_coupling is coupled (eq_coupling_weak, eq_indicator).
  FluidSolver(const Mesh& mesh, FluidParameters prm, FluidBoundaryConditions bc, CouplingParameters coupling = {});

  // Immersed solid (fictitious domain); before setup().
  void set_coupling(FsiCouplingInput in);
  // Cut cells instead (coupling parameters' kind must be Cut); before setup().
  void set_cut(CutInput in);
  void setup();
  // Before setup(): take over what `previous` built that this setup() would build again (fsi-step's
  // coupling iterations, docs/scale.md). `previous` was set up on a mesh of the same topology (same
  // nodes and cells), with the same parameters; `same_geometry`: also the same node coordinates. Taken:
  // the Jacobian's sparsity pattern (not under the cut, whose pattern is the cut's), the METIS partition,
  // and the linear solver, which keeps its symbolic analysis (UMFPACK) or PETSc layout while the
  // pattern does not change. setup() drops the solver if its kind would be chosen differently now;
  // fieldsplit's is taken only on the same geometry without cut (its Schur mass is kept). The
  // results are those of a solver without it.
  void reuse_structures(FluidSolver& previous, bool same_geometry);
  bool reused_pattern() const { return reused_pattern_; }
  bool reused_partition() const { return have_partition_; }
  bool reused_linear_solver() const { return reused_solver_; }
  // The linear solver's record (SolveInfo::symbolic_analyses counts over the solvers it was reused by).
  SolveInfo linear_info() const { return linear_solver_ ? linear_solver_->info() : SolveInfo{}; }

  // Steady (or Stokes) solve from the current state.
  NonlinearReport solve_steady();
  // Initial state of a transient run: velocity (n x d), optionally the previous step (BDF2
  // history: the first step is then BDF2, else BDF1) and a pressure guess.
  void set_initial(const Eigen::MatrixXd& velocity, const Eigen::MatrixXd* velocity_old = nullptr,
                   const Eigen::VectorXd* pressure = nullptr, double time = 0);
  // One step of prm.time_step.
  NonlinearReport advance();

  // --- results ---
  const Mesh& mesh() const { return mesh_; }
  int dim() const { return dim_; }
  int components() const { return dim_ + 1; }
  // (v, p) interleaved per mesh node (node * (d+1) + comp), 0 at nodes without unknowns.
  Vector solution() const;
  // Size of the linear system: (d+1) x the nodes with unknowns (every mesh node unless cut).
  Index num_unknowns() const { return ndofs_; }
  Eigen::MatrixXd velocity() const { return nodal_velocity(x_); }
  Eigen::MatrixXd velocity_old() const;  // previous step (transient) or velocity (steady)
  Eigen::VectorXd pressure() const;
  double time() const { return time_; }
  int steps_done() const { return step_; }
  bool has_coupling() const { return bool(coupling_); }
  bool has_cut() const { return bool(cut_); }
  const CutCells* cut_cells() const { return cut_ ? &cut_->cells : nullptr; }
  const Mesh* cut_solid() const { return cut_ ? cut_->solid : nullptr; }  // the solid that made the cut
  const CutDofs& cut_dofs() const { return cut_dofs_; }
  // int_F v over the fluid domain (the fluid parts of cut cells only; cut_quadrature.hpp).
  Eigen::Vector3d fluid_velocity_integral() const;
  // int v . n over the named boundary; cut: over the fluid part of its facets (cut_boundary.hpp).
  double boundary_flow_rate(const std::string& name) const;
  const FsiCoupling* coupling() const { return coupling_.get(); }
  // lambda_fsi on the fluid nodes (n x d, N/m^d), force of the fluid on the solid nodes (B^T lambda,
  // n_solid x d, N) and per solid region (N). Cut: the Nitsche wall flux per region (nitsche.hpp;
  // the residual-based force), no nodal force.
  Eigen::MatrixXd fsi_multiplier() const;
  Eigen::MatrixXd solid_nodal_force() const;
  std::map<std::string, Eigen::Vector3d> solid_region_forces() const;
  // The Jacobian at the current state with the constraints eliminated (P^T J P + s I_c, the matrix
  // the linear solver sees, num_unknowns() square; diagnostics such as condition estimates).
  SparseMatrix condensed_jacobian() const;
  // Residual of the fluid rows alone (no coupling, no constraints): A_f(x) - f_f.
  Vector fluid_residual() const;
  // Model decisions taken in setup (what, choice) for Run::decide.
  const std::vector<std::pair<std::string, std::string>>& decisions() const { return decisions_; }
  const FluidParameters& parameters() const { return prm_; }
  // Largest cell Reynolds number rho |v| h / mu of the current state (diagnostics).
  double max_cell_reynolds() const;

 private:
  void build_constraints(double t);
  void assemble(const Vector& x, bool matrix, bool picard, bool with_coupling, SparseMatrix* J, Vector& R) const;
  Eigen::MatrixXd projected_gradient(const Vector& x) const;
  NonlinearReport newton();
  void newton_loop(NonlinearReport& rep);
  Eigen::MatrixXd nodal_velocity(const Vector& x) const;
  // Components [first, first + count) of x per mesh node (0 without unknowns; a hanging node without
  // unknowns interpolated from its masters).
  Eigen::MatrixXd nodal_values(const Vector& x, int first, int count) const;
  // Unknown of component `comp` of mesh node `node` (-1: none), the value of x there (0: none), and
  // the unknowns of a cell (-1 entries for nodes without).
  Index dof(Index node, int comp) const {
    const Index k = node_index_[size_t(node)];
    return k < 0 ? -1 : k * (dim_ + 1) + comp;
  }
  double value(const Vector& x, Index node, int comp) const {
    const Index k = dof(node, comp);
    return k < 0 ? 0.0 : x[k];
  }
  void cell_dofs(const CellBlock& b, Index row, std::vector<Index>& dofs) const;
  // A nodal matrix (one row per mesh node) restricted to the nodes with unknowns, in their numbering,
  // and to the node pairs of the pattern (the fieldsplit's Schur mass; unchanged unless cut).
  SparseMatrix unknowns_block(SparseMatrix nodal) const;
  // fe/sparsity's add_element_vector / add_element_matrix, skipping the -1 entries of dofs.
  static void add_vector(Vector& R, const std::vector<Index>& dofs, const Eigen::VectorXd& Fe);
  static void add_matrix(SparseMatrix& J, const std::vector<Index>& dofs, const Eigen::MatrixXd& Ke);
  void decide(const std::string& what, const std::string& choice) { decisions_.emplace_back(what, choice); }
  std::string diagnose_stagnation() const;

  const Mesh& mesh_;
  FluidParameters prm_;
  FluidBoundaryConditions bc_;
  CouplingParameters coupling_prm_;
  int dim_ = 0;
  Index ndofs_ = 0;
  std::vector<Index> node_index_;  // mesh node -> its index in the numbering of the unknowns (-1: none)
  SparseMatrix pattern_;           // the serial kinds (not distributed_, not cut): the Jacobian's pattern, copied per assembly
  std::vector<std::vector<Index>> masters_;  // distributed_: node_masters of the constraints (pattern's fill)
  // Distributed assembly (--linear-solver petsc, docs/scale.md): each rank assembles the cells of
  // its METIS part, the matrix is summed by the solver, the residual over the ranks.
  bool distributed_ = false;
  MeshPartition partition_;
  std::vector<ElementSet> local_sets_;
  Vector neumann_;                 // int h . w over the pressure boundaries
  std::vector<double> orientation_;
  DofConstraints constraints_;
  std::vector<Index> hanging_dofs_;
  std::map<std::string, std::map<Index, double>> profiles_;  // parabolic inflow shapes
  std::vector<std::map<Index, Eigen::Vector3d>> slip_normals_;  // per free-slip boundary
  Index pressure_pin_ = -1;
  std::unique_ptr<FsiCoupling> coupling_;
  std::optional<CutInput> cut_;
  CutDofs cut_dofs_;
  Eigen::MatrixXd wall_velocity_;  // g per wall point (rows of cut_->cells.wall x 3)
  void setup_cut();
  SparseMatrix cut_pattern() const;  // the cut kinds' Jacobian pattern, built per assembly (not kept)
  std::map<std::string, Eigen::Vector3d> cut_region_forces() const;
  NsElementState cell_state(const CellBlock& b, Index row, const Vector& x) const;
  void assemble_cut_terms(const Vector& x, bool matrix, bool picard, SparseMatrix* J, Vector& R) const;
  std::optional<FsiCouplingInput> coupling_input_;
  Eigen::VectorXd viscous_diag_, mass_diag_;
  std::unique_ptr<LinearSolver> linear_solver_;  // kept across solves (newton_loop)
  std::string linear_chosen_;
  bool reused_pattern_ = false, reused_solver_ = false, have_partition_ = false;
  // SolverOptions::schur_mass of the linear solver, through this slot: a solver taken over by
  // reuse_structures calls its new owner.
  std::shared_ptr<std::function<SparseMatrix()>> schur_mass_ = std::make_shared<std::function<SparseMatrix()>>();

  // state and BDF history
  Vector x_, x_old_, x_old2_;
  double time_ = 0;
  int step_ = 0;
  bool have_history_ = false;
  // current time-discretisation of assemble()
  double dt_ = 0, a0_ = 0, a1_ = 0, a2_ = 0, t_eval_ = 0;
  std::vector<std::pair<std::string, std::string>> decisions_;
  bool setup_done_ = false;
};

}  // namespace fracfsi
