// Connected components of a graph given by adjacency lists (CSR), and the components a set of
// seeds reaches. One routine for every "is this region cut off?" question: fluid regions of the cut
// cells enclosed by rock (issue 18), open islands of a Reynolds aperture field enclosed by contact
// (issue 20). Breadth-first search, O(V + E), no recursion.
#pragma once

#include <vector>

#include "mesh/mesh.hpp"

namespace fracfsi {

// Undirected graph on vertices 0..n-1: the neighbours of v are adj[offset[v] .. offset[v+1]).
// Vertices with active[v] == 0 (when `active` is not empty) belong to no component.
struct Graph {
  std::vector<Index> offset;  // n + 1
  std::vector<Index> adj;
  Index size() const { return offset.empty() ? 0 : Index(offset.size()) - 1; }
};

// Graph from an edge list (each edge once, either direction; self-loops and repeats are ignored).
Graph graph_from_edges(Index n, const std::vector<std::pair<Index, Index>>& edges);

// Nodes of the same cell are connected: the node graph of the listed cells of `mesh` (all cells
// when `cells` is empty) over mesh.num_points() vertices.
Graph node_graph(const Mesh& mesh, const std::vector<Index>& cells = {});

struct Components {
  std::vector<Index> label;  // per vertex: component 0..count-1, or -1 (inactive)
  Index count = 0;
  std::vector<Index> sizes;  // vertices per component
};

Components connected_components(const Graph& g, const std::vector<char>& active = {});

// Per vertex: 1 if its component contains one of `seeds` (inactive seeds are ignored), else 0;
// inactive vertices are 0.
std::vector<char> reached_from(const Graph& g, const std::vector<Index>& seeds, const std::vector<char>& active = {});

}  // namespace fracfsi
