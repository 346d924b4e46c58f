// Distribution of the transfer assembly over the MPI ranks (docs/scale.md, "Parallel transfer
// assembly"). The items of the outer loop (destination cells, non-mortar facets) are split into one
// contiguous spatial block per rank by recursive coordinate bisection of their box centres, balanced
// by each item's candidate-pair count from the spatial search; every rank intersects and integrates
// only the pairs of its items, and the partial B (and D) are summed on every rank alike, so that all
// ranks hold the same operators for the (parallel) output. On one rank none of this runs.
#pragma once

#include <functional>
#include <vector>

#include "geom/vec.hpp"
#include "io/operator_io.hpp"
#include "mesh/mesh.hpp"
#include "transfer/transfer.hpp"

namespace fracfsi {

// Owner (0..parts-1) of each item: recursive coordinate bisection (longest axis of the centres,
// split at the weighted median, parts split in halves), weights = candidate pairs + 1.
std::vector<int> bisect_by_weight(const std::vector<geom::Vec3>& centres, const std::vector<long long>& pairs,
                                  int parts);

// This rank's items 0..n-1 (in their order): the candidate pairs of every item (each rank counts a
// strided share, gathered to all), then bisect_by_weight over mpi_size() ranks. Collective.
std::vector<Index> share_items(Index n, const std::function<geom::Vec3(Index)>& centre,
                      const std::function<long long(Index)>& candidates);

// The sum over the ranks of their partial A: every rank gathers all parts and adds them in rank
// order, so on return A is the same, bit for bit, on every rank. Collective.
void sum_over_ranks(CsrMatrix& A);
// data[i] summed over the ranks in rank order, the same on every rank. Collective.
void sum_over_ranks(double* data, std::size_t n);

// Collective: pair counts and overlap measure summed, phase seconds the slowest rank's; ranks,
// candidate pairs, work_seconds and work_cpu_seconds (the rank's own items) per rank; `seconds` the
// slowest rank's total_seconds (whole assembly, with the sums and T). One rank: the per-rank entries.
void reduce_stats(TransferStats& s, double work_seconds, double work_cpu_seconds, double total_seconds);

}  // namespace fracfsi
