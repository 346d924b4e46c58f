// Spatial search over the cells of one mesh: which cells' bounding boxes overlap a query box?
//
// Two interchangeable structures (same interface, bench/transfer/bench_intersect.cpp compares
// them):
//  * BucketGrid -- uniform grid of buckets about one (mean) cell box in size; every box is
//    stored in each bucket it touches (CSR arrays).  A query visits the buckets under the query
//    box and reports a box only from the bucket that contains the low corner of (query box
//    intersected with cell box), so every candidate is reported exactly once without any mutable
//    "visited" marks (queries are const and thread-safe).  Cost O(#buckets touched + #reported),
//    i.e. linear in the number of overlapping pairs for quasi-uniform meshes.
//  * AabbTree -- flat bounding-volume hierarchy (top-down median split on the longest axis,
//    leaves of <= 4 boxes, nodes in one array, iterative traversal).  Robust for strongly graded
//    meshes where a uniform grid degenerates.
// Both pad every stored box by rel_pad times its diameter, so cells that only touch the query
// (or miss it by round-off) are still reported.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "geom/vec.hpp"
#include "mesh/mesh.hpp"

namespace fracfsi::geom {

constexpr double kSearchPad = 1e-10;

class BucketGrid {
 public:
  BucketGrid() = default;
  explicit BucketGrid(std::vector<Aabb> boxes, double rel_pad = kSearchPad);

  // Call f(cell) once for every stored cell whose padded box overlaps q.
  template <class F>
  void for_each(const Aabb& q, F&& f) const;
  // Append the candidates to out (out is not cleared).
  void query(const Aabb& q, std::vector<Index>& out) const {
    for_each(q, [&](Index c) { out.push_back(c); });
  }

  Index size() const { return Index(boxes_.size()); }
  const Aabb& box(Index i) const { return boxes_[std::size_t(i)]; }
  std::array<int, 3> dims() const { return {n_[0], n_[1], n_[2]}; }

 private:
  int bucket(double x, int d) const {
    const double t = (x - org_[d]) * inv_h_[d];
    if (!(t > 0.0)) return 0;
    return t >= n_[d] ? n_[d] - 1 : int(t);
  }
  std::vector<Aabb> boxes_;
  double org_[3] = {0, 0, 0}, inv_h_[3] = {0, 0, 0};
  int n_[3] = {0, 0, 0};
  std::vector<std::int64_t> start_;  // CSR: bucket -> [start, start+1) into items_
  std::vector<std::int32_t> items_;
};

class AabbTree {
 public:
  AabbTree() = default;
  explicit AabbTree(std::vector<Aabb> boxes, double rel_pad = kSearchPad);

  template <class F>
  void for_each(const Aabb& q, F&& f) const;
  void query(const Aabb& q, std::vector<Index>& out) const {
    for_each(q, [&](Index c) { out.push_back(c); });
  }
  Index size() const { return Index(boxes_.size()); }
  const Aabb& box(Index i) const { return boxes_[std::size_t(i)]; }

 private:
  struct Node {
    Aabb box;
    std::int32_t first;  // leaf: first item; inner: index of the left child (right = left + 1)
    std::int32_t count;  // leaf: number of items (> 0); inner: 0
  };
  std::vector<Aabb> boxes_;
  std::vector<Node> nodes_;
  std::vector<std::int32_t> items_;
};

// All pairs (i, j) with box a[i] overlapping a cell j of `index` (rel-padded), sorted by i.
template <class Index_>
std::vector<std::pair<Index, Index>> candidate_pairs(const std::vector<Aabb>& a, const Index_& index) {
  std::vector<std::pair<Index, Index>> pairs;
  for (std::size_t i = 0; i < a.size(); ++i)
    index.for_each(a[i], [&](Index j) { pairs.emplace_back(Index(i), j); });
  return pairs;
}

// ---- implementation ----------------------------------------------------------------------------

template <class F>
void BucketGrid::for_each(const Aabb& q, F&& f) const {
  if (boxes_.empty() || q.empty()) return;
  const int i0 = bucket(q.lo.x, 0), i1 = bucket(q.hi.x, 0);
  const int j0 = bucket(q.lo.y, 1), j1 = bucket(q.hi.y, 1);
  const int k0 = bucket(q.lo.z, 2), k1 = bucket(q.hi.z, 2);
  for (int k = k0; k <= k1; ++k)
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const std::int64_t b = i + std::int64_t(n_[0]) * (j + std::int64_t(n_[1]) * k);
        for (std::int64_t s = start_[b]; s < start_[b + 1]; ++s) {
          const std::int32_t c = items_[std::size_t(s)];
          const Aabb& cb = boxes_[std::size_t(c)];
          if (!overlaps(q, cb)) continue;
          // report only from the bucket holding the low corner of the overlap box
          if (bucket(std::max(q.lo.x, cb.lo.x), 0) != i || bucket(std::max(q.lo.y, cb.lo.y), 1) != j ||
              bucket(std::max(q.lo.z, cb.lo.z), 2) != k)
            continue;
          f(Index(c));
        }
      }
}

template <class F>
void AabbTree::for_each(const Aabb& q, F&& f) const {
  if (nodes_.empty() || q.empty()) return;
  std::int32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& nd = nodes_[std::size_t(stack[--top])];
    if (!overlaps(nd.box, q)) continue;
    if (nd.count > 0) {
      for (std::int32_t s = nd.first; s < nd.first + nd.count; ++s) {
        const std::int32_t c = items_[std::size_t(s)];
        if (overlaps(boxes_[std::size_t(c)], q)) f(Index(c));
      }
    } else {
      stack[top++] = nd.first;
      stack[top++] = nd.first + 1;
    }
  }
}

}  // namespace fracfsi::geom
