// fsi-step: one load (or time) step of the coupled hydro-mechanical problem by the staggered block
// Gauss-Seidel iteration of the paper (Sec. "Algorithm and Discretization", eq_discrete_system):
// fluid force -> contact problem -> solid configuration and velocity -> constrained fluid, until the
// relative step length is <= --tolerance. docs/fsi.md.
//   fsi-step solid.h5 --fluid-mesh fluid.h5 -o step_001.h5 --displace top=free,free,-1e-4 ... (first step)
//   fsi-step step_001.h5 -o step_002.h5 --displace top=free,free,-2e-4 ...                     (restart)
//   fsi-step solid.h5 -o step_001.h5 --flow reynolds --contact A:B --pressure xmin=1e3 --pressure xmax=0 ...
//                                      (the Reynolds equation on the fractures, no fluid mesh; docs/fsi.md)
#include <cmath>
#include <cstdio>
#include <iostream>

#include "app/fsi_run.hpp"
#include "app/side_names.hpp"
#include "app/tool.hpp"
#include "app/model_decisions.hpp"
#include "app/scene_file.hpp"
#include "fsi/staggered_solver.hpp"
#include "io/operator_io.hpp"
#include "io/output_file.hpp"
#include "reynolds/reynolds_validity.hpp"

using namespace fracfsi;

int main(int argc, char** argv) {
  Options opts("fsi-step", "STATE_IN.h5 -o STATE_OUT.h5 [--fluid-mesh FLUID.h5] [options]",
               "One load or time step of the coupled problem (block Gauss-Seidel): the fluid force B^T lambda goes to\n"
               "the solid, the contact problem is solved (semismooth Newton, dual mortar), T_fsi is assembled on the\n"
               "deformed solid and the constrained fluid is solved (Newton, augmented Lagrangian); repeated until the\n"
               "relative step length of displacement and velocity is <= --tolerance. STATE_IN is a state file of an\n"
               "earlier step or, on the first step, the solid mesh (with --fluid-mesh). STATE_OUT holds the solid\n"
               "(mesh, displacement, contact fields, fluid_force) and the fluid under /fluid (velocity, BDF2 history,\n"
               "pressure), with sidecars STATE_OUT.xdmf (solid) and STATE_OUT_fluid.xdmf (fluid).");
  opts.positionals("STATE_IN", "state file of the previous step, or the solid mesh on the first step", 1, 1);
  opts.output(true);
  declare_fsi_step_options(opts);
  opts.epilog("Solid and fluid options mean what they mean in solve-contact and solve-fluid; their solver limits are\n"
              "--contact-max-iterations, --fluid-tolerance, --fluid-max-iterations here. A step that does not converge\n"
              "exits 1 and keeps its last iterate in STATE_OUT.unconverged.h5. Model decisions (solid rigid or elastic,\n"
              "contact or none, Stokes or Navier-Stokes, steady or BDF2) are printed, recorded in the provenance\n"
              "attribute model_decisions and in /results/model/*, and overridden by --model-solid, --model-contact,\n"
              "--flow, --time-step (docs/scene-file.md). STATE_IN must be a converged state: an .unconverged.h5 file, or one\n"
              "whose /state converged is 0, exits 2 unless --accept-unconverged. --scene-file F --check validates the\n"
              "scene file and does nothing else (exit 0 or 2). --flow reynolds (never chosen by auto) replaces the fluid by\n"
              "the Reynolds equation on each --contact pair's fracture (no --fluid-mesh; --pressure/--no-slip name its\n"
              "boundaries <NONMORTAR>_rim and axis sides), its pressure pushing both faces; results under /reynolds.\n"
              "--coupling cut: the fluid lives on the exact fluid part of the cells cut by the solid at x + u (recomputed\n"
              "in every coupling iteration, Nitsche walls moving at (u - u_n)/DT), its consistent wall force distributed\n"
              "to the solid's surface nodes; fluid nodes the solid uncovers start from the solid's velocity (results/cut/*).\n"
              "Layout and algorithm: docs/fsi.md.");
  // A scene file: its options go first (the command line's override them; docs/scene-file.md).
  std::vector<std::string> args;
  bool check = false;
  for (int i = 1; i < argc; ++i) check |= std::string(argv[i]) == "--check";
  try {
    args = expand_scene_arguments(argc, argv, opts);  // reads and validates the scene file
    if (check && !scene_file_argument(argc, argv, opts).empty()) {  // --scene-file F --check: nothing else to do
      std::cout << "fsi-step: " << scene_file_argument(argc, argv, opts) << ": valid scene file" << std::endl;
      return 0;
    }
  } catch (const UsageError& e) {
    std::cerr << "fsi-step: error: " << e.what() << " (try 'fsi-step --help')\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "fsi-step: error: " << e.what() << "\n";
    return 2;
  }
  std::vector<char*> arg_ptrs;
  for (auto& a : args) arg_ptrs.push_back(a.data());
  arg_ptrs.push_back(nullptr);
  return run_tool(int(args.size()), arg_ptrs.data(), opts, [&](Run& run) {
    if (opts.has("check")) throw UsageError("option '--check' needs --scene-file");
    // 0. The output (or, for a step that does not converge, its .unconverged.h5), checked before any work.
    run.outputs({{"--output", opts.output_path()}, {"--output (unconverged)", unconverged_path(opts.output_path())}});
    if (opts.has("scene-file")) {
      run.input(opts.get("scene-file"));
      run.log("scene " + opts.get("scene-file") + ": " + std::to_string(args.size() - std::size_t(argc)) +
              " options taken from it (the command line's win)");
    }
    // 1. Read the state (or the first step's solid and fluid meshes).
    const std::string in_path = run.input(opts.inputs().at(0));
    //    --flow reynolds: no fluid mesh (a state's /fluid, of an earlier Navier-Stokes step, is dropped).
    const bool reynolds = reynolds_flow(opts);
    const std::string fluid_path = opts.has("fluid-mesh") && !reynolds ? run.input(opts.get("fluid-mesh")) : std::string();
    FsiState state = read_fsi_state(in_path, fluid_path, opts.has("accept-unconverged"), !reynolds);
    if (reynolds) state.fluid = Mesh{}, state.velocity.resize(0, 0), state.velocity_old.resize(0, 0), state.pressure.resize(0);
    add_axis_sides(state.solid, opts);
    if (!reynolds) add_axis_sides(state.fluid, opts);
    // 2. The solid's and the fluid's problems, and the coupling iteration.
    solid::SolidSetup solid = solid::solid_setup_from_options(opts, state.solid, in_path, "contact-");
    FluidSetup fluid = reynolds ? FluidSetup{}
                                : fluid_setup_from_options(opts, state.fluid, fluid_path.empty() ? in_path : fluid_path, "fluid-");
    StaggeredParameters prm = staggered_parameters_from_options(opts);
    // 3. What the scene requires (docs/scene-file.md, "Model decisions"): each printed and recorded.
    std::vector<Decision> decisions;
    ReynoldsEstimate re;
    RigidEstimate rigid_est;
    std::unique_ptr<ReynoldsCoupling> coupling;
    if (reynolds) {  // opt-in: the solid is elastic, the fractures are its contact pairs
      decisions.push_back(reynolds_flow_decision());
      prm.rigid = opts.has("rigid") || opts.get("model-solid") == "rigid";
      decisions.push_back({"solid", "elastic (--flow reynolds: the fracture's aperture is the contact solution)"});
      decisions.push_back(decide_contact_model(opts, solid, prm.rigid));
      coupling = reynolds_coupling_from_options(opts, state.solid, solid, prm.rigid, in_path);
      decisions.push_back(decide_time_model(prm.time_step, true));
    } else {
      re = estimate_reynolds(state.fluid, fluid.prm, fluid.bc, channel_width_option(opts), &state.solid);
      if (prm.fluid) decisions.push_back(decide_flow_model(opts, fluid, re));
      rigid_est = estimate_rigid(state.solid, solid, state.fluid, re, prm.fluid);
      Decision solid_decision;
      prm.rigid = decide_solid_model(opts, rigid_est, solid_decision);
      decisions.push_back(solid_decision);
      decisions.push_back(decide_contact_model(opts, solid, prm.rigid));
      if (prm.fluid) decisions.push_back(decide_time_model(prm.time_step, true));
    }
    if (!prm.rigid && solid.loads.displace.empty())
      throw UsageError("the solid needs --displace conditions (or --rigid / --model-solid rigid for an immersed rigid body)");
    for (const auto& [what, choice] : decisions) run.decide(what, choice);
    // 4. Set up and iterate.
    StaggeredSolver step(state, std::move(solid), std::move(fluid), prm);
    if (coupling) step.use_reynolds(std::move(coupling));
    step.setup();
    for (const auto& [what, choice] : step.decisions) run.decide(what, choice);
    const std::size_t decided = step.decisions.size();
    run.log("step " + std::to_string(state.step + 1) + ": solid " + std::to_string(state.solid.num_points()) +
            " nodes, " +
            (step.reynolds() ? "Reynolds surface " + std::to_string(step.reynolds()->surface().mesh.num_points())
                             : "fluid " + std::to_string(state.fluid.num_points())) +
            " nodes");
    const bool converged = step.solve([&](const CouplingIterate& it) {
      char buf[240];
      if (reynolds)
        std::snprintf(buf, sizeof buf,
                      "coupling %d: step solid %.3e Reynolds pressure %.3e, relaxation %.3g, contact %d Newton (%ld "
                      "active), %.2f s",
                      it.iteration, it.step_solid, it.step_fluid, it.omega, it.solid_newton, long(it.active), it.seconds);
      else
        std::snprintf(buf, sizeof buf,
                      "coupling %d: step solid %.3e fluid %.3e, relaxation %.3g, contact %d Newton (%ld active), fluid "
                      "%d Newton, %.2f s",
                      it.iteration, it.step_solid, it.step_fluid, it.omega, it.solid_newton, long(it.active),
                      it.fluid_newton, it.seconds);
      run.log(buf);
    });
    for (std::size_t k = decided; k < step.decisions.size(); ++k) run.decide(step.decisions[k].first, step.decisions[k].second);
    // 4b. --flow reynolds: does the local cubic law hold on the last iterate (recorded as solve-reynolds does)?
    ReynoldsValidity validity;
    if (const ReynoldsCoupling* r = step.reynolds(); r && r->solution().pressure.size()) {
      validity = reynolds_validity(r->surface(), r->solution(), r->conditions.prm.density, r->conditions.prm.viscosity, 0);
      const Decision applies = decide_reynolds_model(opts, validity, in_path);
      run.decide(applies.first, applies.second);
      if (r->rowless() > 0)
        run.decide("reynolds aperture", std::to_string(r->rowless()) + " fracture node(s) without a contact row (rim "
                   "nodes projected in part, prescribed normal displacement) take their neighbours' mean aperture");
    }
    // 5. Write the state (a failed step: its last iterate, under a name that says so).
    const std::string out_path = converged ? opts.output_path() : unconverged_path(opts.output_path());
    OutputFile& out = run.open(out_path);
    step.output(out.h5());
    if (reynolds) {
      if (out.h5().exists("/reynolds/mesh")) out.add_sidecar("/reynolds", "_reynolds");
      write_result(out.h5(), "model/reduced_reynolds", {validity.reduced_reynolds}, "1");
      write_result(out.h5(), "model/reynolds", {validity.reynolds}, "1");
      if (std::isfinite(validity.correlation_length))  // none for a constant aperture
        write_result(out.h5(), "model/correlation_length", {validity.correlation_length}, "m");
      write_result(out.h5(), "model/aperture_slope", {validity.slope}, "1");
    } else {
      out.add_sidecar("/fluid", "_fluid");
      write_result(out.h5(), "model/reynolds_estimate", {re.reynolds}, "1");
      write_result(out.h5(), "model/stokes_below", {opts.get_double("stokes-below")}, "1");
      write_result(out.h5(), "model/stokes", {prm.fluid && step.fluid_setup().prm.stokes ? 1.0 : 0.0}, "1");
      write_result(out.h5(), "model/rigid_displacement_ratio", {rigid_est.ratio}, "1");
      write_result(out.h5(), "model/rigid_below", {opts.get_double("rigid-below")}, "1");
    }
    write_result(out.h5(), "model/rigid", {prm.rigid ? 1.0 : 0.0}, "1");
    write_result(out.h5(), "model/contact_pairs", {double(step.solid_setup().pairs.size())}, "1");
    run.commit();
    if (!converged) throw SolverError(coupling_failure(step.history(), prm.max_iterations, out_path));
    // 6. One line: iterations, flow, contact.
    run.summary = fsi_step_summary(step, prm.fluid);
  });
}
