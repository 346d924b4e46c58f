// What the fluid solver is asked to solve: material, boundary conditions on named boundaries,
// time stepping, nonlinear and linear solver settings (docs/fluid.md).
// Incompressible Navier-Stokes on the computational domain Omega (paper eq_navier, eq_fluid_weak),
// equal-order P1-P1 / Q1-Q1 with SUPG/PSPG + grad-div (stabilization.hpp).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "fluid/diagnostics.hpp"

namespace fracfsi {

// Space-time data: f(x, t).
using SpaceTimeVector = std::function<Eigen::Vector3d(const Eigen::Vector3d& x, double t)>;

struct FluidBoundaryConditions {
  std::vector<std::string> no_slip;                     // v = 0 (wins at nodes shared with other conditions)
  std::vector<std::string> free_slip;                   // v . n = 0, zero tangential traction
  std::map<std::string, Eigen::Vector3d> velocity;      // constant prescribed velocity
  std::map<std::string, double> parabolic_inflow;       // fully developed profile, peak UMAX, along -n
  std::map<std::string, double> pressure;               // Neumann traction h = -p n (eq_bc_f_nm)
  std::map<std::string, SpaceTimeVector> velocity_function;  // general Dirichlet data v = g(x, t)
  // Every boundary not listed is a do-nothing outflow (zero pseudo-traction).
};

enum class TimeScheme { Steady, BDF2 };

struct FluidParameters {
  double density = 1000;        // rho, kg/m^3
  double viscosity = 1e-3;      // mu, dynamic, Pa s
  bool stokes = false;          // drop convection (and SUPG's advective test function)
  SpaceTimeVector body_force;   // force density f, N/m^3 (empty: none)

  TimeScheme scheme = TimeScheme::Steady;
  double time_step = 0;         // BDF2 (BDF1 on the first step unless a history is given)
  int steps = 0;

  // Newton with backtracking line search on the full residual; picard_iterations Picard steps first.
  int picard_iterations = 0;
  int max_iterations = 50;
  double tolerance = 1e-9;           // relative to the first residual of the solve
  double absolute_tolerance = 0;     // 0: 1e-14 times the residual scale of the data
  std::string linear_solver = "auto";  // auto: umfpack in 2D and up to 100000 nodes in 3D, else gmres-bilu0
  double linear_tolerance = 1e-8;      // iterative solvers: relative residual
  int quadrature_order = 3;
  bool viscous_reconstruction = false;  // consistent r_M via projected grad v, lagged (ns_element.hpp)
  // Fictitious domain (--solid-stabilization reaction): on cells whose nodes are all coupled, tau_M
  // includes the reaction kappa_k / (rho m_k) of the relative penalty solid_reaction_penalty
  // (Brinkman-consistent), so that PSPG moves no mass through the solid (fluid_solver.cpp). With
  // --coupling multiplier or penalty; the augmented coupling's Uzawa iteration stagnates with it.
  bool solid_reaction = false;
  double solid_reaction_penalty = 1e-4;  // --solid-reaction-penalty: relative, like CouplingParameters'
  // InputError naming the flag of the first parameter out of range.
  void check() const;
};

// Cut: the fluid lives on the exact fluid part of the cut cells (transfer/cut_cells.hpp), the wall
// velocity is imposed by Nitsche's method, the cut cells carry a ghost penalty (docs/fluid.md "Cut cells").
enum class CouplingKind { Augmented, Penalty, Multiplier, Cut };
const char* coupling_kind_name(CouplingKind k);  // "augmented", "penalty", "multiplier", "cut"

// The fictitious-domain coupling to an immersed solid (eq_coupling_weak, eq_indicator; fsi_coupling.hpp).
struct CouplingParameters {
  CouplingKind kind = CouplingKind::Augmented;
  // eps of the penalty P_f = eps^-1 I M_f: kappa_k = (mu int|grad phi_k|^2 + rho/dt int phi_k) / eps.
  double relative_penalty = 1e-4;
  double threshold = 0.1;  // eq_indicator t: the fluid nodes with T_fsi 1 > t are coupled
  // Cut (docs/fluid.md "Cut cells"): Nitsche penalty gamma_N of gamma_N mu / h (--nitsche-penalty),
  // ghost-penalty constants gamma_u, gamma_p of the velocity and pressure gradient jumps (--ghost-penalty).
  double nitsche_penalty = 20;
  double ghost_penalty_velocity = 0.01, ghost_penalty_pressure = 0.1;
  // InputError naming the flag (--relative-penalty, --coupling-threshold, --nitsche-penalty,
  // --ghost-penalty) of a value out of range.
  void check() const;
};

// Everything solve-fluid and fsi-step ask of the fluid (app/fluid_options.hpp fills it from options).
struct FluidSetup {
  FluidParameters prm;
  FluidBoundaryConditions bc;
  std::vector<FluxPlane> planes;  // flow rates to report
  CouplingParameters coupling;
};

}  // namespace fracfsi
