#include "fluid/fluid_output.hpp"

#include <cmath>
#include <memory>

#include "base/error.hpp"
#include "base/format.hpp"
#include "base/parallel.hpp"
#include "fluid/boundary_data.hpp"
#include "io/mesh_io.hpp"
#include "io/operator_io.hpp"
#include "transfer/solid_interior.hpp"

namespace fracfsi {

void FluidRunLog::add(const NonlinearReport& r, double time) {
  nonlinear_residuals.insert(nonlinear_residuals.end(), r.residuals.begin(), r.residuals.end());
  linear_residuals.insert(linear_residuals.end(), r.linear_residuals.begin(), r.linear_residuals.end());
  for (int it : r.linear_iterations) linear_iterations.push_back(it);
  step_iterations.push_back(r.iterations);
  times.push_back(time);
  uzawa_updates += r.uzawa_updates;
  constraint_violation = r.constraint_violation;
  if (!r.linear_method.empty()) linear_method = r.linear_method;
  seconds_assembly += r.seconds_assembly;
  seconds_linear += r.seconds_linear;
}

void FluidRunLog::add_forces(const FluidSolver& s) {
  for (const auto& [name, F] : s.solid_region_forces()) force_history[name].push_back(F);
}

FluidSummary fluid_summary(const FluidSolver& s, const std::vector<FluxPlane>& planes) {
  FluidSummary sum;
  const Mesh& m = s.mesh();
  const Eigen::MatrixXd v = s.velocity();
  const std::vector<double> orient = facet_orientation(m);
  for (const auto& [name, ids] : m.boundaries)
    sum.flow_rates[name] = s.has_cut() ? s.boundary_flow_rate(name) : boundary_flow_rate(m, v, name, orient);
  FluidPoint in_fluid;  // cut cells: the planes see the fluid only (no extension values in the rock)
  std::unique_ptr<SolidInterior> solid;
  if (s.has_cut() && !planes.empty()) {
    const CutCells& cc = *s.cut_cells();
    if (s.cut_solid()) solid = std::make_unique<SolidInterior>(*s.cut_solid());
    in_fluid = [&cc, &solid](Index cell, const Eigen::Vector3d& x) {
      const CutState st = cc.state[size_t(cell)];
      return st == CutState::Fluid || (st == CutState::Cut && (!solid || !solid->contains(x)));
    };
  }
  for (const FluxPlane& p : planes) sum.flow_rates[p.name] = plane_flow_rate(m, v, p, in_fluid);
  sum.forces = s.solid_region_forces();
  sum.divergence_l2 = divergence_l2(m, v);
  sum.gradient_l2 = gradient_l2(m, v);
  return sum;
}

void write_fluid_output(h5::File& f, const FluidSolver& s, const FluidRunLog& log, const FluidSummary& sum,
                        const std::string& root) {
  const int d = s.dim();
  write_field(f, point_field("velocity", s.velocity(), "m/s"), root);
  write_field(f, point_field("velocity_old", s.velocity_old(), "m/s"), root);
  write_field(f, point_field("pressure", s.pressure(), "Pa"), root);
  if (s.has_coupling()) {
    write_field(f, point_field("lambda_fsi", s.fsi_multiplier(), d == 3 ? "N/m^3" : "N/m^2"), root);
    Eigen::MatrixXd ind = Eigen::MatrixXd::Zero(s.mesh().num_points(), 1);
    for (Index k : s.coupling()->nodes) ind(k, 0) = 1;
    write_field(f, point_field("fsi_indicator", ind, "1"), root);
    write_field(f, point_field("fsi_transfer_ones", s.coupling()->t_one, "1"), root);
    const Eigen::MatrixXd fs = s.solid_nodal_force();
    write_result(f, "solid_nodal_force", std::vector<double>(fs.data(), fs.data() + fs.size()), "N", root);
    for (const auto& [name, F] : sum.forces)
      write_result(f, "force/" + name, std::vector<double>(F.data(), F.data() + d), "N", root);
    write_result(f, "fsi/constraint_violation", {log.constraint_violation}, "1", root);
    write_result(f, "fsi/uzawa_updates", {double(log.uzawa_updates)}, "1", root);
    write_result(f, "fsi/indicated_nodes", {double(s.coupling()->nodes.size())}, "1", root);
  }
  if (s.has_cut())  // the Nitsche wall flux per solid region (docs/fluid.md "Cut cells")
    for (const auto& [name, F] : sum.forces)
      write_result(f, "force/" + name, std::vector<double>(F.data(), F.data() + d), "N", root);
  for (const auto& [name, q] : sum.flow_rates) write_result(f, "flow_rate/" + name, {q}, d == 3 ? "m^3/s" : "m^2/s", root);
  write_result(f, "residual_history/nonlinear", log.nonlinear_residuals, "1", root);
  write_result(f, "residual_history/linear", log.linear_residuals, "1", root);
  write_result(f, "linear_iterations", log.linear_iterations, "1", root);
  write_result(f, "nonlinear_iterations", log.step_iterations, "1", root);
  write_result(f, "divergence_l2", {sum.divergence_l2}, d == 3 ? "m^1.5/s" : "m/s", root);
  write_result(f, "velocity_gradient_l2", {sum.gradient_l2}, d == 3 ? "m^1.5/s" : "m/s", root);
  write_result(f, "time", {s.time()}, "s", root);
  if (!log.force_history.empty()) {  // transient runs: one row per step (docs/fluid.md "DFG")
    write_result(f, "step_times", log.times, "s", root);
    for (const auto& [name, rows] : log.force_history) {
      std::vector<double> v;
      for (const Eigen::Vector3d& F : rows) v.insert(v.end(), F.data(), F.data() + d);
      if (f.parallel()) mpi_broadcast(v.data(), v.size());  // rank 0's, as write_result
      for (double x : v)
        if (!std::isfinite(x)) throw SolverError("result 'force_history/" + name + "' is NaN or Inf; refusing to write it");
      const std::string ds = root + "/results/force_history/" + name;
      f.write(ds, v.data(), std::int64_t(rows.size()), d);
      f.set_attr(ds, "units", std::string("N"));
    }
  }
  write_result(f, "time_step", {s.parameters().time_step}, "s", root);
  write_result(f, "seconds_assembly", {log.seconds_assembly}, "s", root);
  write_result(f, "seconds_linear_solve", {log.seconds_linear}, "s", root);
  f.set_attr(root + "/results/linear_iterations", "method", log.linear_method);
}

void write_solid_force(h5::File& f, const FluidSolver& s) {
  write_mesh(f, *s.coupling()->in.solid);
  write_field(f, point_field("fluid_force", s.solid_nodal_force(), "N"));
}

FluidInitialState read_fluid_initial_state(const h5::File& f, const Mesh& fluid) {
  FluidInitialState st;
  st.velocity = read_field(f, "velocity", fluid).values.leftCols(fluid.dim);
  if (has_field(f, "velocity_old")) st.velocity_old = read_field(f, "velocity_old", fluid).values.leftCols(fluid.dim);
  if (has_field(f, "pressure")) st.pressure = read_field(f, "pressure", fluid).values.col(0);
  if (f.exists("/results/time")) st.time = f.read_double("/results/time").at(0);
  if (f.exists("/results/time_step")) st.time_step = f.read_double("/results/time_step").at(0);
  return st;
}

std::vector<std::pair<std::string, std::string>> start_fluid(FluidSolver& s, const FluidInitialState& init) {
  const FluidParameters& prm = s.parameters();
  const Eigen::VectorXd* p = init.pressure.size() ? &init.pressure : nullptr;
  if (prm.scheme == TimeScheme::Steady) {
    if (init.velocity.size()) s.set_initial(init.velocity, nullptr, p);
    return {};
  }
  std::vector<std::pair<std::string, std::string>> decisions;
  const bool history = init.velocity_old.size() > 0;
  const double dt = prm.time_step;
  if (history && init.time_step > 0 && std::abs(init.time_step - dt) > 1e-12 * dt)
    decisions.emplace_back("BDF2 history", "the initial state used dt = " + format_number(init.time_step, 4) +
                                               ", this run " + format_number(dt, 4) +
                                               ": the history is used with the constant-step formula");
  const Eigen::MatrixXd v0 =
      init.velocity.size() ? init.velocity : Eigen::MatrixXd::Zero(s.mesh().num_points(), s.dim());
  s.set_initial(v0, history ? &init.velocity_old : nullptr, p, init.time);
  decisions.emplace_back("time integration", std::string(history ? "BDF2 from the given history"
                                                                 : "BDF1 first step, then BDF2") +
                                                 ", dt = " + format_number(dt, 4));
  return decisions;
}

}  // namespace fracfsi
