// solve-fluid: incompressible Navier-Stokes (paper eq_navier, eq_fluid_weak) on a P1/Q1 fluid mesh,
// steady or BDF2, optionally with an immersed solid coupled by the fictitious-domain constraint
// (eq_coupling_weak, eq_indicator; rows F and C of eq_discrete_system). docs/fluid.md.
//   solve-fluid fluid.h5 -o flow.h5 --viscosity 1e-3 --no-slip ymin,ymax --pressure xmin=1 --pressure xmax=0
//   solve-fluid box.h5 -o fd.h5 --solid plates.h5 --transfer T.h5 --no-slip ymax,ymin --pressure xmin=1
#include "app/fluid_options.hpp"
#include "app/fluid_run.hpp"
#include "app/model_decisions.hpp"
#include "app/side_names.hpp"
#include "app/tool.hpp"
#include "io/mesh_io.hpp"
#include "io/output_file.hpp"

using namespace fracfsi;

int main(int argc, char** argv) {
  Options opts("solve-fluid", "FLUID_MESH -o OUT.h5 [options]",
               "Incompressible Navier-Stokes (or Stokes) on a P1/Q1 mesh, equal order with SUPG/PSPG and grad-div\n"
               "stabilisation, hanging nodes eliminated; steady (Newton with line search) or BDF2 in time.\n"
               "With --solid, the flow is solved on the fluid part of the cut cells with Nitsche walls (--coupling\n"
               "cut, the default on one rank with a quad/hex mesh and no --transfer), or the fluid velocity is\n"
               "tied to the solid's over the overlap (the paper's fictitious domain, augmented Lagrangian of\n"
               "eq_coupling_weak on the fluid nodes with T_fsi 1 > t; --coupling augmented, the default otherwise).\n"
               "Boundaries not listed are do-nothing outflows. OUT holds the fluid mesh, the fields velocity, velocity_old,\n"
               "pressure (and lambda_fsi), /results/flow_rate/*, /results/force/*, residual histories.");
  opts.positionals("FLUID_MESH", "fluid mesh (.h5 or .msh): quadrilaterals/hexahedra or triangles/tetrahedra", 1, 1);
  opts.output(true);
  declare_fluid_options(opts, "", true);
  declare_flow_model_options(opts);
  declare_fluid_run_options(opts);
  opts.epilog("Results: /results/flow_rate/<boundary|plane> (outward positive, m^3/s in 3D, m^2/s in 2D),\n"
              "/results/force/<solid region> (N, force of the fluid on the solid), /results/residual_history/*.\n"
              "Model decisions (Stokes or Navier-Stokes from the Reynolds estimate, steady or BDF2) are printed,\n"
              "recorded in the provenance attribute model_decisions and in /results/model/*, and overridden by\n"
              "--flow and --time-step (docs/scene-file.md).\n"
              "Exit 1 names the cause when a solve fails (no NaN is ever written).");
  return run_tool(argc, argv, opts, [&](Run& run) {
    // 0. Every output, checked before any work (distinct files and sidecars, writable directories).
    if (opts.has("solid-output") && !opts.has("solid")) throw UsageError("option '--solid-output' needs --solid");
    OutputPaths outputs{{"--output", opts.output_path()}};
    if (opts.has("solid-output")) outputs.emplace_back("--solid-output", opts.get("solid-output"));
    run.outputs(outputs);
    // 1. The fluid mesh; material, boundary conditions, coupling, solver settings, time stepping.
    const std::string fluid_path = run.input(opts.inputs()[0]);
    Mesh fluid = read_mesh(fluid_path);
    add_axis_sides(fluid, opts);
    if (fluid.dim != 2 && fluid.dim != 3) throw InputError(fluid_path + ": mesh must be 2D or 3D");
    FluidSetup setup = fluid_setup_from_options(opts, fluid, fluid_path);
    fluid_time_stepping_from_options(opts, fluid.dim, setup.prm);
    if (const auto c = choose_coupling(opts, fluid, setup.prm, setup.coupling); !c.first.empty()) run.decide(c.first, c.second);

    // 2. The immersed solid (read first: the Reynolds estimate sees its volume and velocity).
    const ImmersedSolid solid = read_immersed_solid(run, fluid);

    // 3. What the scene requires (docs/scene-file.md, "Model decisions"): Stokes or Navier-Stokes, steady or not.
    const ReynoldsEstimate re = estimate_reynolds(fluid, setup.prm, setup.bc, channel_width_option(opts),
                                                  solid.given() ? &solid.mesh : nullptr, solid.max_speed());
    const Decision flow = decide_flow_model(opts, setup, re);
    run.decide(flow.first, flow.second);
    const Decision time = decide_time_model(setup.prm.scheme == TimeScheme::BDF2 ? setup.prm.time_step : 0.0, false);
    run.decide(time.first, time.second);

    // 4. The solver, coupled to the solid through T_fsi (eq_coupling_weak).
    FluidSolver solver(fluid, setup.prm, setup.bc, setup.coupling);
    if (solid.given()) attach_immersed_solid(run, solid, fluid, setup.coupling.kind, solver);
    solver.setup();
    for (const auto& [what, choice] : solver.decisions()) run.decide(what, choice);

    // 5. Solve: steady, or the time steps (from --initial if given); decisions taken on the way (a
    //    linear-solver fallback) are recorded too.
    const size_t decided = solver.decisions().size();
    const FluidRunLog log = run_fluid(run, solver);
    for (size_t i = decided; i < solver.decisions().size(); ++i) run.decide(solver.decisions()[i].first, solver.decisions()[i].second);

    // 6. Diagnostics and output.
    const FluidSummary sum = fluid_summary(solver, setup.planes);
    OutputFile& out = run.open(opts.output_path());
    write_mesh(out.h5(), fluid);
    write_fluid_output(out.h5(), solver, log, sum);
    write_result(out.h5(), "model/reynolds_estimate", {re.reynolds}, "1");
    write_result(out.h5(), "model/stokes_below", {opts.get_double("stokes-below")}, "1");
    write_result(out.h5(), "model/stokes", {setup.prm.stokes ? 1.0 : 0.0}, "1");
    if (opts.has("solid-output")) {
      if (!solver.has_coupling()) throw UsageError("option '--solid-output' needs --solid");
      write_solid_force(run.open(opts.get("solid-output")).h5(), solver);
    }
    run.commit();  // both files, or neither
    run.summary = fluid_summary_line(solver, log, sum);
  });
}
