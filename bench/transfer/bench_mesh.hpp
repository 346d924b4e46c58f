// Shared by the fracfsi benchmarks of bench/transfer (not the deal.II peer): the immersed simplex
// mesh of bench_geometry.hpp as a fracfsi Mesh (region "domain"), process CPU time, median.
#pragma once

#include <time.h>

#include <algorithm>
#include <utility>
#include <vector>

#include "bench_geometry.hpp"
#include "mesh/mesh.hpp"

namespace fracfsi_bench {

inline double cpu_now() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

inline fracfsi::Mesh to_mesh(const SimplexMesh& s) {
  using namespace fracfsi;
  Mesh m;
  m.dim = s.dim;
  m.points.resize(Index(s.points.size()), 3);
  for (size_t p = 0; p < s.points.size(); ++p)
    for (int a = 0; a < 3; ++a) m.points(Index(p), a) = s.points[p][a];
  CellBlock b;
  b.type = s.dim == 2 ? CellType::Triangle : CellType::Tetrahedron;
  const int k = s.nodes_per_cell();
  b.conn.resize(s.num_cells(), k);
  for (Index c = 0; c < s.num_cells(); ++c)
    for (int a = 0; a < k; ++a) b.conn(c, a) = s.cells[size_t(c * k + a)];
  m.cells.push_back(std::move(b));
  std::vector<Index> all(size_t(m.num_cells()));
  for (Index c = 0; c < m.num_cells(); ++c) all[size_t(c)] = c;
  m.regions["domain"] = std::move(all);
  return m;
}

}  // namespace fracfsi_bench
