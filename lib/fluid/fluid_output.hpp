// solve-fluid's output in the HDF5 contract (docs/hdf5-layout.md, docs/fluid.md): point fields
// velocity, velocity_old (BDF2 history), pressure, lambda_fsi, fsi_indicator; /results/force/<region>,
// /results/flow_rate/<boundary or plane>, residual histories and solver statistics.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "fluid/diagnostics.hpp"
#include "fluid/fluid_solver.hpp"
#include "io/h5file.hpp"

namespace fracfsi {

// Histories accumulated over the solves of a run (one steady solve or every time step).
struct FluidRunLog {
  std::vector<double> nonlinear_residuals;   // all iterations, all steps
  std::vector<double> linear_residuals;
  std::vector<double> linear_iterations;
  std::vector<double> step_iterations;       // nonlinear iterations per solve
  std::vector<double> times;                 // time after each solve
  // Force on each solid region after each solve (rows of 3, N): /results/force_history/<region>.
  std::map<std::string, std::vector<Eigen::Vector3d>> force_history;
  int uzawa_updates = 0;
  double constraint_violation = 0;
  std::string linear_method;
  double seconds_assembly = 0, seconds_linear = 0;
  void add(const NonlinearReport& r, double time);
  // Appends the solver's current force per solid region (after add).
  void add_forces(const FluidSolver& s);
};

struct FluidSummary {
  std::map<std::string, double> flow_rates;              // boundary or plane -> Q
  std::map<std::string, Eigen::Vector3d> forces;         // solid region -> N
  double divergence_l2 = 0, gradient_l2 = 0;
};

// Diagnostics of the current state (flow rates through every named boundary and the planes).
FluidSummary fluid_summary(const FluidSolver& s, const std::vector<FluxPlane>& planes);

// Writes fields and results (not the mesh) into f.
// root: "" or a group such as "/fluid" (mesh_io.hpp).
void write_fluid_output(h5::File& f, const FluidSolver& s, const FluidRunLog& log, const FluidSummary& sum,
                        const std::string& root = "");

// Writes the solid mesh with the point field `fluid_force` (B^T lambda, N) into f.
void write_solid_force(h5::File& f, const FluidSolver& s);

// A state to start from (solve-fluid --initial): an earlier output on the same fluid mesh.
struct FluidInitialState {
  Eigen::MatrixXd velocity;      // n x dim
  Eigen::MatrixXd velocity_old;  // BDF2 history (empty: none)
  Eigen::VectorXd pressure;      // (empty: none)
  double time = 0;               // /results/time
  double time_step = 0;          // /results/time_step of the run that wrote it (0: none)
};
// Fields velocity, [velocity_old], [pressure] and /results/time[_step] of `f` on `fluid`.
FluidInitialState read_fluid_initial_state(const h5::File& f, const Mesh& fluid);
// Starts `s` from `init`: a steady solve takes its velocity and pressure as the first iterate, a
// transient run also the history and time. Returns the decisions taken (BDF2 history, time integration).
std::vector<std::pair<std::string, std::string>> start_fluid(FluidSolver& s, const FluidInitialState& init);

}  // namespace fracfsi
