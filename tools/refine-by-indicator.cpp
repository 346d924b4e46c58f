// refine-by-indicator: selective refinement of a quad/hex fluid mesh where the projected solid
// indicator is below a threshold (paper, Sec. "Benchmark problems"), with 2:1 balance and
// hanging-node constraints. docs/refinement.md.
//   box-mesh --size 0.01,0.005 --cells 40,20 -o coarse.h5
//   refine-by-indicator coarse.h5 solid.h5 -o fluid.h5 --levels 4 --refine-threshold 0.99
#include <cmath>
#include <sstream>

#include "app/tool.hpp"
#include "io/mesh_io.hpp"
#include "io/operator_io.hpp"
#include "io/output_file.hpp"
#include "transfer/refine_indicator.hpp"

using namespace fracfsi;

namespace {

std::string num(double x, int digits = 4) {
  std::ostringstream s;
  s.precision(digits);
  s << x;
  return s.str();
}

}  // namespace

int main(int argc, char** argv) {
  Options opts("refine-by-indicator", "FLUID SOLID -o REFINED.h5 --levels N --refine-threshold T [options]",
               "Refines a quadrilateral/hexahedral fluid mesh (box-mesh, or any conforming quad/hex mesh) where\n"
               "the solid does not cover it: the indicator of SOLID is transferred to the fluid nodes (volume\n"
               "transfer, docs/transfer.md), every cell with a node whose indicator is below T (the void, the\n"
               "fracture and its boundary) is split 1->4 (2D) / 1->8 (3D), the mesh is 2:1 balanced across faces\n"
               "and edges, and this repeats on the refined mesh N times. REFINED holds the refined mesh (regions\n"
               "and named boundaries carried over), its hanging-node constraints (/mesh/constraints), the point\n"
               "field `coverage` (--indicator coverage) or `indicator` (T.1, --indicator dual), the cell field\n"
               "`level` and /results/refine/*. --indicator cut refines by the exact cut instead (transfer/cut_cells):\n"
               "the cells that carry wall and the fluid cells within --wall-layers of them, never a cell inside the\n"
               "rock; REFINED then holds the cell fields `cut_state` (0 fluid, 1 cut, 2 solid) and `fluid_fraction`.");
  // (--indicator cut: cells that carry wall and fluid cells near them, never rock; no threshold)
  opts.positionals("FLUID SOLID", "the coarse fluid mesh and the solid mesh (.h5 or .msh)", 2, 2);
  opts.output(true);
  opts.option("levels", "N", "refinement levels below the coarse cells (required)");
  opts.option("refine-threshold", "T", "refine cells with a node whose indicator < T, 0 < T <= 1 (required but with\n"
              "      --indicator cut; 0.99\n"
              "      catches every node whose support reaches into the void, 0.5 misses cells on the walls)");
  opts.option("solid-region", "NAME", "restrict the solid to a region");
  opts.option("indicator", "coverage|dual|cut", "coverage: int_overlap phi_k / int phi_k in [0,1]; dual: T.1 of "
              "eq_indicator; cut: the exact cut (for --coupling cut)", "coverage");
  opts.option("wall-layers", "N|all", "--indicator cut: also refine the fluid cells within N face layers of a wall "
              "cell (all: every fluid cell)", "all");
  opts.alias("indicator-threshold", "refine-threshold");
  opts.epilog("Choice of indicator and threshold, balance and constraints: docs/refinement.md.");
  return run_tool(argc, argv, opts, [&](Run& run) {
    run.output();  // checked before any work
    // 1. Options.
    if (!opts.has("levels")) throw UsageError("need --levels N");
    const std::string which = opts.get("indicator");
    if (which != "coverage" && which != "dual" && which != "cut")
      throw UsageError("option '--indicator': expected coverage, dual or cut, got '" + which + "'");
    const bool cut = which == "cut";
    if (!cut && !opts.has("refine-threshold")) throw UsageError("need --refine-threshold T");
    if (cut && opts.has("refine-threshold")) throw UsageError("option '--refine-threshold' does not go with --indicator cut");
    if (!cut && opts.has("wall-layers")) throw UsageError("option '--wall-layers' needs --indicator cut");
    IndicatorRefineOptions ro;
    const long levels = opts.get_int("levels");
    if (levels < 0 || levels > 20) throw UsageError("option '--levels': must lie in [0, 20], got " + std::to_string(levels));
    ro.levels = int(levels);
    ro.indicator = cut ? RefineIndicator::Cut : which == "dual" ? RefineIndicator::Dual : RefineIndicator::Coverage;
    if (!cut) {
      ro.threshold = opts.get_double("refine-threshold");
      if (!(ro.threshold > 0 && ro.threshold <= 1))
        throw UsageError("option '--refine-threshold': must lie in (0, 1], got " + opts.get("refine-threshold"));
    } else if (opts.get("wall-layers") != "all") {
      const long n = opts.get_int("wall-layers");
      if (n < 0 || n > 1000) throw UsageError("option '--wall-layers': must be all or lie in [0, 1000], got " + opts.get("wall-layers"));
      ro.wall_layers = int(n);
    }
    ro.solid_region = opts.get("solid-region");
    run.decide("refinement indicator",
               cut ? "cut: the exact cell-solid intersection (transfer/cut_cells), for --coupling cut"
               : which == "dual" ? "dual: T.1 of eq_indicator (may leave [0,1] on partly covered nodes)"
                                 : "coverage: int_overlap phi_k / int phi_k, monotone in [0,1], 1 exactly where the solid covers "
                                   "the node's support");
    run.decide("refinement rule", (cut ? "split the cells that carry wall and " +
                                             (ro.wall_layers < 0 ? std::string("every fluid cell")
                                                                 : "the fluid cells within " + std::to_string(ro.wall_layers) +
                                                                       " face layers of them") +
                                             ", never a cell inside the rock"
                                       : "split cells having a node with indicator < " + num(ro.threshold)) +
                                      ", isotropic, 2:1 balance across faces and edges, hanging nodes constrained");

    // 2. Read the meshes.
    const std::string fluid_path = run.input(opts.inputs()[0]), solid_path = run.input(opts.inputs()[1]);
    const Mesh fluid = read_mesh(fluid_path), solid = read_mesh(solid_path);
    if (!ro.solid_region.empty()) region_cells(solid, ro.solid_region, solid_path);

    // 3. Refine level after level, re-evaluating the indicator each time.
    const IndicatorRefineResult res =
        refine_by_indicator(fluid, solid, ro, [&](const std::string& s) { run.log(s); }, fluid_path);
    if (res.stopped_early) run.decide("levels", "stopped after " + std::to_string(res.flagged.size()) +
                                                    " of " + std::to_string(ro.levels) + " passes: nothing left below the threshold");

    // 4. Write the refined mesh, its fields and the report.
    OutputFile& out = run.open(opts.output_path());
    write_mesh(out.h5(), res.mesh);
    // `coverage` or, as in assemble-transfer, `indicator` = T.1; the coverage is also written as
    // `indicator`, its old name, for one release (docs/hdf5-layout.md).
    if (ro.indicator == RefineIndicator::Coverage) write_field(out.h5(), Field{"coverage", Location::Point, "1", res.indicator});
    if (!cut) write_field(out.h5(), Field{"indicator", Location::Point, "1", res.indicator});
    if (cut) {
      Field st{"cut_state", Location::Cell, "1", {}}, fr{"fluid_fraction", Location::Cell, "1", {}};
      st.values.resize(Index(res.cut_state.size()), 1);
      fr.values.resize(Index(res.cut_state.size()), 1);
      for (size_t c = 0; c < res.cut_state.size(); ++c) st.values(Index(c), 0) = res.cut_state[c], fr.values(Index(c), 0) = res.fluid_fraction[c];
      write_field(out.h5(), st);
      write_field(out.h5(), fr);
    }
    Field lev{"level", Location::Cell, "1", {}};
    lev.values.resize(Index(res.level.size()), 1);
    for (size_t c = 0; c < res.level.size(); ++c) lev.values(Index(c), 0) = res.level[c];
    write_field(out.h5(), lev);
    const double nodes = double(res.mesh.num_points()), uniform = double(res.uniform_nodes);
    std::vector<double> per_level(res.cells_per_level.begin(), res.cells_per_level.end());
    write_result(out.h5(), "refine/nodes", {nodes}, "1");
    write_result(out.h5(), "refine/coarse_nodes", {double(res.coarse_nodes)}, "1");
    write_result(out.h5(), "refine/uniform_nodes", {uniform}, "1");
    write_result(out.h5(), "refine/node_ratio", {uniform / nodes}, "1");
    write_result(out.h5(), "refine/cells_per_level", per_level, "1");
    write_result(out.h5(), "refine/hanging_nodes", {double(res.mesh.constraints.size())}, "1");
    write_result(out.h5(), "refine/finest_level", {double(res.finest_level)}, "1");
    write_result(out.h5(), "refine/finest_width", {res.finest_width}, "m");
    if (!cut) write_result(out.h5(), "refine/threshold", {ro.threshold}, "1");
    write_result(out.h5(), "refine/cells_split_by_indicator", std::vector<double>(res.flagged.begin(), res.flagged.end()), "1");
    write_result(out.h5(), "refine/cells_split_by_balance", std::vector<double>(res.balanced.begin(), res.balanced.end()), "1");
    write_result(out.h5(), "refine/nodes_per_pass", std::vector<double>(res.nodes.begin(), res.nodes.end()), "1");
    write_result(out.h5(), "refine/seconds_indicator", {res.seconds_indicator}, "s");
    write_result(out.h5(), "refine/seconds_refine", {res.seconds_refine}, "s");
    run.commit();

    std::string cpl;
    for (size_t l = 0; l < res.cells_per_level.size(); ++l) cpl += (l ? "/" : "") + std::to_string(res.cells_per_level[l]);
    run.summary = "wrote " + opts.output_path() + ": " + std::to_string(res.mesh.num_points()) + " nodes vs " +
                  std::to_string(res.uniform_nodes) + " uniform at h = " + num(res.finest_width) + " m (ratio " +
                  num(uniform / nodes, 3) + "), cells per level " + cpl + ", " +
                  std::to_string(res.mesh.constraints.size()) + " hanging nodes; indicator " + num(res.seconds_indicator, 3) +
                  " s, refinement " + num(res.seconds_refine, 3) + " s";
  });
}
