// Tet-hex intersection throughput of lib/geom (pairs per second on one core, median of 5).
//
// Meshes: a Kuhn tet mesh of the unit cube (n^3 boxes x 6 tets, interior nodes perturbed) against
// a hex grid of similar cell count, rotated by 10 degrees about (1,1,1) (affine hexes: 6-plane
// path) and, second run, with perturbed interior nodes (warped hexes: 24-tet path).
// Reported separately:
//   search       bucket grid (and AABB tree) build + all queries -> candidate pairs
// Times are thread CPU times (the build machine is shared); the wall time is printed alongside.
//   intersect    per candidate pair: convex pieces of the tet, clipping, tetrahedralization and
//                order-2 quadrature points (4 per output tet); the hex pieces are built once per
//                hex (outer loop).
// Usage: bench_intersect [n_tet_boxes=26] [n_hex=47] [reps=5]
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "geom/cell_intersect.hpp"
#include "geom/search.hpp"
#include "geom/simplex_quadrature.hpp"
#include "mesh/box.hpp"

using namespace fracfsi;
using namespace fracfsi::geom;
using Clock = std::chrono::steady_clock;

namespace {

// Thread CPU time: the machine is shared, so wall-clock time would measure the neighbours too.
struct CpuClock {
  using time_point = double;
  static double now() {
    timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
  }
};
double seconds(double a, double b) { return b - a; }
double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void perturb_interior(Mesh& m, double lo, double hi, double amp, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> U(-amp, amp);
  for (Index p = 0; p < m.num_points(); ++p) {
    bool interior = true;
    for (int d = 0; d < 3; ++d)
      if (std::abs(m.points(p, d) - lo) < 1e-12 || std::abs(m.points(p, d) - hi) < 1e-12) interior = false;
    for (int d = 0; d < 3; ++d) {
      const double u = U(gen);
      if (interior) m.points(p, d) += u;
    }
  }
}

void rotate(Mesh& m, double angle) {
  const double k = 1.0 / std::sqrt(3.0), c = std::cos(angle), s = std::sin(angle);
  double R[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R[i][j] = (i == j ? c : 0.0) + (1 - c) * k * k;
  R[0][1] -= s * k, R[0][2] += s * k, R[1][0] += s * k, R[1][2] -= s * k, R[2][0] -= s * k, R[2][1] += s * k;
  for (Index p = 0; p < m.num_points(); ++p) {
    double x[3];
    for (int d = 0; d < 3; ++d) x[d] = m.points(p, d) - 0.5;
    for (int i = 0; i < 3; ++i) m.points(p, i) = 0.5 + R[i][0] * x[0] + R[i][1] * x[1] + R[i][2] * x[2];
  }
}

struct Result {
  double seconds = 0, wall = 0;
  Index pairs = 0, nonempty = 0, out_tets = 0, qpoints = 0;
  double volume = 0;
};

Result run_intersections(const Mesh& hex, const Mesh& tet, const std::vector<std::vector<std::int32_t>>& cand) {
  Result r;
  CellPieces3 ph, pt;
  std::vector<Tet> tets;
  std::vector<QuadPoint> qp;
  tets.reserve(256);
  qp.reserve(1024);
  const double t0 = CpuClock::now();
  const auto w0 = Clock::now();
  for (Index h = 0; h < hex.num_cells(); ++h) {
    cell_pieces(hex, h, ph);
    for (std::int32_t t : cand[std::size_t(h)]) {
      cell_pieces(tet, t, pt);
      tets.clear();
      const double v = intersect(ph, pt, &tets);
      qp.clear();
      append_quadrature(tets.data(), tets.size(), 2, qp);
      double s = 0;
      for (const QuadPoint& q : qp) s += q.w;
      r.volume += s;
      r.nonempty += v > 0;
      r.out_tets += Index(tets.size());
      r.qpoints += Index(qp.size());
      ++r.pairs;
      (void)v;
    }
  }
  r.seconds = seconds(t0, CpuClock::now());
  r.wall = seconds(w0, Clock::now());
  return r;
}

template <class Search>
double search_pass(const Mesh& hex, const Mesh& tet, std::vector<std::vector<std::int32_t>>& cand,
                   double* build_s) {
  const double t0 = CpuClock::now();
  const Search index(cell_boxes(tet));
  const double t1 = CpuClock::now();
  const std::vector<Aabb> hboxes = cell_boxes(hex);
  cand.assign(hboxes.size(), {});
  for (std::size_t h = 0; h < hboxes.size(); ++h)
    index.for_each(hboxes[h], [&](Index t) { cand[h].push_back(std::int32_t(t)); });
  const double t2 = CpuClock::now();
  *build_s = seconds(t0, t1);
  return seconds(t0, t2);
}

void bench(const char* title, const Mesh& hex, const Mesh& tet, int reps) {
  std::printf("\n== %s: %lld tets x %lld hexes ==\n", title, (long long)tet.num_cells(), (long long)hex.num_cells());
  std::vector<std::vector<std::int32_t>> cand;
  std::vector<double> sg, st, sgb, stb;
  for (int r = 0; r < reps; ++r) {
    double b;
    sg.push_back(search_pass<BucketGrid>(hex, tet, cand, &b));
    sgb.push_back(b);
    st.push_back(search_pass<AabbTree>(hex, tet, cand, &b));
    stb.push_back(b);
  }
  std::size_t npairs = 0;
  for (const auto& c : cand) npairs += c.size();
  std::printf("search (CPU) bucket grid: %.3f s total (build %.3f s), AABB tree: %.3f s (build %.3f s); %zu candidate pairs\n",
              median(sg), median(sgb), median(st), median(stb), npairs);
  std::vector<double> times, walls;
  Result res;
  for (int r = 0; r < reps; ++r) {
    res = run_intersections(hex, tet, cand);
    times.push_back(res.seconds);
    walls.push_back(res.wall);
  }
  const double t = median(times);
  std::printf("intersect: %.3f s CPU (%.3f s wall) median of %d -> %.0f candidate pairs/s, %.0f non-empty pairs/s\n",
              t, median(walls), reps, double(res.pairs) / t, double(res.nonempty) / t);
  std::printf("           %lld pairs, %lld non-empty, %.2f tets and %.1f quadrature points per non-empty pair\n",
              (long long)res.pairs, (long long)res.nonempty, double(res.out_tets) / double(res.nonempty),
              double(res.qpoints) / double(res.nonempty));
  std::printf("           overlap volume %.15f\n", res.volume);
}

}  // namespace

int main(int argc, char** argv) {
  const int nt = argc > 1 ? std::atoi(argv[1]) : 26;
  const int nh = argc > 2 ? std::atoi(argv[2]) : 47;
  const int reps = argc > 3 ? std::atoi(argv[3]) : 5;
  BoxSpec ts;
  ts.dim = 3;
  ts.n = {nt, nt, nt};
  ts.simplex = true;
  Mesh tet = make_box(ts);
  perturb_interior(tet, 0.0, 1.0, 0.1 / nt, 1);

  BoxSpec hs;
  hs.dim = 3;
  hs.lo = {-0.05, -0.05, -0.05};
  hs.hi = {1.05, 1.05, 1.05};
  hs.n = {nh, nh, nh};
  Mesh hex = make_box(hs);
  rotate(hex, 10.0 * M_PI / 180.0);
  bench("affine hexes (rotated grid, 6-plane path)", hex, tet, reps);

  Mesh warped = make_box(hs);
  perturb_interior(warped, -0.05, 1.05, 0.15 * 1.1 / nh, 2);
  bench("warped hexes (perturbed grid, 24-tet path)", warped, tet, reps);
  return 0;
}
