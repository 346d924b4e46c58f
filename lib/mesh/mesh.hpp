// The in-memory mesh of fracfsi: points, cell blocks by type, facet blocks,
// named regions (cell sets) and named boundaries (facet sets).
// Layout on disk: docs/hdf5-layout.md (/mesh/...).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace fracfsi {

using Index = std::int64_t;

enum class CellType { Vertex, Line, Triangle, Quadrilateral, Tetrahedron, Hexahedron };

// Number of nodes, topological dimension and file name of a cell type.
int nodes_per_cell(CellType t);
int cell_dim(CellType t);
const char* cell_type_name(CellType t);          // "triangle", "hexahedron", ...
bool cell_type_from_name(const std::string& s, CellType& t);

// Connectivity: one row per cell, node numbers into Mesh::points (0-based).
// Node order follows gmsh/VTK: Q1 cells counter-clockwise per layer, tets/triangles positively oriented.
using Connectivity = Eigen::Matrix<Index, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

struct CellBlock {
  CellType type = CellType::Triangle;
  Connectivity conn;  // n_cells x nodes_per_cell(type)
  Index size() const { return conn.rows(); }
};

// Hanging-node constraint (refine-by-indicator): x_node = sum_k weight_k x_master_k.
struct NodeConstraint {
  Index node;
  std::vector<Index> masters;
  std::vector<double> weights;
};

struct Mesh {
  int dim = 0;                          // spatial dimension (2 or 3); points always carry 3 coordinates
  Points points;                        // N x 3, z = 0 in 2D
  std::vector<CellBlock> cells;         // volume cells (dimension dim); global cell id = offset of block + row
  std::vector<CellBlock> facets;        // boundary facets (dimension dim-1); global facet id likewise
  std::map<std::string, std::vector<Index>> regions;     // name -> global cell ids (sorted)
  std::map<std::string, std::vector<Index>> boundaries;  // name -> global facet ids (sorted)
  std::vector<NodeConstraint> constraints;               // hanging nodes, empty for conforming meshes

  Index num_points() const { return points.rows(); }
  Index num_cells() const;
  Index num_facets() const;
  // The single volume block; throws std::runtime_error if the mesh mixes cell types.
  const CellBlock& cell_block() const;
  // (block, row) of a global cell/facet id.
  std::pair<int, Index> locate_cell(Index id) const;
  std::pair<int, Index> locate_facet(Index id) const;
};

}  // namespace fracfsi
