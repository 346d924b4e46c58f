#include "geom/search.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace fracfsi::geom {

namespace {

void pad_all(std::vector<Aabb>& boxes, double rel_pad) {
  if (boxes.size() > std::size_t(std::numeric_limits<std::int32_t>::max()))
    throw std::length_error("geom search: too many boxes");
  for (Aabb& b : boxes) b = b.padded(rel_pad);
}

}  // namespace

BucketGrid::BucketGrid(std::vector<Aabb> boxes, double rel_pad) : boxes_(std::move(boxes)) {
  pad_all(boxes_, rel_pad);
  const std::size_t N = boxes_.size();
  if (N == 0) return;
  Aabb dom;
  double mean[3] = {0, 0, 0};
  for (const Aabb& b : boxes_) {
    dom.add(b);
    const Vec3 e = b.extent();
    mean[0] += e.x;
    mean[1] += e.y;
    mean[2] += e.z;
  }
  const double lo[3] = {dom.lo.x, dom.lo.y, dom.lo.z}, L[3] = {dom.hi.x - dom.lo.x, dom.hi.y - dom.lo.y,
                                                              dom.hi.z - dom.lo.z};
  // bucket edge = mean box extent, but no more than ~2 N buckets in total
  double cnt[3];
  double total = 1.0;
  int active = 0;
  for (int d = 0; d < 3; ++d) {
    mean[d] /= double(N);
    cnt[d] = (L[d] > 0 && mean[d] > 0) ? std::max(1.0, L[d] / mean[d]) : 1.0;
    if (cnt[d] > 1.0) ++active;
    total *= cnt[d];
  }
  const double cap = 2.0 * double(N) + 8.0;
  if (total > cap && active > 0) {
    const double shrink = std::pow(cap / total, 1.0 / active);
    for (double& c : cnt)
      if (c > 1.0) c = std::max(1.0, c * shrink);
  }
  for (int d = 0; d < 3; ++d) {
    n_[d] = int(std::ceil(cnt[d] - 1e-9));
    if (n_[d] < 1) n_[d] = 1;
    org_[d] = lo[d];
    inv_h_[d] = L[d] > 0 ? n_[d] / L[d] : 0.0;
  }
  const std::int64_t nb = std::int64_t(n_[0]) * n_[1] * n_[2];
  start_.assign(std::size_t(nb + 1), 0);
  auto range = [&](const Aabb& b, int r[6]) {
    r[0] = bucket(b.lo.x, 0);
    r[1] = bucket(b.hi.x, 0);
    r[2] = bucket(b.lo.y, 1);
    r[3] = bucket(b.hi.y, 1);
    r[4] = bucket(b.lo.z, 2);
    r[5] = bucket(b.hi.z, 2);
  };
  int r[6];
  for (const Aabb& b : boxes_) {
    range(b, r);
    for (int k = r[4]; k <= r[5]; ++k)
      for (int j = r[2]; j <= r[3]; ++j)
        for (int i = r[0]; i <= r[1]; ++i) ++start_[std::size_t(i + std::int64_t(n_[0]) * (j + std::int64_t(n_[1]) * k) + 1)];
  }
  for (std::int64_t b = 0; b < nb; ++b) start_[std::size_t(b + 1)] += start_[std::size_t(b)];
  items_.resize(std::size_t(start_[std::size_t(nb)]));
  std::vector<std::int64_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t c = 0; c < N; ++c) {
    range(boxes_[c], r);
    for (int k = r[4]; k <= r[5]; ++k)
      for (int j = r[2]; j <= r[3]; ++j)
        for (int i = r[0]; i <= r[1]; ++i)
          items_[std::size_t(fill[std::size_t(i + std::int64_t(n_[0]) * (j + std::int64_t(n_[1]) * k))]++)] =
              std::int32_t(c);
  }
}

AabbTree::AabbTree(std::vector<Aabb> boxes, double rel_pad) : boxes_(std::move(boxes)) {
  pad_all(boxes_, rel_pad);
  const std::int32_t N = std::int32_t(boxes_.size());
  if (N == 0) return;
  items_.resize(std::size_t(N));
  std::vector<Vec3> centre(boxes_.size());
  for (std::int32_t i = 0; i < N; ++i) {
    items_[std::size_t(i)] = i;
    centre[std::size_t(i)] = 0.5 * (boxes_[std::size_t(i)].lo + boxes_[std::size_t(i)].hi);
  }
  nodes_.reserve(std::size_t(2 * (N / 2 + 1)));
  nodes_.push_back(Node{Aabb{}, 0, N});
  // explicit work list of (node, begin, end)
  struct Job {
    std::int32_t node, begin, end;
  };
  std::vector<Job> jobs{{0, 0, N}};
  while (!jobs.empty()) {
    const Job jb = jobs.back();
    jobs.pop_back();
    Aabb box, cbox;
    for (std::int32_t s = jb.begin; s < jb.end; ++s) {
      box.add(boxes_[std::size_t(items_[std::size_t(s)])]);
      cbox.add(centre[std::size_t(items_[std::size_t(s)])]);
    }
    nodes_[std::size_t(jb.node)].box = box;
    const std::int32_t n = jb.end - jb.begin;
    if (n <= 4) {
      nodes_[std::size_t(jb.node)].first = jb.begin;
      nodes_[std::size_t(jb.node)].count = n;
      continue;
    }
    const Vec3 e = cbox.extent();
    const int axis = (e.x >= e.y && e.x >= e.z) ? 0 : (e.y >= e.z ? 1 : 2);
    const std::int32_t mid = jb.begin + n / 2;
    std::nth_element(items_.begin() + jb.begin, items_.begin() + mid, items_.begin() + jb.end,
                     [&](std::int32_t a, std::int32_t b) {
                       const Vec3 &ca = centre[std::size_t(a)], &cb = centre[std::size_t(b)];
                       return axis == 0 ? ca.x < cb.x : (axis == 1 ? ca.y < cb.y : ca.z < cb.z);
                     });
    const std::int32_t left = std::int32_t(nodes_.size());
    nodes_.push_back(Node{Aabb{}, 0, 0});
    nodes_.push_back(Node{Aabb{}, 0, 0});
    nodes_[std::size_t(jb.node)].first = left;
    nodes_[std::size_t(jb.node)].count = 0;
    jobs.push_back({left, jb.begin, mid});
    jobs.push_back({left + 1, mid, jb.end});
  }
}

}  // namespace fracfsi::geom
