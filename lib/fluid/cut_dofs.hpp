// Which fluid nodes carry unknowns under the cut coupling (docs/fluid.md "Cut cells"):
//   active    a node of a Fluid or Cut cell, or a master of an active hanging node (so that a hanging
//             node next to a Solid coarse cell keeps its interpolation);
//   isolated  an active node whose region (mesh/components: reached_from on the node graph of the
//             active cells) contains none of the seeds, the nodes of the inlet and outlet boundaries:
//             fluid enclosed by rock, where the pressure (and with Nitsche walls the whole flow) would
//             be undetermined. Its unknowns are pinned (v = 0, p = 0), never left singular.
// The unknowns (compact numbering, dof = index * (d + 1) + comp): a node that is active and not
// isolated, or an active hanging node with at least one master that has unknowns. Every other node
// carries none (no row, no pattern entry, value 0); a hanging node's line drops its masters without
// unknowns (their value is 0). Only masters of active hanging nodes are activated above, so a dropped
// master is an isolated one.
#pragma once

#include <vector>

#include "mesh/mesh.hpp"
#include "transfer/cut_cells.hpp"

namespace fracfsi {

struct CutDofs {
  std::vector<char> active, isolated;  // per fluid node
  Index num_active = 0, num_isolated = 0;
  Index isolated_regions = 0;          // connected components of isolated nodes
  std::vector<Index> index;            // per fluid node: its index in the compact numbering, -1: none
  Index num_unknown_nodes = 0;         // nodes with unknowns (the system has (d + 1) times as many rows)
};

CutDofs cut_dofs(const Mesh& mesh, const std::vector<CutState>& state, const std::vector<Index>& seeds);

}  // namespace fracfsi
