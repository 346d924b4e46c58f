// solve-fluid: incompressible Navier-Stokes (paper eq_navier, eq_fluid_weak) on a P1/Q1 fluid mesh,
// steady or BDF2, optionally with an immersed solid coupled by the fictitious-domain constraint
// (eq_coupling_weak, eq_indicator; rows F and C of eq_discrete_system). docs/fluid.md.
//   solve-fluid fluid.h5 -o flow.h5 --viscosity 1e-3 --no-slip bottom,top --pressure left=1 --pressure right=0
//   solve-fluid box.h5 -o fd.h5 --solid plates.h5 --transfer T.h5 --no-slip top,bottom --pressure left=1
#include <algorithm>
#include <cmath>
#include <sstream>

#include "app/tool.hpp"
#include "fluid/block_ilu_gmres.hpp"
#include "fluid/fluid_options.hpp"
#include "fluid/fluid_output.hpp"
#include "fluid/fluid_solver.hpp"
#include "fsi/model_decisions.hpp"
#include "io/mesh_io.hpp"
#include "io/operator_io.hpp"
#include "io/output_file.hpp"
#include "transfer/transfer_io.hpp"

using namespace fracfsi;

namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

}  // namespace

int main(int argc, char** argv) {
  Options opts("solve-fluid", "FLUID_MESH -o OUT.h5 [options]",
               "Incompressible Navier-Stokes (or Stokes) on a P1/Q1 mesh, equal order with SUPG/PSPG and grad-div\n"
               "stabilisation, hanging nodes eliminated; steady (Newton with line search) or BDF2 in time.\n"
               "With --solid, the fluid velocity is tied to the solid's over the overlap (fictitious domain,\n"
               "augmented Lagrangian of eq_coupling_weak on the fluid nodes with T_fsi 1 > t). Boundaries not\n"
               "listed are do-nothing outflows. OUT holds the fluid mesh, the fields velocity, velocity_old,\n"
               "pressure (and lambda_fsi), /results/flow_rate/*, /results/force/*, residual histories.");
  opts.positionals("FLUID_MESH", "fluid mesh (.h5 or .msh): quadrilaterals/hexahedra or triangles/tetrahedra", 1, 1);
  opts.output(true);
  declare_fluid_options(opts);
  declare_flow_model_options(opts);
  opts.option("solid", "SOLID_MESH", "immersed solid mesh (P1/Q1); needs --transfer or assembles T_fsi itself");
  opts.option("solid-velocity", "FIELD", "point field of SOLID_MESH with the solid velocity (default: at rest)");
  opts.option("solid-region", "NAME", "only these regions of the solid (the force is reported per region)", "", true);
  opts.option("transfer", "T.h5", "assemble-transfer output (SOLID -> FLUID_MESH) with operators B, D, T");
  opts.option("solid-output", "FILE.h5", "also write the solid mesh with the field fluid_force = B^T lambda (N)");
  opts.flag("steady", "steady solve (the default: every boundary condition is constant in time)");
  opts.option("time-step", "DT", "BDF2 time step, s (BDF1 on the first step unless --initial has velocity_old)");
  opts.option("steps", "N", "number of time steps", "1");
  opts.option("initial", "STATE.h5", "initial state: fields velocity, [velocity_old], [pressure] on FLUID_MESH");
  opts.option("body-force", "FX,FY[,FZ]", "constant force density, N/m^3", "");
  opts.epilog("Results: /results/flow_rate/<boundary|plane> (outward positive, m^3/s in 3D, m^2/s in 2D),\n"
              "/results/force/<solid region> (N, force of the fluid on the solid), /results/residual_history/*.\n"
              "Model decisions (Stokes or Navier-Stokes from the Reynolds estimate, steady or BDF2) are printed,\n"
              "recorded in the provenance attribute model_decisions and in /results/model/*, and overridden by\n"
              "--flow and --time-step (docs/scene-file.md).\n"
              "Exit 1 names the cause when a solve fails (no NaN is ever written).");
  return run_tool(argc, argv, opts, [&](Run& run) {
    // 1. Parse the time stepping (the rest needs the mesh).
    if (opts.has("time-step") && opts.has("steady")) throw UsageError("give either --steady or --time-step, not both");
    if (!opts.has("time-step") && opts.has("steps")) throw UsageError("option '--steps' needs --time-step");
    if (opts.has("transfer") && !opts.has("solid")) throw UsageError("option '--transfer' needs --solid");

    // 2. Read the mesh; material, boundary conditions, solver settings.
    const std::string fluid_path = run.input(opts.inputs()[0]);
    const Mesh fluid = read_mesh(fluid_path);
    if (fluid.dim != 2 && fluid.dim != 3) throw InputError(fluid_path + ": mesh must be 2D or 3D");
    FluidSetup setup = fluid_setup_from_options(opts, fluid, fluid_path);
    FluidParameters& prm = setup.prm;
    const FluidBoundaryConditions& bc = setup.bc;
    const std::vector<FluxPlane>& planes = setup.planes;
    if (opts.has("time-step")) {
      prm.scheme = TimeScheme::BDF2;
      prm.time_step = opts.get_double("time-step");
      prm.steps = int(opts.get_int("steps"));
      if (!(prm.time_step > 0)) throw UsageError("option '--time-step': must be positive");
      if (prm.steps < 1) throw UsageError("option '--steps': must be >= 1");
    }
    if (opts.has("body-force")) {
      const auto f = opts.get_numbers("body-force", fluid.dim);
      const Eigen::Vector3d F(f[0], f[1], fluid.dim == 3 ? f[2] : 0.0);
      prm.body_force = [F](const Eigen::Vector3d&, double) { return F; };
    }
    // 3. The immersed solid (read first: the Reynolds estimate sees its volume and velocity).
    Mesh solid;
    std::string solid_path;
    Eigen::MatrixXd solid_velocity;
    if (opts.has("solid")) {
      solid_path = run.input(opts.get("solid"));
      solid = read_mesh(solid_path);
      if (solid.dim != fluid.dim) throw InputError(solid_path + ": solid is " + std::to_string(solid.dim) + "D, fluid " +
                                                   std::to_string(fluid.dim) + "D");
      if (opts.has("solid-velocity")) {
        const Field f = read_field(h5::File::open_read(solid_path), opts.get("solid-velocity"), solid);
        if (f.location != Location::Point || f.components() < solid.dim)
          throw InputError(solid_path + ": field '" + f.name + "' must be a point field with " +
                           std::to_string(solid.dim) + " components");
        solid_velocity = f.values.leftCols(solid.dim);
      }
    }
    // 4. What the scene requires (docs/scene-file.md, "Model decisions"): Stokes or Navier-Stokes, steady or not.
    const ReynoldsEstimate re =
        estimate_reynolds(fluid, prm, bc, channel_width_option(opts), opts.has("solid") ? &solid : nullptr,
                          solid_velocity.size() ? solid_velocity.rowwise().norm().maxCoeff() : 0.0);
    const Decision flow_decision = decide_flow_model(opts, setup, re);
    run.decide(flow_decision.first, flow_decision.second);
    const Decision time_decision = decide_time_model(prm.scheme == TimeScheme::BDF2 ? prm.time_step : 0.0, false);
    run.decide(time_decision.first, time_decision.second);
    FluidSolver solver(fluid, prm, bc);

    // 5. T_fsi (eq_coupling_weak).
    if (opts.has("solid")) {
      FsiCouplingInput in;
      in.solid = &solid;
      in.kind = setup.coupling;
      in.penalty = setup.penalty;
      in.threshold = setup.threshold;
      const std::vector<std::string> regions = opts.get_all("solid-region");
      for (const auto& r : regions) in.regions[r] = region_cells(solid, r, solid_path);
      if (regions.empty())
        for (const auto& [r, cells] : solid.regions) in.regions[r] = cells;
      if (solid_velocity.size()) in.solid_velocity = solid_velocity;
      if (opts.has("transfer")) {
        const std::string tp = run.input(opts.get("transfer"));
        in.transfer = read_transfer(h5::File::open_read(tp));
        run.decide("transfer operator", "read from " + tp);
      } else {
        TransferOptions to;
        if (regions.size() <= 1) {
          if (regions.size() == 1) to.src_region = regions[0];
          in.transfer = assemble_volume_transfer(solid, fluid, to);
        } else {
          for (const auto& r : regions) {  // B is additive over disjoint regions, D is the fluid's
            to.src_region = r;
            TransferOperator op = assemble_volume_transfer(solid, fluid, to);
            if (in.transfer.B.size() == 0) in.transfer = std::move(op);
            else in.transfer.B += op.B;
          }
        }
        run.decide("transfer operator", "assembled on the fly (dual multipliers, exact intersections)");
      }
      solver.set_coupling(std::move(in));
    }

    // 6. Set up and solve.
    solver.setup();
    for (const auto& [what, choice] : solver.decisions()) run.decide(what, choice);
    std::string chosen;
    make_fluid_linear_solver(prm.linear_solver, fluid.dim, long(fluid.num_points()), {}, &chosen);
    run.decide("linear solver", chosen + (prm.linear_solver == "auto" ? " (auto: " + std::to_string(fluid.num_points()) +
                                                                            " nodes, " + std::to_string(fluid.dim) + "D)"
                                                                      : ""));
    FluidRunLog log;
    if (prm.scheme == TimeScheme::Steady) {
      if (opts.has("initial")) {
        const h5::File st = h5::File::open_read(run.input(opts.get("initial")));
        const Field v = read_field(st, "velocity", fluid);
        Eigen::VectorXd p;
        if (has_field(st, "pressure")) p = read_field(st, "pressure", fluid).values.col(0);
        solver.set_initial(v.values.leftCols(fluid.dim), nullptr, p.size() ? &p : nullptr);
      }
      const NonlinearReport rep = solver.solve_steady();
      log.add(rep, solver.time());
      run.log("steady: " + std::to_string(rep.iterations) + " iterations (" + std::to_string(rep.picard_iterations) +
              " Picard), |R| " + num(rep.residuals.front()) + " -> " + num(rep.residuals.back()) +
              (rep.uzawa_updates ? ", " + std::to_string(rep.uzawa_updates) + " Uzawa updates" : ""));
    } else {
      Eigen::MatrixXd v0 = Eigen::MatrixXd::Zero(fluid.num_points(), fluid.dim), v1;
      Eigen::VectorXd p0;
      bool history = false;
      double t0 = 0;
      if (opts.has("initial")) {
        const h5::File st = h5::File::open_read(run.input(opts.get("initial")));
        v0 = read_field(st, "velocity", fluid).values.leftCols(fluid.dim);
        if (has_field(st, "velocity_old")) {
          v1 = read_field(st, "velocity_old", fluid).values.leftCols(fluid.dim);
          history = true;
        }
        if (has_field(st, "pressure")) p0 = read_field(st, "pressure", fluid).values.col(0);
        if (st.exists("/results/time")) t0 = st.read_double("/results/time").at(0);
        if (history && st.exists("/results/time_step")) {
          const double dt_old = st.read_double("/results/time_step").at(0);
          if (dt_old > 0 && std::abs(dt_old - prm.time_step) > 1e-12 * prm.time_step)
            run.decide("BDF2 history", "the initial state used dt = " + num(dt_old) + ", this run " +
                                           num(prm.time_step) + ": the history is used with the constant-step formula");
        }
      }
      solver.set_initial(v0, history ? &v1 : nullptr, p0.size() ? &p0 : nullptr, t0);
      run.decide("time integration", std::string(history ? "BDF2 from the given history" : "BDF1 first step, then BDF2") +
                                         ", dt = " + num(prm.time_step));
      Progress progress(run, "time steps", prm.steps);
      for (int n = 0; n < prm.steps; ++n) {
        const NonlinearReport rep = solver.advance();
        log.add(rep, solver.time());
        progress.update(n + 1);
      }
    }

    // 7. Diagnostics and output.
    const FluidSummary sum = fluid_summary(solver, planes);
    OutputFile out(opts.output_path());
    write_mesh(out.h5(), fluid);
    write_fluid_output(out.h5(), solver, log, sum);
    write_result(out.h5(), "model/reynolds_estimate", {re.reynolds}, "1");
    write_result(out.h5(), "model/stokes_below", {opts.get_double("stokes-below")}, "1");
    write_result(out.h5(), "model/stokes", {prm.stokes ? 1.0 : 0.0}, "1");
    out.commit(run.prov);
    if (opts.has("solid-output")) {
      if (!solver.has_coupling()) throw UsageError("option '--solid-output' needs --solid");
      OutputFile so(opts.get("solid-output"));
      write_solid_force(so.h5(), solver);
      so.commit(run.prov);
    }
    std::ostringstream sm;
    int iters = 0;
    for (double k : log.step_iterations) iters += int(k);
    sm << (prm.stokes ? "Stokes" : "Navier-Stokes")
       << (prm.scheme == TimeScheme::Steady ? " steady" : ", " + std::to_string(prm.steps) + " BDF2 steps") << " on "
       << fluid.num_points() << " nodes: " << iters << " nonlinear iterations (" << log.linear_method;
    if (!log.linear_iterations.empty() && log.linear_iterations.back() > 0)
      sm << ", " << int(*std::max_element(log.linear_iterations.begin(), log.linear_iterations.end()))
         << " linear iterations max";
    sm << ")";
    for (const auto& [name, q] : sum.flow_rates) sm << ", Q[" << name << "] = " << num(q);
    for (const auto& [name, F] : sum.forces) {
      sm << ", F[" << name << "] = (" << num(F[0]) << ", " << num(F[1]);
      if (fluid.dim == 3) sm << ", " << num(F[2]);
      sm << ") N";
    }
    sm << ", |div v| = " << num(sum.divergence_l2);
    run.summary = sm.str();
  });
}
