// solve-reynolds: the Reynolds equation (local cubic law) div(a^3/(12 mu) grad p) = 0 on a fracture's
// aperture field, P1 on its triangles; contact (a <= A_MIN) impermeable, enclosed islands dropped.
// The reduced flow model of issue 20 (docs/reynolds.md).
//   synth-fracture --size 0.1,0.1 --grid 256,256 -o fracture.h5
//   solve-reynolds fracture.h5 -o flow.h5 --pressure xmin=1 --pressure xmax=0 --no-slip ymin,ymax
#include "app/model_decisions.hpp"
#include "app/reynolds_options.hpp"
#include "app/side_names.hpp"
#include "app/tool.hpp"
#include "io/operator_io.hpp"
#include "io/output_file.hpp"
#include "reynolds/aperture_field.hpp"
#include "reynolds/benchmark_network.hpp"
#include "reynolds/closure_field.hpp"
#include "reynolds/hydraulic_aperture.hpp"
#include "reynolds/reynolds_output.hpp"
#include "reynolds/reynolds_solver.hpp"
#include "reynolds/reynolds_validity.hpp"
#include "reynolds/rough3_network.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace fracfsi;

int main(int argc, char** argv) {
  Options opts("solve-reynolds", "APERTURE.h5 -o OUT.h5 --pressure NAME=P ... [options]",
               "Steady flow in a fracture by the Reynolds equation (local cubic law), div(a^3/(12 mu) grad p) = 0,\n"
               "P1 finite elements on the triangles of the aperture grid (quadrilaterals split). Nodes with\n"
               "a <= A_MIN are contact: their triangles are impermeable; open islands enclosed by contact carry no\n"
               "flow and leave the system. Boundaries without --pressure are no-flow. OUT holds the triangle mesh,\n"
               "the point fields pressure, aperture, active and the cell fields flux (q = -a^3/(12 mu) grad p,\n"
               "m^2/s), transmissivity, open.");
  opts.positionals("APERTURE.h5", "a synth-fracture output (2D grid with the point field aperture, m), or a\n"
                   "      solve-contact output / fsi-step state (3D: the point field gap on each --contact pair's non-mortar\n"
                   "      boundary, in the deformed configuration); with --scene rough3: main [upper [lower]] grids; none with\n"
                   "      --scene benchmark2d|benchmark3d (the scene's channels)", 0, 3);
  opts.output(true);
  declare_reynolds_options(opts);
  declare_reynolds_model_options(opts);
  opts.epilog("Results: /results/flow_rate/<boundary> (outward positive, m^3/s), and with two pressure boundaries\n"
              "/results/hydraulic_aperture (a_h^3 = 12 mu Q L / (dp W)), transmissivity, flow; contact_fraction,\n"
              "unknowns, islands, island_nodes, flow_imbalance, residual. Axis sides xmin, xmax, ymin, ymax (zmin,\n"
              "zmax) name the surface's edges on its bounding box (docs/cli.md); a contact surface's whole edge is\n"
              "<NONMORTAR>_rim. Benchmark scenes: /results/channel_flow/{main,upper,lower} (along each channel towards\n"
              "the outlet; benchmark2d per unit depth, m^2/s), boundaries inlet, outlet, front, back.");
  return run_tool(argc, argv, opts, [&](Run& run) {
    // 0. The output, checked before any work.
    run.output();
    // 1. The aperture field on its surface triangles: synth-fracture's grid (route a), the deformed
    //    gap of a contact state's non-mortar surfaces (route b), or a scene's network of planes.
    std::string route;
    Rough3NetworkParams scene;
    BenchmarkNetworkParams bench;
    const bool rough3 = rough3_network_from_options(opts, scene), benchmark = benchmark_network_from_options(opts, bench);
    if (benchmark && !opts.inputs().empty())
      throw UsageError("--scene " + opts.get("scene") + " takes no input file (the scene's channels are built)");
    if (!benchmark && opts.inputs().empty()) throw UsageError("missing input APERTURE.h5");
    const std::string path = benchmark ? opts.get("scene") : run.input(opts.inputs()[0]);
    FractureSurface surface;
    std::vector<NetworkChannel> channels;
    if (benchmark) {  // the scene's three channels of constant aperture
      if (opts.has("closure") || opts.has("contact"))
        throw UsageError("options '--closure' and '--contact' do not apply to --scene " + path);
      BenchmarkNetwork net = benchmark_network(bench);
      surface = std::move(net.surface);
      channels = std::move(net.channels);
      char b[256];
      std::snprintf(b, sizeof b, "%s network: main channel and both branches, constant aperture %g m, joined at x = %g m%s",
                    path.c_str(), bench.aperture, bench.x_intersection,
                    bench.dim == 2 ? "; the 1D channels extruded over the unit depth 1 m (one element across)" : "");
      route = b;
    } else if (rough3) {  // the three planes of the rough3 scene  // the three planes of the rough3 scene
      std::vector<rough::Heightfield> grids;
      for (const auto& in : opts.inputs()) grids.push_back(read_aperture_heightfield(run.input(in)));
      while (grids.size() < 3) grids.push_back(grids.front());
      surface = rough3_network(scene, grids);
      route = "rough3 network: main, upper and lower branch planes from the aperture grids, joined at x = XI";
    } else {
      if (opts.inputs().size() != 1) throw UsageError("several inputs need --scene rough3");
      surface = read_fracture_surface(path, opts.has("closure") ? std::vector<std::string>{} : opts.get_all("contact"),
                                      &route);
    }
    // 1b. The closure of a contact solve superposed on the grid apertures (one --contact pair a plane).
    if (opts.has("closure") != opts.has("closure-reference"))
      throw UsageError("options '--closure' and '--closure-reference' go together");
    if (opts.has("closure")) {
      const auto pairs = opts.get_all("contact");
      const int planes = surface.plane.empty() ? 1 : *std::max_element(surface.plane.begin(), surface.plane.end()) + 1;
      if (int(pairs.size()) != planes)
        throw UsageError("option '--closure': needs one --contact pair per fracture plane (" + std::to_string(planes) +
                         ", in the order main, upper, lower), got " + std::to_string(pairs.size()));
      superpose_closure(surface, read_closure(run.input(opts.get("closure")), run.input(opts.get("closure-reference")), pairs));
      route += "; minus the closure of " + opts.get("closure") + " from " + opts.get("closure-reference");
    }
    add_axis_sides(surface.mesh, opts);
    // 2. Viscosity, boundary conditions, contact aperture, linear solver.
    const ReynoldsSetup setup = reynolds_setup_from_options(opts, surface.mesh, path);
    run.decide("aperture", route);
    run.decide("flow model", "Reynolds equation (local cubic law), P1 on the surface triangles");
    // 3. Solve.
    const ReynoldsSolution sol = solve_reynolds(surface, setup.prm, setup.bc, path);
    char note[256];
    std::snprintf(note, sizeof note, "%.3g%% of the nodes with a <= %g m impermeable; %lld open node(s) cut off by contact dropped "
                  "(%lld enclosed island(s))",
                  100 * sol.contact_fraction, setup.prm.contact_aperture, (long long)sol.island_nodes,
                  (long long)sol.islands);
    run.decide("contact", note);
    const HydraulicAperture h = hydraulic_aperture(surface, setup.prm, setup.bc, sol);
    // 3b. Does the local cubic law hold (docs/scene-file.md "Model decisions")? lambda: the grids'
    //     mismatch length, else from the field; refused (exit 2) outside unless --flow reynolds.
    const double lambda = surface.mesh.dim == 2 || rough3 ? read_mismatch_length(path) : 0;
    ReynoldsValidity validity = reynolds_validity(surface, sol, setup.prm.density, setup.prm.viscosity, lambda);
    if (lambda > 0 && validity.length_source == "given") validity.length_source = "synth-fracture's mismatch length";
    const Decision applies = decide_reynolds_model(opts, validity, path);
    run.decide(applies.first, applies.second);
    // 4. Output.
    OutputFile& out = run.open(opts.output_path());
    write_reynolds_output(out.h5(), surface, sol, h);
    write_result(out.h5(), "model/reduced_reynolds", {validity.reduced_reynolds}, "1");
    write_result(out.h5(), "model/reynolds", {validity.reynolds}, "1");
    if (std::isfinite(validity.correlation_length))  // none for a constant aperture
      write_result(out.h5(), "model/correlation_length", {validity.correlation_length}, "m");
    write_result(out.h5(), "model/aperture_slope", {validity.slope}, "1");
    std::string channel_note;
    for (const auto& c : channels) {
      const double q = channel_flow_rate(surface, sol, c);
      write_result(out.h5(), "channel_flow/" + c.name, {q}, c.unit_depth > 0 ? "m^2/s" : "m^3/s");
      char b[64];
      std::snprintf(b, sizeof b, "%s%s %.5g", channel_note.empty() ? "; channels " : ", ", c.name.c_str(), q);
      channel_note += b;
    }
    run.commit();
    char buf[512];
    if (h.defined)
      std::snprintf(buf, sizeof buf, "wrote %s: %lld unknowns, Q %.4g m^3/s %s->%s, a_h %.4g m, contact %.3g%%, "
                    "imbalance %.1e, residual %.1e (solve %.3g s)", opts.output_path().c_str(),
                    (long long)sol.unknowns, h.flow, h.inlet.c_str(), h.outlet.c_str(), h.aperture,
                    100 * sol.contact_fraction, sol.imbalance, sol.solve.residual,
                    sol.solve.setup_seconds + sol.solve.seconds);
    else
      std::snprintf(buf, sizeof buf, "wrote %s: %lld unknowns, contact %.3g%%, imbalance %.1e, residual %.1e "
                    "(solve %.3g s)", opts.output_path().c_str(), (long long)sol.unknowns,
                    100 * sol.contact_fraction, sol.imbalance, sol.solve.residual,
                    sol.solve.setup_seconds + sol.solve.seconds);
    run.summary = buf + channel_note;
  });
}
