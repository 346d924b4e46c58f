#include "transfer/rank_distribution.hpp"

#include <algorithm>
#include <numeric>
#include <utility>

#include "base/parallel.hpp"

namespace fracfsi {

namespace {

double coord(const geom::Vec3& p, int axis) { return axis == 0 ? p.x : axis == 1 ? p.y : p.z; }

// Assigns parts [p0, p0 + np) to the items idx[b, e).
void bisect(const std::vector<geom::Vec3>& c, const std::vector<long long>& pairs, std::vector<Index>& idx,
            std::size_t b, std::size_t e, int p0, int np, std::vector<int>& owner) {
  if (np == 1 || e - b <= 1) {
    for (std::size_t i = b; i < e; ++i) owner[std::size_t(idx[i])] = p0;
    return;
  }
  geom::Aabb box;
  for (std::size_t i = b; i < e; ++i) box.add(c[std::size_t(idx[i])]);
  const geom::Vec3 ext = box.extent();
  const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : ext.y >= ext.z ? 1 : 2;
  // (coordinate, item) order: the same on every rank
  std::sort(idx.begin() + std::ptrdiff_t(b), idx.begin() + std::ptrdiff_t(e), [&](Index u, Index v) {
    const double cu = coord(c[std::size_t(u)], axis), cv = coord(c[std::size_t(v)], axis);
    return cu < cv || (cu == cv && u < v);
  });
  const int nl = np / 2;
  double total = 0;
  for (std::size_t i = b; i < e; ++i) total += double(pairs[std::size_t(idx[i])] + 1);
  const double target = total * nl / np;
  double acc = 0;
  std::size_t m = b;
  while (m < e - 1 && acc + 0.5 * double(pairs[std::size_t(idx[m])] + 1) < target) acc += double(pairs[std::size_t(idx[m++])] + 1);
  if (m == b) m = b + 1;
  bisect(c, pairs, idx, b, m, p0, nl, owner);
  bisect(c, pairs, idx, m, e, p0 + nl, np - nl, owner);
}

}  // namespace

std::vector<int> bisect_by_weight(const std::vector<geom::Vec3>& centres, const std::vector<long long>& pairs,
                                  int parts) {
  std::vector<int> owner(centres.size(), 0);
  std::vector<Index> idx(centres.size());
  std::iota(idx.begin(), idx.end(), Index(0));
  if (!centres.empty()) bisect(centres, pairs, idx, 0, idx.size(), 0, std::max(parts, 1), owner);
  return owner;
}

std::vector<Index> share_items(Index n, const std::function<geom::Vec3(Index)>& centre,
                      const std::function<long long(Index)>& candidates) {
  const int size = mpi_size(), rank = mpi_rank();
  // rank r counts the items r, r + size, ...; the gather concatenates them in rank order
  std::vector<long long> mine;
  for (Index i = rank; i < n; i += size) mine.push_back(candidates(i));
  const std::vector<long long> all = mpi_allgather(mine);
  std::vector<long long> pairs(static_cast<std::size_t>(n));
  std::size_t k = 0;
  for (int r = 0; r < size; ++r)
    for (Index i = r; i < n; i += size) pairs[std::size_t(i)] = all[k++];
  std::vector<geom::Vec3> c(static_cast<std::size_t>(n));
  for (Index i = 0; i < n; ++i) c[std::size_t(i)] = centre(i);
  const std::vector<int> owner = bisect_by_weight(c, pairs, size);
  std::vector<Index> items;
  for (Index i = 0; i < n; ++i)
    if (owner[std::size_t(i)] == rank) items.push_back(i);
  return items;
}

void sum_over_ranks(CsrMatrix& A) {
  const int size = mpi_size();
  if (size == 1) return;
  A.makeCompressed();
  const Index rows = A.rows(), cols = A.cols();
  // every rank's part on every rank; each rank then forms the same sum in the same order
  const std::vector<long long> ptr = mpi_allgather(std::vector<long long>(A.outerIndexPtr(), A.outerIndexPtr() + rows + 1));
  const std::vector<long long> col = mpi_allgather(std::vector<long long>(A.innerIndexPtr(), A.innerIndexPtr() + A.nonZeros()));
  const std::vector<double> val = mpi_allgather(std::vector<double>(A.valuePtr(), A.valuePtr() + A.nonZeros()));
  std::vector<std::size_t> off(std::size_t(size) + 1, 0);  // rank r's entries start at off[r]
  for (int r = 0; r < size; ++r) off[std::size_t(r) + 1] = off[std::size_t(r)] + std::size_t(ptr[std::size_t(r) * std::size_t(rows + 1) + std::size_t(rows)]);
  CsrMatrix S(rows, cols);
  S.resizeNonZeros(Index(off.back()));  // an upper bound, trimmed below
  std::int64_t* sp = S.outerIndexPtr();
  std::int64_t* si = S.innerIndexPtr();
  double* sv = S.valuePtr();
  std::vector<std::int64_t> pos(std::size_t(cols), -1);  // column -> its entry in the current row
  std::int64_t n = 0;
  sp[0] = 0;
  for (Index i = 0; i < rows; ++i) {
    const std::int64_t begin = n;
    for (int r = 0; r < size; ++r) {  // rank order: v0 + v1 + ... on every rank
      const long long* p = ptr.data() + std::size_t(r) * std::size_t(rows + 1);
      for (long long k = p[i]; k < p[i + 1]; ++k) {
        const std::size_t e = off[std::size_t(r)] + std::size_t(k);
        std::int64_t& q = pos[std::size_t(col[e])];
        if (q < 0) q = n, si[n] = col[e], sv[n++] = val[e];
        else sv[q] += val[e];
      }
    }
    // columns ascending (each rank's row is sorted; merged rows are short)
    std::vector<std::pair<std::int64_t, double>> row;
    bool sorted = true;
    for (std::int64_t k = begin; k < n; ++k) {
      pos[std::size_t(si[k])] = -1;
      if (k > begin && si[k] < si[k - 1]) sorted = false;
    }
    if (!sorted) {
      for (std::int64_t k = begin; k < n; ++k) row.emplace_back(si[k], sv[k]);
      std::sort(row.begin(), row.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
      for (std::int64_t k = begin; k < n; ++k) si[k] = row[std::size_t(k - begin)].first, sv[k] = row[std::size_t(k - begin)].second;
    }
    sp[i + 1] = n;
  }
  S.resizeNonZeros(n);
  A.swap(S);
}

void sum_over_ranks(double* data, std::size_t n) {
  if (mpi_size() == 1 || n == 0) return;
  // gathered and summed in rank order: the same bits on every rank (an allreduce need not give them)
  const std::vector<double> all = mpi_allgather(std::vector<double>(data, data + n));
  for (std::size_t i = 0; i < n; ++i) {
    double s = all[i];
    for (std::size_t r = 1; r < all.size() / n; ++r) s += all[r * n + i];
    data[i] = s;
  }
}

void reduce_stats(TransferStats& s, double work_seconds, double work_cpu_seconds, double total_seconds) {
  const int size = mpi_size();
  s.ranks = size;
  s.candidate_pairs_per_rank = mpi_allgather(std::vector<double>{double(s.candidate_pairs)});
  s.seconds_per_rank = mpi_allgather(std::vector<double>{work_seconds});
  s.cpu_seconds_per_rank = mpi_allgather(std::vector<double>{work_cpu_seconds});
  s.seconds = mpi_max(total_seconds);
  if (size == 1) return;
  double sums[3] = {double(s.candidate_pairs), double(s.intersecting_pairs), s.overlap_measure};
  mpi_sum(sums, 3);
  s.candidate_pairs = Index(sums[0]);
  s.intersecting_pairs = Index(sums[1]);
  s.overlap_measure = sums[2];
  s.seconds_search = mpi_max(s.seconds_search);
  s.seconds_intersection = mpi_max(s.seconds_intersection);
  s.seconds_assembly = mpi_max(s.seconds_assembly);
}

}  // namespace fracfsi
