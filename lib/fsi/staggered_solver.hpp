// One load (or time) step of the coupled problem by the staggered block Gauss-Seidel iteration of
// the paper (Sec. "Algorithm and Discretization", its flowchart; eq_discrete_system):
//   l = 1, 2, ...:
//     1. the fluid force of iterate l-1 on the solid, f_s = B^T y_lambda (row S's right-hand side);
//     2. the contact problem (A_s u = f + f_s, u2 - T_C u1 <= g) by semismooth Newton (solid/),
//        its displacement relaxed (Aitken) against the previous iterate;
//     3. the solid's velocity (u - u_n)/dt (0 when quasi-static) and its deformed configuration
//        x + u, onto which T_fsi is assembled anew (transfer/);
//     4. the constrained fluid problem (rows F and C) by Newton with the augmented Lagrangian (fluid/),
//        or under --flow reynolds the Reynolds equation on the fracture surfaces (fsi/reynolds_coupling);
//     5. stop when the relative step length max(|u_l - u_l-1| / |u_l|, |v_l - v_l-1| / |v_l|) <= tol
//        (or, before step 3, when the solid moved by <= tol after a fluid step <= tol: the fluid would
//        be solved around the same solid again). Cut mode: the solid's step alone, measured against at
//        least h_min of the fluid per node (docs/fsi.md "Cut mode": the cut is not continuous in u).
// The solid is quasi-static (the paper's choice); the fluid is steady, or one BDF2 step of dt.
// Rhythm of a deal.II tutorial: setup(), solve() (assemble inside each iteration), output().
#pragma once

#include <Eigen/Core>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "fluid/fluid_output.hpp"
#include "fluid/fluid_problem.hpp"
#include "fluid/fluid_solver.hpp"
#include "fsi/fsi_state.hpp"
#include "fsi/reynolds_coupling.hpp"
#include "io/h5file.hpp"
#include "solid/contact_problem.hpp"
#include "solid/solid_setup.hpp"

namespace fracfsi {

// Relaxation of the solid displacement between coupling iterations.
enum class Relaxation { None, Fixed, Aitken };

struct StaggeredParameters {
  double tolerance = 1e-9;   // relative step length (the paper's 1e-9)
  int max_iterations = 20;   // coupling iterations
  double time_step = 0;      // > 0: the fluid takes one BDF2 step and sees the solid velocity (u - u_n)/dt
  bool rigid = false;        // no solid solve: the solid keeps its displacement
  bool fluid = true;         // false: no fluid solve (dry contact, no fluid force)
  double load = 0;           // the load parameter of this step (recorded for closure curves)
  bool fluid_follows_solid = false;  // map the fluid box onto the deformed solid's bounding box
  Relaxation relaxation = Relaxation::None;  // the first iterate of a step is never relaxed
  double omega = 1;          // Fixed: the factor
  // Keep the solver structures across the coupling iterations (solve_solid, solve_fluid; docs/scale.md);
  // false (--no-solver-reuse): rebuild them in every iteration. The results are the same.
  bool solver_reuse = true;
};

// What the coupling iterations of the step built, and what they kept (results/coupling/reuse/*).
struct SolverReuse {
  int solid_setups = 0;            // contact problems set up and assembled (stiffness, contact rows)
  int solid_analyses = 0;          // symbolic analyses of the reduced contact system (cholmod)
  int solid_factorizations = 0;    // its numeric factorisations
  int solid_reused_factors = 0;    // Newton steps that solved with the kept factor of their active set
  int fluid_setups = 0;            // fluid dof numberings, sparsity patterns and partitions built
  int fluid_solves = 0;            // fluid solves (coupling iterations with a fluid solve)
  int fluid_linear_solvers = 0;    // linear solvers made (PETSc objects, UMFPACK's symbolic analysis)
  int fluid_symbolic_analyses = 0; // UMFPACK symbolic analyses
  int fluid_factorizations = 0;    // Jacobian factorisations or preconditioner set-ups
  double solid_setup_seconds = 0, solid_solve_seconds = 0;
  double fluid_setup_seconds = 0;  // FluidSolver::setup and T_fsi's assembly
  double fluid_linear_seconds = 0; // factorisations and solves
  double fluid_seconds = 0;        // the fluid solves in all
};

struct CouplingIterate {
  int iteration = 0;
  double step_solid = 0, step_fluid = 0;  // relative step lengths
  int solid_newton = 0, fluid_newton = 0;
  Index active = 0;                       // contact nodes in contact
  double omega = 1;                       // relaxation factor applied to the solid step
  double seconds = 0;
};

// Per contact pair (fracture plane): aperture statistics at the constrained non-mortar nodes.
struct PlaneStats {
  std::string name;
  double area = 0;              // sum of D_kk (m^2; m in 2D)
  double mean_aperture = 0;     // D-weighted mean of max(deformed gap, 0), m
  double contact_fraction = 0;  // active D_kk / all D_kk
  double max_penetration = 0;   // max(n . [u] - g), m (<= 0 up to rounding)
};

// --coupling cut, transient: the fluid's mass balance over the step (docs/fsi.md "Cut mode"),
// net outflow through the mesh boundary + rate of change of the fluid volume = 0 (incompressible):
struct CutMassBalance {
  double outflow = 0;        // sum over the fluid mesh's boundaries of int v . n (m^2/s in 2D)
  double volume_rate = 0;    // (|Omega_f|^{n+1} - |Omega_f|^n) / dt
  double wall_flux = 0;      // int_Gamma g . n_f: the rate the moving wall gives (n_f out of the fluid)
  Index changed_cells = 0;   // fluid cells whose CutState changed over the step
};

class StaggeredSolver {
 public:
  StaggeredSolver(const FsiState& initial, solid::SolidSetup solid, FluidSetup fluid, StaggeredParameters prm);

  // --flow reynolds: the fluid is the Reynolds equation on the contact pairs' fractures (before setup()).
  void use_reynolds(std::unique_ptr<ReynoldsCoupling> r) { reynolds_ = std::move(r); }
  const ReynoldsCoupling* reynolds() const { return reynolds_.get(); }

  void setup();  // mortar operators (reference configuration: linearised contact), fluid checks
  // Returns true when converged; `log` sees every iteration. Throws SolverError from the sub-solvers.
  bool solve(const std::function<void(const CouplingIterate&)>& log = {});
  // The state after the step (solid in /, fluid in /fluid; docs/fsi.md).
  void output(h5::File& f) const;

  const std::vector<CouplingIterate>& history() const { return history_; }
  std::vector<PlaneStats> plane_stats() const;
  const FluidSummary& fluid_summary() const { return fluid_summary_; }
  const CutMassBalance& cut_mass_balance() const { return cut_mass_; }
  Index newly_active_nodes() const { return newly_active_; }
  const SolverReuse& solver_reuse() const { return reuse_; }
  const std::map<std::string, Eigen::Vector3d>& cut_region_forces() const { return cut_region_forces_; }
  const solid::ContactProblem* contact() const { return contact_.get(); }
  const FsiState& state() const { return state_; }
  const FluidSetup& fluid_setup() const { return fluid_; }
  const solid::SolidSetup& solid_setup() const { return solid_; }
  // What setup() modelled beyond the tool's decisions (app/model_decisions.hpp), for Run::decide.
  std::vector<std::pair<std::string, std::string>> decisions;

 private:
  void solve_solid();
  void solve_fluid();
  void solve_reynolds_flow();
  void finish_step();
  void decide_reuse();
  // --coupling cut (docs/fsi.md "Cut mode").
  bool cut_mode() const { return fluid_.coupling.kind == CouplingKind::Cut; }
  Index fill_new_fluid_history(const FluidSolver& s, const Eigen::MatrixXd& solid_velocity, Eigen::MatrixXd& v,
                               Eigen::MatrixXd& v_old) const;
  void measure_cut_mass(const FluidSolver& s);
  Mesh cut_solid(const Eigen::MatrixXd& u, const Mesh& fluid) const;  // x + u, snapped (cut_step.cpp)

  FsiState state_;  // step start: displacement_old, fluid history; updated in place
  solid::SolidSetup solid_;
  FluidSetup fluid_;
  StaggeredParameters prm_;
  std::vector<MortarOperator> mortar_;
  std::unique_ptr<solid::ContactProblem> contact_;
  Mesh deformed_;                            // solid at x + u (the fluid's immersed body)
  Mesh fluid_mesh_;                          // the fluid mesh of the current fluid solve
  std::unique_ptr<FluidSolver> fluid_solver_;
  std::unique_ptr<ReynoldsCoupling> reynolds_;  // --flow reynolds
  FluidRunLog fluid_log_;
  FluidSummary fluid_summary_;
  Eigen::MatrixXd u_start_;                  // displacement at the step start
  std::vector<CouplingIterate> history_;
  SolverReuse reuse_;
  // --coupling cut: the fluid nodes active at the step start and the fluid volume there (transient),
  // the nodes that became fluid in the last iterate, its force per region, its mass balance.
  std::vector<char> active_start_;
  std::vector<CutState> state_start_;
  double fluid_volume_start_ = 0, cut_seconds_ = 0;
  Index newly_active_ = 0;
  std::map<std::string, Eigen::Vector3d> cut_region_forces_;
  CutMassBalance cut_mass_;
};

}  // namespace fracfsi
