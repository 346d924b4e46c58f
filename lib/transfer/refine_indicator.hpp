// Selective refinement of the fluid mesh by the projected solid indicator (paper, Sec. "Benchmark
// problems"; refine-by-indicator, docs/refinement.md): the indicator of the solid is transferred
// to the fluid mesh (lib/transfer), every cell with a node whose indicator is below the threshold
// (void, fracture and its boundary) is split 1 -> 2^dim, the forest is 2:1 balanced, and this is
// repeated on the refined mesh, level after level.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "mesh/mesh.hpp"
#include "transfer/cut_cells.hpp"

namespace fracfsi {

enum class RefineIndicator {
  Coverage,  // int_overlap phi_k / int phi_k in [0, 1], monotone in the overlap (default)
  Dual,      // T 1 of eq_indicator with dual multipliers (may leave [0, 1] on partly covered nodes)
  Cut        // the exact cut (transfer/cut_cells): cells that carry wall and fluid cells near them,
             // never a cell inside the rock (issue 19, docs/refinement.md "The cut indicator")
};

struct IndicatorRefineOptions {
  int levels = 1;             // refinement levels below the coarse cells
  double threshold = 0.9;     // refine cells with a node whose indicator < threshold
  RefineIndicator indicator = RefineIndicator::Coverage;
  std::string solid_region;   // restrict the solid to a region (empty: all cells)
  int wall_layers = -1;       // Cut: fluid cells within this many face layers of a wall cell (-1: all fluid)
};

struct IndicatorRefineResult {
  Mesh mesh;                           // refined, with hanging-node constraints
  Eigen::VectorXd indicator;           // on the nodes of `mesh` (Coverage, Dual; empty for Cut)
  std::vector<double> fluid_fraction;  // Cut: per cell of `mesh`, |F_K| / |K|
  std::vector<int> cut_state;          // Cut: per cell of `mesh`, CutState (0 fluid, 1 cut, 2 solid)
  std::vector<int> level;              // per cell of `mesh`
  std::vector<Index> cells_per_level;  // leaf count per level (index = level)
  std::vector<Index> flagged, balanced, nodes;  // per pass: cells split by the indicator / by balance,
                                                // nodes after the pass
  Index coarse_nodes = 0, uniform_nodes = 0;    // uniform: every coarse cell refined to finest_level
  int finest_level = 0;
  double finest_width = 0;             // shortest cell edge of the refined mesh, m
  double seconds_indicator = 0, seconds_refine = 0;
  bool stopped_early = false;          // a pass found nothing below the threshold
};

// The refinement indicator of `solid` on the nodes of `fluid` (fluid may have hanging nodes; each
// cell contributes with its own Q1 basis).
Eigen::VectorXd refinement_indicator(const Mesh& solid, const Mesh& fluid, RefineIndicator which,
                                     const std::string& solid_region = "");

IndicatorRefineResult refine_by_indicator(const Mesh& fluid, const Mesh& solid, const IndicatorRefineOptions& opt,
                                          const std::function<void(const std::string&)>& log = {},
                                          const std::string& fluid_source = "fluid mesh");

// The cells of `fluid` the Cut indicator splits: every cell that carries wall (CutState::Cut) and
// every Fluid cell within `wall_layers` face layers of one (all Fluid cells when < 0); never a Solid
// cell. With `cells`, the cut data it was computed from.
std::vector<char> cut_refine_flags(const Mesh& solid, const Mesh& fluid, int wall_layers, CutCells* cells = nullptr);

// Shortest edge over the cells of a quad/hex mesh, m.
double shortest_cell_edge(const Mesh& m);

}  // namespace fracfsi
