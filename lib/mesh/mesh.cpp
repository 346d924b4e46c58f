#include "mesh/mesh.hpp"

#include <stdexcept>

namespace fracfsi {

int nodes_per_cell(CellType t) {
  switch (t) {
    case CellType::Vertex: return 1;
    case CellType::Line: return 2;
    case CellType::Triangle: return 3;
    case CellType::Quadrilateral: return 4;
    case CellType::Tetrahedron: return 4;
    case CellType::Hexahedron: return 8;
  }
  return 0;
}

int cell_dim(CellType t) {
  switch (t) {
    case CellType::Vertex: return 0;
    case CellType::Line: return 1;
    case CellType::Triangle:
    case CellType::Quadrilateral: return 2;
    case CellType::Tetrahedron:
    case CellType::Hexahedron: return 3;
  }
  return -1;
}

const char* cell_type_name(CellType t) {
  switch (t) {
    case CellType::Vertex: return "vertex";
    case CellType::Line: return "line";
    case CellType::Triangle: return "triangle";
    case CellType::Quadrilateral: return "quadrilateral";
    case CellType::Tetrahedron: return "tetrahedron";
    case CellType::Hexahedron: return "hexahedron";
  }
  return "unknown";
}

bool cell_type_from_name(const std::string& s, CellType& t) {
  for (CellType c : {CellType::Vertex, CellType::Line, CellType::Triangle, CellType::Quadrilateral,
                     CellType::Tetrahedron, CellType::Hexahedron})
    if (s == cell_type_name(c)) {
      t = c;
      return true;
    }
  return false;
}

static Index total(const std::vector<CellBlock>& b) {
  Index n = 0;
  for (const auto& x : b) n += x.size();
  return n;
}

static std::pair<int, Index> locate(const std::vector<CellBlock>& b, Index id) {
  for (int k = 0; k < static_cast<int>(b.size()); ++k) {
    if (id < b[k].size()) return {k, id};
    id -= b[k].size();
  }
  throw std::out_of_range("mesh: entity id out of range");
}

Index Mesh::num_cells() const { return total(cells); }
Index Mesh::num_facets() const { return total(facets); }
std::pair<int, Index> Mesh::locate_cell(Index id) const { return locate(cells, id); }
std::pair<int, Index> Mesh::locate_facet(Index id) const { return locate(facets, id); }

const CellBlock& Mesh::cell_block() const {
  if (cells.size() != 1) throw std::runtime_error("mesh: expected a single cell type, found " +
                                                  std::to_string(cells.size()) + " cell blocks");
  return cells.front();
}

}  // namespace fracfsi
