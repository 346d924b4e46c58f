#include "transfer/rank_distribution.hpp"

#include <algorithm>
#include <numeric>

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
  if (mpi_size() == 1) return;
  A.makeCompressed();
  std::vector<long long> counts;
  const std::vector<long long> ptr = mpi_gather(std::vector<long long>(A.outerIndexPtr(), A.outerIndexPtr() + A.rows() + 1));
  const std::vector<long long> col = mpi_gather(std::vector<long long>(A.innerIndexPtr(), A.innerIndexPtr() + A.nonZeros()));
  const std::vector<double> val = mpi_gather(std::vector<double>(A.valuePtr(), A.valuePtr() + A.nonZeros()), 0, &counts);
  const Index rows = A.rows(), cols = A.cols();
  if (mpi_rank() == 0) {
    CsrMatrix sum = A;  // rank 0's part first, then the others in rank order
    std::size_t off = std::size_t(counts[0]);
    for (std::size_t r = 1; r < counts.size(); ++r) {
      const std::size_t nnz = std::size_t(counts[r]);
      CsrMatrix P(rows, cols);
      P.resizeNonZeros(Index(nnz));
      std::copy_n(ptr.data() + r * std::size_t(rows + 1), rows + 1, P.outerIndexPtr());
      std::copy_n(col.data() + off, nnz, P.innerIndexPtr());
      std::copy_n(val.data() + off, nnz, P.valuePtr());
      sum = sum + P;
      off += nnz;
    }
    A.swap(sum);
  }
  // rank 0's sum on every rank, bit for bit (the output layer writes replicated data)
  std::int64_t nnz = A.nonZeros();
  mpi_broadcast(&nnz, 1);
  if (mpi_rank() != 0) {
    A = CsrMatrix(rows, cols);
    A.resizeNonZeros(nnz);
  }
  mpi_broadcast(A.outerIndexPtr(), std::size_t(rows + 1));
  mpi_broadcast(A.innerIndexPtr(), std::size_t(nnz));
  mpi_broadcast(A.valuePtr(), std::size_t(nnz));
}

void sum_over_ranks(double* data, std::size_t n) {
  mpi_sum(data, n);
  mpi_broadcast(data, n);  // rank 0's sum everywhere: an allreduce need not give the same bits on all ranks
}

void reduce_stats(TransferStats& s, double work_seconds, double total_seconds) {
  const int size = mpi_size();
  s.ranks = size;
  s.candidate_pairs_per_rank = mpi_allgather(std::vector<double>{double(s.candidate_pairs)});
  s.seconds_per_rank = mpi_allgather(std::vector<double>{work_seconds});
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
