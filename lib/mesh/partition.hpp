// Partition of a mesh's volume cells and nodes into parts (MPI ranks, docs/scale.md), computed
// identically on every rank from the replicated mesh: METIS_PartMeshNodal (Karypis & Kumar, SIAM J.
// Sci. Comput. 20, 1998) on the nodal graph; one part is the trivial partition.
#pragma once

#include <string>
#include <vector>

#include "mesh/mesh.hpp"

namespace fracfsi {

struct MeshPartition {
  int parts = 1;
  std::vector<int> cell_part;  // part of each volume cell, by global cell id
  std::vector<int> node_part;  // part of each node
  std::vector<Index> cells_per_part, nodes_per_part;
  Index cut_cells = 0;  // cells with a node owned by another part
  std::string describe() const;
};

// Throws std::invalid_argument for parts < 1; InputError when METIS fails.
MeshPartition partition_mesh(const Mesh& mesh, int parts);

}  // namespace fracfsi
