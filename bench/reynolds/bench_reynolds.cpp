// Benchmark of reynolds/: the Reynolds equation on a synth-fracture aperture grid (0.1 m square,
// D = 2.5, roughness std 1e-3 m, mean aperture 5e-4 m: ~7 % contact) of n x n nodes, flow xmin->xmax.
// For each size: nodes, unknowns, contact fraction, islands, then the medians over 3 solves of the
// assembly (contact, components, P1 matrix), CHOLMOD factorization, triangular solves, the whole
// solve_reynolds call (wall and process CPU seconds) and its CPU time per unknown; peak memory of
// the process (one process per size).
// CSV on stdout (header first); bench/reynolds/run.sh runs it with one BLAS thread.
//   build/bench/bench_reynolds                # n = 100 317 1000 (1e4, 1e5, 1e6 nodes)
//   build/bench/bench_reynolds 200 400        # chosen sizes
//   build/bench/bench_reynolds --size 317     # one size, one line
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "base/resources.hpp"
#include "mesh/box.hpp"
#include "reynolds/reynolds_solver.hpp"
#include "rough/spectral.hpp"

using namespace fracfsi;

namespace {

double cpu() { return double(std::clock()) / CLOCKS_PER_SEC; }

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

int one(int n) {
  rough::SynthParams p;
  p.nx = p.ny = n;
  p.mean_aperture = 5e-4;
  const rough::SurfacePairGrid g = rough::synthesize_pair(p);
  const std::vector<double> a = rough::clipped_aperture(g);
  BoxSpec b;
  b.dim = 2;
  b.hi = {p.lx, p.ly, 0};
  b.n = {n - 1, n - 1, 1};
  b.simplex = true;
  FractureSurface s;
  s.mesh = triangulate_surface(make_box(b), "bench");  // node i + n j: the grid order of g
  s.aperture = Eigen::Map<const Eigen::VectorXd>(a.data(), Eigen::Index(a.size()));
  ReynoldsParameters prm;
  ReynoldsBoundaryConditions bc;
  bc.pressure = {{"left", 1.0}, {"right", 0.0}};
  std::vector<double> total, total_cpu, factor, solve, assembly;
  ReynoldsSolution sol;
  for (int r = 0; r < 3; ++r) {
    const double t0 = now(), c0 = cpu();
    sol = solve_reynolds(s, prm, bc, "bench");
    const double t = now() - t0;
    total_cpu.push_back(cpu() - c0);
    total.push_back(t);
    factor.push_back(sol.solve.setup_seconds);
    solve.push_back(sol.solve.seconds);
    assembly.push_back(t - sol.solve.setup_seconds - sol.solve.seconds);
  }
  const double tt = median(total), tc = median(total_cpu);
  std::printf("%ld,%ld,%.4f,%ld,%.4f,%.4f,%.4f,%.4f,%.4f,%.3g,%.1e,%.1e,%.1f\n", long(s.mesh.num_points()),
              long(sol.unknowns), sol.contact_fraction, long(sol.islands), median(assembly), median(factor),
              median(solve), tt, tc, 1e6 * tc / double(sol.unknowns), sol.imbalance, sol.solve.residual,
              double(peak_rss_bytes()) / (1024.0 * 1024.0));
  std::fflush(stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--size") return one(std::atoi(argv[2]));
  std::vector<int> sizes;
  for (int i = 1; i < argc; ++i) sizes.push_back(std::atoi(argv[i]));
  if (sizes.empty()) sizes = {100, 317, 1000};
  std::printf("nodes,unknowns,contact_fraction,islands,assembly_s,factor_s,solve_s,total_s,total_cpu_s,cpu_us_per_unknown,"
              "imbalance,residual,peak_MiB\n");
  std::fflush(stdout);
  int rc = 0;
  for (int n : sizes) {
    const std::string cmd = std::string(argv[0]) + " --size " + std::to_string(n);
    rc |= std::system(cmd.c_str());
  }
  return rc == 0 ? 0 : 1;
}
