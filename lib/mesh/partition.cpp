#include "mesh/partition.hpp"

#include <metis.h>

#include <limits>
#include <stdexcept>

#include "base/error.hpp"

namespace fracfsi {

MeshPartition partition_mesh(const Mesh& mesh, int parts) {
  if (parts < 1) throw std::invalid_argument("partition_mesh: parts must be >= 1");
  MeshPartition p;
  p.parts = parts;
  const Index nc = mesh.num_cells(), nn = mesh.num_points();
  p.cell_part.assign(size_t(nc), 0);
  p.node_part.assign(size_t(nn), 0);
  if (parts > 1 && nc > 0) {
    if (nn > std::numeric_limits<idx_t>::max() / 2) throw InputError("mesh too large for 32-bit METIS indices");
    std::vector<idx_t> eptr(1, 0), eind;
    for (const CellBlock& b : mesh.cells)
      for (Index r = 0; r < b.size(); ++r) {
        for (Index a = 0; a < b.conn.cols(); ++a) eind.push_back(idx_t(b.conn(r, a)));
        eptr.push_back(idx_t(eind.size()));
      }
    idx_t ne = idx_t(nc), nv = idx_t(nn), np = parts, objval = 0;
    idx_t options[METIS_NOPTIONS];
    METIS_SetDefaultOptions(options);
    options[METIS_OPTION_NUMBERING] = 0;
    std::vector<idx_t> epart(static_cast<size_t>(nc)), npart(static_cast<size_t>(nn));
    const int st = METIS_PartMeshNodal(&ne, &nv, eptr.data(), eind.data(), nullptr, nullptr, &np, nullptr, options,
                                       &objval, epart.data(), npart.data());
    if (st != METIS_OK) throw InputError("METIS_PartMeshNodal failed (status " + std::to_string(st) + ")");
    for (Index i = 0; i < nc; ++i) p.cell_part[size_t(i)] = int(epart[size_t(i)]);
    for (Index i = 0; i < nn; ++i) p.node_part[size_t(i)] = int(npart[size_t(i)]);
  }
  p.cells_per_part.assign(size_t(parts), 0);
  p.nodes_per_part.assign(size_t(parts), 0);
  for (int c : p.cell_part) ++p.cells_per_part[size_t(c)];
  for (int c : p.node_part) ++p.nodes_per_part[size_t(c)];
  Index id = 0;
  for (const CellBlock& b : mesh.cells)
    for (Index r = 0; r < b.size(); ++r, ++id)
      for (Index a = 0; a < b.conn.cols(); ++a)
        if (p.node_part[size_t(b.conn(r, a))] != p.cell_part[size_t(id)]) {
          ++p.cut_cells;
          break;
        }
  return p;
}

std::string MeshPartition::describe() const {
  std::string cells, nodes;
  for (int i = 0; i < parts; ++i) {
    cells += (i ? "/" : "") + std::to_string(cells_per_part[size_t(i)]);
    nodes += (i ? "/" : "") + std::to_string(nodes_per_part[size_t(i)]);
  }
  return std::string(parts > 1 ? "METIS_PartMeshNodal, " : "") + std::to_string(parts) + " part" +
         (parts > 1 ? "s" : "") + ": cells " + cells + ", nodes " + nodes + ", " + std::to_string(cut_cells) +
         " cells on part boundaries";
}

}  // namespace fracfsi
