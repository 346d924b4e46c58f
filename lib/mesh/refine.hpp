// Local isotropic refinement of a conforming quadrilateral/hexahedral mesh (refine-by-indicator,
// docs/refinement.md): a forest of quadtrees/octrees, one tree per coarse cell, with 2:1 balance
// across faces and (3D) edges, and the unstructured refined Mesh with hanging-node constraints.
//
// Every node of the forest is identified by a topological key: the coarse entity it lies on
// (vertex, edge, face or cell interior, by global coarse node ids) and its dyadic coordinates in
// that entity's canonical frame. Keys coincide exactly for the same point seen from neighbouring
// coarse cells whatever their relative orientation, so any conforming quad/hex mesh works (axis-
// aligned boxes or not): geometry enters only through the multilinear map of each coarse cell.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

#include "mesh/mesh.hpp"

namespace fracfsi {

class RefinementForest {
 public:
  static constexpr int kMaxLevel = 20;  // levels below a coarse cell (dyadic coordinates fit 2^22)

  struct Leaf {
    Index coarse = 0;                    // cell id of the coarse mesh
    int level = 0;                       // 0 = the coarse cell itself
    std::array<std::int32_t, 3> ijk{};   // position among the 2^level per direction of the coarse cell
  };

  // The coarse mesh: one or more blocks of quadrilaterals (2D) or hexahedra (3D), conforming,
  // without constraints. InputError naming `source` otherwise.
  explicit RefinementForest(const Mesh& coarse, const std::string& source = "coarse mesh");

  int dim() const { return dim_; }
  const std::vector<Leaf>& leaves() const { return leaves_; }
  Index num_leaves() const { return Index(leaves_.size()); }
  int finest_level() const;
  std::vector<Index> cells_per_level() const;  // index = level, up to finest_level()

  // Splits every flagged leaf (flags: one per leaf, in leaves() order) into 2^dim children, in place
  // (the children take the parent's position in leaves()). Leaves at kMaxLevel are left alone.
  // Returns the number of leaves split.
  Index refine(const std::vector<char>& flags);
  // Splits leaves until neighbouring leaves (sharing a face, or in 3D an edge) differ by at most one
  // level. Returns the number of leaves split.
  Index balance();
  // Leaves that have a face/edge neighbour two or more levels finer (empty when balanced).
  std::vector<Index> unbalanced_leaves() const;

  // The refined mesh: cells in leaves() order (one block), the coarse points first with their
  // numbers, regions (a leaf belongs to the regions of its coarse cell), boundary facets subdivided
  // (same orientation, same names) and Mesh::constraints for the hanging nodes, with chains
  // resolved (no master is itself constrained). Requires balance() after the last refine() that
  // split anything (std::logic_error otherwise): only then are all hanging nodes edge midpoints or
  // face centres of leaves.
  Mesh mesh() const;

  // Node count of the coarse mesh refined uniformly `level` times (nodes on shared coarse edges
  // and faces counted once).
  Index uniform_node_count(int level) const;

 private:
  struct Key;
  struct KeyHash;
  int dim_ = 0;
  CellType type_ = CellType::Quadrilateral, facet_type_ = CellType::Line;
  Points points_;                     // coarse points
  std::map<std::string, std::vector<Index>> regions_, boundaries_;  // of the coarse mesh
  Connectivity conn_;                 // coarse cells, one block
  std::vector<Leaf> leaves_;
  bool balanced_ = true;
  // Coarse boundary facets: facet id -> (coarse cell, axis, side), and the facet's normal/direction.
  struct CoarseFacet {
    Index cell = -1;
    int axis = 0, side = 0;
    std::array<double, 3> orient{};  // 2D: direction node0 -> node1; 3D: (x2 - x0) x (x3 - x1)
  };
  std::vector<CoarseFacet> facets_;
  Index coarse_edges_ = 0, coarse_faces_ = 0;

  Key key(Index cell, const std::array<std::int64_t, 3>& p) const;  // p in units of 2^-kKeyLevel
  std::array<double, 3> position(Index cell, const std::array<std::int64_t, 3>& p) const;

  // The stages of mesh(): nodes by key, cells, hanging-node constraints, regions, boundary facets.
  struct NodeTable;
  CellBlock refined_cells(NodeTable& nodes) const;
  std::unordered_map<Index, std::vector<Index>> hanging_nodes(NodeTable& nodes) const;
  std::vector<NodeConstraint> hanging_constraints(NodeTable& nodes) const;
  std::map<std::string, std::vector<Index>> refined_regions() const;
  std::array<Index, 4> leaf_facet(NodeTable& nodes, const Leaf& lf, int axis, int side, Index coarse_facet) const;
  void refined_facets(NodeTable& nodes, Mesh& out) const;
};

}  // namespace fracfsi
