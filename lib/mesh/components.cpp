#include "mesh/components.hpp"

#include <algorithm>
#include <stdexcept>

namespace fracfsi {

Graph graph_from_edges(Index n, const std::vector<std::pair<Index, Index>>& edges) {
  std::vector<std::pair<Index, Index>> e;
  e.reserve(edges.size() * 2);
  for (auto [a, b] : edges) {
    if (a < 0 || b < 0 || a >= n || b >= n) throw std::out_of_range("graph_from_edges: vertex out of range");
    if (a == b) continue;
    e.emplace_back(a, b);
    e.emplace_back(b, a);
  }
  std::sort(e.begin(), e.end());
  e.erase(std::unique(e.begin(), e.end()), e.end());
  Graph g;
  g.offset.assign(size_t(n) + 1, 0);
  for (const auto& p : e) ++g.offset[size_t(p.first) + 1];
  for (Index v = 0; v < n; ++v) g.offset[size_t(v) + 1] += g.offset[size_t(v)];
  g.adj.resize(e.size());
  for (size_t i = 0; i < e.size(); ++i) g.adj[i] = e[i].second;  // sorted by source: CSR order
  return g;
}

Graph node_graph(const Mesh& mesh, const std::vector<Index>& cells) {
  std::vector<std::pair<Index, Index>> edges;
  auto add_cell = [&](const CellBlock& b, Index r) {
    const Index nn = b.conn.cols();
    for (Index i = 0; i < nn; ++i)
      for (Index j = i + 1; j < nn; ++j) edges.emplace_back(b.conn(r, i), b.conn(r, j));
  };
  if (cells.empty()) {
    for (const CellBlock& b : mesh.cells)
      for (Index r = 0; r < b.size(); ++r) add_cell(b, r);
  } else {
    for (Index c : cells) {
      const auto [blk, r] = mesh.locate_cell(c);
      add_cell(mesh.cells[size_t(blk)], r);
    }
  }
  return graph_from_edges(mesh.num_points(), edges);
}

namespace {

// Breadth-first search from `start`, labelling every reached active vertex with `label`.
Index flood(const Graph& g, const std::vector<char>& active, Index start, Index label, std::vector<Index>& out,
            std::vector<Index>& queue) {
  queue.clear();
  queue.push_back(start);
  out[size_t(start)] = label;
  for (size_t head = 0; head < queue.size(); ++head) {
    const Index v = queue[head];
    for (Index k = g.offset[size_t(v)]; k < g.offset[size_t(v) + 1]; ++k) {
      const Index w = g.adj[size_t(k)];
      if (out[size_t(w)] != -1 || (!active.empty() && !active[size_t(w)])) continue;
      out[size_t(w)] = label;
      queue.push_back(w);
    }
  }
  return Index(queue.size());
}

void check_active(const Graph& g, const std::vector<char>& active) {
  if (!active.empty() && Index(active.size()) != g.size())
    throw std::invalid_argument("connected_components: `active` has the wrong size");
}

}  // namespace

Components connected_components(const Graph& g, const std::vector<char>& active) {
  check_active(g, active);
  Components c;
  c.label.assign(size_t(g.size()), -1);
  std::vector<Index> queue;
  for (Index v = 0; v < g.size(); ++v) {
    if (c.label[size_t(v)] != -1 || (!active.empty() && !active[size_t(v)])) continue;
    c.sizes.push_back(flood(g, active, v, c.count, c.label, queue));
    ++c.count;
  }
  return c;
}

std::vector<char> reached_from(const Graph& g, const std::vector<Index>& seeds, const std::vector<char>& active) {
  check_active(g, active);
  std::vector<Index> label(size_t(g.size()), -1);
  std::vector<Index> queue;
  for (Index s : seeds) {
    if (s < 0 || s >= g.size()) throw std::out_of_range("reached_from: seed out of range");
    if (label[size_t(s)] != -1 || (!active.empty() && !active[size_t(s)])) continue;
    flood(g, active, s, 0, label, queue);
  }
  std::vector<char> out(size_t(g.size()), 0);
  for (size_t v = 0; v < out.size(); ++v) out[v] = label[v] == 0;
  return out;
}

}  // namespace fracfsi
