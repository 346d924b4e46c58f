// solve-fluid's stages between its options and its output (tools/solve-fluid.cpp tells them in
// order): the time stepping and body force, the immersed solid with its T_fsi (read or assembled),
// the steady solve or the time loop, and the one-line summary. docs/fluid.md.
#pragma once

#include <Eigen/Core>
#include <string>

#include "app/tool.hpp"
#include "fluid/fluid_output.hpp"
#include "fluid/fluid_solver.hpp"
#include "mesh/mesh.hpp"

namespace fracfsi {

// --steady, --time-step, --steps, --initial, --body-force and the immersed solid's options.
void declare_fluid_run_options(Options& o);
// Time scheme and body force into prm; UsageError naming the option.
void fluid_time_stepping_from_options(const Options& o, int dim, FluidParameters& prm);

// The immersed solid of --solid (empty mesh when not given), with its velocity (--solid-velocity).
struct ImmersedSolid {
  Mesh mesh;
  std::string path;
  Eigen::MatrixXd velocity;  // n_solid x dim (empty: at rest)
  bool given() const { return !path.empty(); }
  double max_speed() const { return velocity.size() ? velocity.rowwise().norm().maxCoeff() : 0.0; }
};
ImmersedSolid read_immersed_solid(Run& run, const Mesh& fluid);
// The coupling input: the solid, its regions (--solid-region, else all) and T_fsi (--transfer, or
// assembled on the fly); the choice recorded as a decision.
FsiCouplingInput immersed_coupling(Run& run, const ImmersedSolid& solid, const Mesh& fluid);
// The solid into the solver: --coupling cut computes the cut cells (transfer/cut_cells.hpp, its
// time recorded as a decision), every other kind T_fsi (immersed_coupling).
void attach_immersed_solid(Run& run, const ImmersedSolid& solid, const Mesh& fluid, CouplingKind kind,
                           FluidSolver& solver);

// Starts from --initial (if given) and runs the steady solve or prm.steps time steps, with progress.
FluidRunLog run_fluid(Run& run, FluidSolver& solver);
// "Navier-Stokes steady on N nodes: K nonlinear iterations (umfpack), Q[right] = ..., |div v| = ...".
std::string fluid_summary_line(const FluidSolver& solver, const FluidRunLog& log, const FluidSummary& sum);

}  // namespace fracfsi
