#include "transfer/refine_indicator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "base/error.hpp"
#include "base/memory_limit.hpp"
#include "base/resources.hpp"
#include "mesh/face_neighbors.hpp"
#include "mesh/refine.hpp"
#include "transfer/transfer.hpp"

namespace fracfsi {

namespace {

using Clock = std::chrono::steady_clock;

// Round-off allowance of the comparison indicator < threshold: a node fully inside the solid has
// coverage 1 up to a few ulps, which must not count as "below 1".
constexpr double kTol = 1e-12;

}  // namespace

Eigen::VectorXd refinement_indicator(const Mesh& solid, const Mesh& fluid, RefineIndicator which,
                                     const std::string& solid_region) {
  TransferOptions to;
  to.multiplier = Multiplier::Dual;
  to.src_region = solid_region;
  const TransferOperator op = assemble_volume_transfer(solid, fluid, to);
  if (which == RefineIndicator::Coverage) return op.coverage;
  return op.apply(Eigen::MatrixXd::Ones(solid.num_points(), 1)).col(0);
}

std::vector<char> cut_refine_flags(const Mesh& solid, const Mesh& fluid, int wall_layers, CutCells* cells) {
  CutOptions co;
  co.ghost_faces = false;
  CutCells cc = compute_cut_cells(fluid, solid, co);
  const size_t n = cc.state.size();
  std::vector<char> flags(n, 0);
  for (size_t c = 0; c < n; ++c) flags[c] = cc.state[c] == CutState::Cut || (wall_layers < 0 && cc.state[c] == CutState::Fluid);
  if (wall_layers > 0) {
    // Grow the wall cells by face layers through the fluid (hanging faces included).
    const std::vector<FaceNeighbor> faces = face_neighbors(fluid);
    for (int layer = 0; layer < wall_layers; ++layer) {
      std::vector<char> next = flags;
      for (const FaceNeighbor& f : faces)
        for (int s = 0; s < 2; ++s) {
          const size_t a = size_t(f.cell[s]), b = size_t(f.cell[1 - s]);
          if (flags[a] && !flags[b] && cc.state[b] == CutState::Fluid) next[b] = 1;
        }
      flags.swap(next);
    }
  }
  if (cells) *cells = std::move(cc);
  return flags;
}

double shortest_cell_edge(const Mesh& m) {
  double h = std::numeric_limits<double>::infinity();
  for (const auto& b : m.cells) {
    if (b.type != CellType::Quadrilateral && b.type != CellType::Hexahedron) continue;
    const int n = nodes_per_cell(b.type);
    const int dim = cell_dim(b.type);
    // Edges of the reference box: corners differing in one bit (gmsh order).
    static const int kCorner[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                      {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    for (Index e = 0; e < b.size(); ++e)
      for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) {
          int diff = 0;
          for (int a = 0; a < dim; ++a) diff += kCorner[i][a] != kCorner[j][a];
          if (diff != 1) continue;
          h = std::min(h, (m.points.row(b.conn(e, i)) - m.points.row(b.conn(e, j))).norm());
        }
  }
  return h;
}

IndicatorRefineResult refine_by_indicator(const Mesh& fluid, const Mesh& solid, const IndicatorRefineOptions& opt,
                                          const std::function<void(const std::string&)>& log,
                                          const std::string& fluid_source) {
  if (opt.levels < 0 || opt.levels > RefinementForest::kMaxLevel)
    throw UsageError("option '--levels': must lie in [0, " + std::to_string(RefinementForest::kMaxLevel) + "]");
  if (solid.dim != fluid.dim)
    throw InputError("the solid mesh is " + std::to_string(solid.dim) + "D, the fluid mesh " +
                     std::to_string(fluid.dim) + "D");
  const bool cut = opt.indicator == RefineIndicator::Cut;
  if (cut && !opt.solid_region.empty())
    throw UsageError("option '--solid-region' does not go with --indicator cut (the cut is against the whole solid)");
  IndicatorRefineResult res;
  RefinementForest forest(fluid, fluid_source);
  res.coarse_nodes = fluid.num_points();
  auto say = [&](const std::string& s) {
    if (log) log(s);
  };

  Mesh current = forest.mesh();  // the coarse mesh, its blocks joined in cell-id order
  for (int pass = 0; pass < opt.levels; ++pass) {
    // 1. The indicator on the current mesh (Cut: the flags themselves).
    auto t0 = Clock::now();
    std::vector<char> cut_flags;
    Eigen::VectorXd ind;
    if (cut) cut_flags = cut_refine_flags(solid, current, opt.wall_layers);
    else ind = refinement_indicator(solid, current, opt.indicator, opt.solid_region);
    res.seconds_indicator += seconds_since(t0);
    // 2. Flag the leaves below the finest level with a node below the threshold (Cut: flagged by the cut).
    t0 = Clock::now();
    const CellBlock& cells = current.cell_block();
    std::vector<char> flags(size_t(forest.num_leaves()), 0);
    Index flagged = 0;
    for (Index c = 0; c < cells.size(); ++c) {
      if (forest.leaves()[size_t(c)].level >= opt.levels) continue;
      if (cut) flags[size_t(c)] = cut_flags[size_t(c)];
      for (Index a = 0; !cut && a < cells.conn.cols() && !flags[size_t(c)]; ++a)
        if (ind(cells.conn(c, a)) < opt.threshold - kTol) flags[size_t(c)] = 1;
      flagged += flags[size_t(c)];
    }
    if (flagged == 0) {
      res.stopped_early = true;
      res.seconds_refine += seconds_since(t0);
      say("pass " + std::to_string(pass + 1) + (cut ? ": no cell carries wall or fluid near it; stopping"
                                                    : ": no cell has a node with indicator < " +
                                                          std::to_string(opt.threshold) + "; stopping"));
      break;
    }
    // 3. The memory of the remaining passes, estimated before splitting: the flagged cells grow at
    //    least like an interface, 2^(dim-1) per level (a flagged volume grows faster), at about
    //    128 + 8 * 2^dim bytes per leaf (the forest, the mesh, the indicator) - a lower bound.
    {
      const int remaining = opt.levels - pass;
      const double growth = std::max(std::pow(2.0, (fluid.dim - 1) * remaining), double((1 << fluid.dim) - 1));
      const double leaves = double(forest.num_leaves()) + double(flagged) * growth;
      require_memory(leaves * (128 + 8 * (1 << fluid.dim)),
                     "refinement to --levels " + std::to_string(opt.levels) + " (pass " + std::to_string(pass + 1) +
                         ": " + std::to_string(flagged) + " cells flagged, at least " + std::to_string(Index(leaves)) +
                         " cells expected)",
                     "give fewer --levels or raise --max-memory");
    }
    // 4. Split, balance, rebuild the mesh.
    forest.refine(flags);
    const Index balanced = forest.balance();
    current = forest.mesh();
    res.seconds_refine += seconds_since(t0);
    res.flagged.push_back(flagged);
    res.balanced.push_back(balanced);
    res.nodes.push_back(current.num_points());
    say("pass " + std::to_string(pass + 1) + ": split " + std::to_string(flagged) + " cells by the indicator and " +
        std::to_string(balanced) + " for 2:1 balance -> " + std::to_string(forest.num_leaves()) + " cells, " +
        std::to_string(current.num_points()) + " nodes, " + std::to_string(current.constraints.size()) +
        " hanging");
  }
  // 5. The indicator of the final mesh (Cut: its cell states and fluid fractions).
  auto t0 = Clock::now();
  if (cut) {
    CutCells cc;
    cut_refine_flags(solid, current, 0, &cc);
    res.fluid_fraction = cc.fluid_fraction;
    for (CutState st : cc.state) res.cut_state.push_back(int(st));
  } else {
    res.indicator = refinement_indicator(solid, current, opt.indicator, opt.solid_region);
  }
  res.seconds_indicator += seconds_since(t0);
  res.level.reserve(size_t(forest.num_leaves()));
  for (const auto& lf : forest.leaves()) res.level.push_back(lf.level);
  res.cells_per_level = forest.cells_per_level();
  res.finest_level = forest.finest_level();
  res.uniform_nodes = forest.uniform_node_count(res.finest_level);
  res.finest_width = shortest_cell_edge(current);
  res.mesh = std::move(current);
  return res;
}

}  // namespace fracfsi
