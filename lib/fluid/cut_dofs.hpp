// Which fluid nodes carry unknowns under the cut coupling (docs/fluid.md "Cut cells"):
//   active    a node of a Fluid or Cut cell, or a master of an active hanging node (so that a hanging
//             node next to a Solid coarse cell keeps its interpolation);
//   isolated  an active node whose region (mesh/components: reached_from on the node graph of the
//             active cells) contains none of the seeds, the nodes of the inlet and outlet boundaries:
//             fluid enclosed by rock, where the pressure (and with Nitsche walls the whole flow) would
//             be undetermined. Its unknowns are pinned (v = 0, p = 0), never left singular.
// Inactive nodes are eliminated as constrained dofs (x = 0); they still occupy a row of the vectors
// and a diagonal entry of the matrix (not memory-free yet).
#pragma once

#include <vector>

#include "mesh/mesh.hpp"
#include "transfer/cut_cells.hpp"

namespace fracfsi {

struct CutDofs {
  std::vector<char> active, isolated;  // per fluid node
  Index num_active = 0, num_isolated = 0;
  Index isolated_regions = 0;          // connected components of isolated nodes
};

CutDofs cut_dofs(const Mesh& mesh, const std::vector<CutState>& state, const std::vector<Index>& seeds);

}  // namespace fracfsi
