// Assembly benchmark of the volume transfer operator (lib/transfer, assemble_volume_transfer) on
// the mesh pairs of bench_geometry.hpp: a Q1 background grid (source V, quads/hexes) and a
// rotated P1 simplex box (destination W, triangles/tets) of matching cell size, 2D and 3D.
// One process = one mesh pair; scripts/bench.sh runs the sizes, the deal.II peer
// (dealii/dealii_coupling.cc) on the same meshes, the fits and the ratios.
//
// Measured per repetition (median of --reps reported): process CPU time and wall time of the
// whole assemble_volume_transfer call (search + intersections + quadrature + B, D assembly),
// plus the library's own split (stats.seconds_*: wall clock, taken inside the library). CPU
// time is the headline figure: the build machine is shared, and the wall clock would also
// measure the neighbours. Memory: resident set
// after the meshes are built (setup) and the process peak (getrusage ru_maxrss).
// Accuracy: overlap = sum of B's entries (= sum of all intersection measures) against the exact
// overlap; moment = sum_ki B_ki f(x_i) = int_overlap I_h f for f = |x|^2 on the background nodes.
//
// Output: one CSV row on stdout (--header prints the header row first); a human summary on stderr.
// Usage: bench_transfer [--dim 2|3] [--n N] [--reps R] [--geometry cross|inside]
//                       [--multiplier l2|dual] [--header]
//        bench_transfer --csv-header      (the header row only)
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "bench_mesh.hpp"
#include "mesh/box.hpp"
#include "transfer/transfer.hpp"

using namespace fracfsi;
namespace fb = fracfsi_bench;
using fb::cpu_now;
using fb::median;
using fb::to_mesh;

namespace {

double wall_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
double rss_mib() {  // current resident set
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::atof(line.c_str() + 6) / 1024.0;
  return 0;
}
double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;
}

const char* kHeader =
    "tool,dim,geometry,n,src_cells,dst_cells,variant,reps,cpu_s,wall_s,cpu_min_s,search_s,intersection_s,"
    "assembly_s,candidate_pairs,intersecting_pairs,pairs_per_s,qpoints,overlap,overlap_exact,overlap_rel_err,"
    "moment,rss_setup_mib,rss_peak_mib";

}  // namespace

int main(int argc, char** argv) {
  int dim = 3, n = 8, reps = 3;
  std::string geometry = "cross", mult = "l2";
  bool header = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) { std::fprintf(stderr, "bench_transfer: %s needs a value\n", a.c_str()); std::exit(2); }
      return argv[++i];
    };
    if (a == "--dim") dim = std::atoi(next().c_str());
    else if (a == "--n") n = std::atoi(next().c_str());
    else if (a == "--reps") reps = std::max(1, std::atoi(next().c_str()));
    else if (a == "--geometry") geometry = next();
    else if (a == "--multiplier") mult = next();
    else if (a == "--header") header = true;
    else if (a == "--csv-header") { std::printf("%s\n", kHeader); return 0; }
    else {
      std::fprintf(stderr,
                   "usage: bench_transfer [--dim 2|3] [--n N] [--reps R] [--geometry cross|inside] "
                   "[--multiplier l2|dual] [--header]\n");
      return 2;
    }
  }
  if (header) std::printf("%s\n", kHeader);
  if (mult != "l2" && mult != "dual") { std::fprintf(stderr, "bench_transfer: --multiplier l2|dual\n"); return 2; }
  const fb::Geometry g = fb::parse_geometry(dim, n, geometry);
  const double exact = fb::exact_overlap(g);

  BoxSpec bs;
  bs.dim = dim;
  bs.n = {g.nb(), g.nb(), dim == 3 ? g.nb() : 1};
  const Mesh src = make_box(bs);
  const Mesh dst = to_mesh(fb::immersed_mesh(g));
  Eigen::VectorXd f(src.num_points());
  for (Index p = 0; p < src.num_points(); ++p) f(p) = fb::moment_field(&src.points(p, 0), dim);
  const double rss_setup = rss_mib();

  TransferOptions opt;
  opt.multiplier = mult == "l2" ? Multiplier::L2 : Multiplier::Dual;
  std::vector<double> cpu, wall, ts, ti, ta;
  TransferStats st;
  double moment = 0;
  for (int r = 0; r < reps; ++r) {
    const double c0 = cpu_now(), w0 = wall_now();
    const TransferOperator op = assemble_volume_transfer(src, dst, opt);
    cpu.push_back(cpu_now() - c0);
    wall.push_back(wall_now() - w0);
    st = op.stats;
    ts.push_back(st.seconds_search), ti.push_back(st.seconds_intersection), ta.push_back(st.seconds_assembly);
    moment = (op.B * f).sum();
  }
  const double t = median(cpu);
  const double rel = (st.overlap_measure - exact) / exact;
  std::printf("fracfsi,%d,%s,%d,%lld,%lld,%s,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%lld,%lld,%.6g,,%.17g,%.17g,%.3e,%.17g,%.1f,%.1f\n",
              dim, geometry.c_str(), n, (long long)src.num_cells(), (long long)dst.num_cells(), mult.c_str(), reps, t,
              median(wall), *std::min_element(cpu.begin(), cpu.end()), median(ts), median(ti), median(ta),
              (long long)st.candidate_pairs, (long long)st.intersecting_pairs, double(st.intersecting_pairs) / t,
              st.overlap_measure, exact, rel, moment, rss_setup, peak_rss_mib());
  std::fprintf(stderr,
               "fracfsi %dD %s n=%d: %lld src x %lld dst cells, %s: %.3f s CPU (%.3f s wall) median of %d "
               "[search %.3f, intersection %.3f, assembly %.3f], %lld candidate / %lld intersecting pairs, "
               "%.0f pairs/s, overlap rel. error %.1e, peak RSS %.0f MiB\n",
               dim, geometry.c_str(), n, (long long)src.num_cells(), (long long)dst.num_cells(), mult.c_str(), t,
               median(wall), reps, median(ts), median(ti), median(ta), (long long)st.candidate_pairs,
               (long long)st.intersecting_pairs, double(st.intersecting_pairs) / t, rel, peak_rss_mib());
  return 0;
}
