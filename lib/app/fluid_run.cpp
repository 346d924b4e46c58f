#include "app/fluid_run.hpp"

#include <algorithm>
#include <sstream>

#include "base/error.hpp"
#include "base/format.hpp"
#include "io/mesh_io.hpp"
#include "transfer/transfer_io.hpp"

namespace fracfsi {

namespace {
std::string num(double v) { return format_number(v, 4); }
}  // namespace

void declare_fluid_run_options(Options& o) {
  o.option("solid", "SOLID_MESH", "immersed solid mesh (P1/Q1); needs --transfer or assembles T_fsi itself");
  o.option("solid-velocity", "FIELD", "point field of SOLID_MESH with the solid velocity (default: at rest)");
  o.option("solid-region", "NAME", "only these regions of the solid (the force is reported per region)", "", true);
  o.option("transfer", "T.h5", "assemble-transfer output (SOLID -> FLUID_MESH) with operators B, D, T");
  o.option("solid-output", "FILE.h5", "also write the solid mesh with the field fluid_force = B^T lambda (N)");
  o.flag("steady", "steady solve (the default: every boundary condition is constant in time)");
  o.option("time-step", "DT", "BDF2 time step, s (BDF1 on the first step unless --initial has velocity_old)");
  o.option("steps", "N", "number of time steps", "1");
  o.option("initial", "STATE.h5", "initial state: fields velocity, [velocity_old], [pressure] on FLUID_MESH");
  o.option("body-force", "FX,FY[,FZ]", "constant force density, N/m^3", "");
}

void fluid_time_stepping_from_options(const Options& o, int dim, FluidParameters& prm) {
  if (o.has("time-step") && o.has("steady")) throw UsageError("give either --steady or --time-step, not both");
  if (!o.has("time-step") && o.has("steps")) throw UsageError("option '--steps' needs --time-step");
  if (o.has("time-step")) {
    prm.scheme = TimeScheme::BDF2;
    prm.time_step = o.get_double("time-step");
    prm.steps = int(o.get_int("steps"));
    if (!(prm.time_step > 0)) throw UsageError("option '--time-step': must be positive");
    if (prm.steps < 1) throw UsageError("option '--steps': must be >= 1");
  }
  if (o.has("body-force")) {
    const auto f = o.get_numbers("body-force", dim);
    const Eigen::Vector3d F(f[0], f[1], dim == 3 ? f[2] : 0.0);
    prm.body_force = [F](const Eigen::Vector3d&, double) { return F; };
  }
}

ImmersedSolid read_immersed_solid(Run& run, const Mesh& fluid) {
  const Options& o = run.opts;
  if (o.has("transfer") && !o.has("solid")) throw UsageError("option '--transfer' needs --solid");
  ImmersedSolid s;
  if (!o.has("solid")) return s;
  s.path = run.input(o.get("solid"));
  s.mesh = read_mesh(s.path);
  if (s.mesh.dim != fluid.dim)
    throw InputError(s.path + ": solid is " + std::to_string(s.mesh.dim) + "D, fluid " + std::to_string(fluid.dim) + "D");
  if (o.has("solid-velocity")) {
    const Field f = read_field(h5::File::open_read(s.path), o.get("solid-velocity"), s.mesh);
    if (f.location != Location::Point || f.components() < s.mesh.dim)
      throw InputError(s.path + ": field '" + f.name + "' must be a point field with " + std::to_string(s.mesh.dim) +
                       " components");
    s.velocity = f.values.leftCols(s.mesh.dim);
  }
  return s;
}

FsiCouplingInput immersed_coupling(Run& run, const ImmersedSolid& solid, const Mesh& fluid) {
  const Options& o = run.opts;
  FsiCouplingInput in;
  in.solid = &solid.mesh;
  const std::vector<std::string> regions = o.get_all("solid-region");
  for (const auto& r : regions) in.regions[r] = region_cells(solid.mesh, r, solid.path);
  if (regions.empty())
    for (const auto& [r, cells] : solid.mesh.regions) in.regions[r] = cells;
  in.solid_velocity = solid.velocity;
  if (o.has("transfer")) {
    const std::string tp = run.input(o.get("transfer"));
    in.transfer = read_transfer(h5::File::open_read(tp));
    run.decide("transfer operator", "read from " + tp);
  } else {
    in.transfer = assemble_fsi_transfer(solid.mesh, fluid, regions);
    run.decide("transfer operator", "assembled on the fly (dual multipliers, exact intersections)");
  }
  return in;
}

void attach_immersed_solid(Run& run, const ImmersedSolid& solid, const Mesh& fluid, CouplingKind kind,
                           FluidSolver& solver) {
  if (kind != CouplingKind::Cut) {
    solver.set_coupling(immersed_coupling(run, solid, fluid));
    return;
  }
  if (run.opts.has("transfer")) throw UsageError("option '--transfer' does not go with --coupling cut");
  CutInput in;
  in.cells = compute_cut_cells(fluid, solid.mesh);
  in.solid = &solid.mesh;
  in.solid_velocity = solid.velocity;
  run.decide("cut cells", "computed from " + solid.path + " in " + num(in.cells.seconds) + " s (exact cell-solid "
             "intersections, transfer/cut_cells)");
  solver.set_cut(std::move(in));
}

FluidRunLog run_fluid(Run& run, FluidSolver& solver) {
  const FluidParameters& prm = solver.parameters();
  FluidInitialState init;
  if (run.opts.has("initial"))
    init = read_fluid_initial_state(h5::File::open_read(run.input(run.opts.get("initial"))), solver.mesh());
  for (const auto& [what, choice] : start_fluid(solver, init)) run.decide(what, choice);
  FluidRunLog log;
  if (prm.scheme == TimeScheme::Steady) {
    const NonlinearReport rep = solver.solve_steady();
    log.add(rep, solver.time());
    run.log("steady: " + std::to_string(rep.iterations) + " iterations (" + std::to_string(rep.picard_iterations) +
            " Picard), |R| " + num(rep.residuals.front()) + " -> " + num(rep.residuals.back()) +
            (rep.uzawa_updates ? ", " + std::to_string(rep.uzawa_updates) + " Uzawa updates" : ""));
    return log;
  }
  Progress progress(run, "time steps", prm.steps);
  for (int n = 0; n < prm.steps; ++n) {
    const NonlinearReport rep = solver.advance();  // before solver.time(): the time after the step
    log.add(rep, solver.time());
    log.add_forces(solver);
    progress.update(n + 1);
  }
  return log;
}

std::string fluid_summary_line(const FluidSolver& solver, const FluidRunLog& log, const FluidSummary& sum) {
  const FluidParameters& prm = solver.parameters();
  std::ostringstream sm;
  int iters = 0;
  for (double k : log.step_iterations) iters += int(k);
  sm << (prm.stokes ? "Stokes" : "Navier-Stokes")
     << (prm.scheme == TimeScheme::Steady ? " steady" : ", " + std::to_string(prm.steps) + " BDF2 steps") << " on "
     << solver.mesh().num_points() << " nodes: " << iters << " nonlinear iterations (" << log.linear_method;
  if (!log.linear_iterations.empty() && log.linear_iterations.back() > 0)
    sm << ", " << int(*std::max_element(log.linear_iterations.begin(), log.linear_iterations.end()))
       << " linear iterations max";
  sm << ")";
  for (const auto& [name, q] : sum.flow_rates) sm << ", Q[" << name << "] = " << num(q);
  for (const auto& [name, F] : sum.forces) {
    sm << ", F[" << name << "] = (" << num(F[0]) << ", " << num(F[1]);
    if (solver.dim() == 3) sm << ", " << num(F[2]);
    sm << ") N";
  }
  sm << ", |div v| = " << num(sum.divergence_l2);
  return sm.str();
}

}  // namespace fracfsi
