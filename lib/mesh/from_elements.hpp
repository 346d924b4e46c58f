// A Mesh from an element list on externally numbered nodes (what a mesh file or mesh generator
// gives): the clean-up that makes it a fracfsi Mesh with the invariants of mesh.hpp.
//  * Nodes: only nodes referenced by an element are kept, numbered 0..N-1 in ascending tag order.
//    A 2D mesh must lie in the plane z = 0 (|z| <= 1e-8 * x/y extent, then z is set to exactly 0).
//  * Elements of dimension dim -> Mesh::cells, of dimension dim-1 -> Mesh::facets, one block per
//    type, blocks in CellType order; within a block the input order is kept.
//  * Groups -> named sets: an element of group g is in every region (cells) or boundary (facets)
//    named in cell_sets[g] / facet_sets[g]. If no cell is in any set, all cells form "domain".
//  * Cells are oriented positively and boundary facets outward (mesh/orientation.hpp). Inverted cells
//    that overlap a neighbour (a tangled mesh) are an InputError naming the element; a group whose cells
//    are all inverted (a mirrored mesh) is renumbered with a note on stderr.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mesh/mesh.hpp"

namespace fracfsi {

struct ElementList {
  int dim = 0;                           // 2 or 3
  std::vector<std::uint64_t> node_tags;  // per input node, unique
  std::vector<double> xyz;               // 3 per input node
  struct Element {
    CellType type;       // of dimension dim or dim - 1
    int group;           // index into cell_sets / facet_sets
    std::size_t first;   // offset into nodes
  };
  std::vector<Element> elements;
  std::vector<std::size_t> nodes;        // input node index of every element node, concatenated
  std::vector<std::vector<std::string>> cell_sets, facet_sets;  // per group: set names
};

// InputError "NAME: a 2D mesh must lie in the plane z = 0, ..." for a 2D list off that plane.
Mesh mesh_from_elements(const ElementList& list, const std::string& name);

}  // namespace fracfsi
