// Benchmark of solid/ contact: two stacked 3D blocks of P1 tetrahedra with non-matching meshes
// on their common face (n and n+1 cells per side); the upper block's bottom is bent to a paraboloid
// (initial gap 2e-3 r^2 about the face centre) and its top pushed down by 5e-4, so the contact zone
// is a disc inside the face and the active set is found in several steps. For each size: nodes, dofs, contact nodes, mortar assembly,
// stiffness assembly, time per Newton step, total, iterations and peak memory (one process per size,
// so that the peak RSS is that size's).
// CSV on stdout (header first); bench/contact/run.sh runs it with one BLAS thread and writes the table.
//   build/bench/bench_contact              # sizes n = 8 12 18 26 44 (905 .. 93 000 nodes)
//   build/bench/bench_contact 10 20        # chosen sizes
//   build/bench/bench_contact --size 20    # one size, one line
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "../../tests/solid/contact_test_util.hpp"
#include "base/resources.hpp"
#include "solid/contact_problem.hpp"
#include "solid/mortar_pairs.hpp"

using namespace fracfsi;
using namespace fracfsi::solid;

namespace {

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

int one(int n) {
  const double t0 = now();
  Mesh m = test::two_blocks(3, n, n + 1, 0.0);
  const Bodies bodies = find_bodies(m);  // bend the upper block: y += 2e-3 r^2 (1 - s), s = height above its bottom / H
  for (Index p = 0; p < m.num_points(); ++p) {
    if (bodies.node_body[p] != 1) continue;
    const double r2 = std::pow(m.points(p, 0) - 0.5, 2) + std::pow(m.points(p, 2) - 0.5, 2);
    m.points(p, 1) += 2e-3 * r2 * (1 - (m.points(p, 1) - 0.5) / 0.5);
  }
  LoadCase loads;
  for (const char* s : {"bottom=free,0,free", "left=0,free,free", "front=free,free,0", "top=free,-5e-4,free"})
    loads.displace.push_back(parse_displacement("displace", s, 3));
  const std::vector<ContactPair> pairs{{"lower_top", "upper_bottom"}};
  const double t1 = now();
  const auto ops = assemble_contact_operators(m, pairs, "bench");
  const double t2 = now();
  ContactProblem pb(m);
  pb.setup(MaterialMap(m, Material{}), loads, pairs, ops);
  pb.assemble();
  const double t3 = now();
  pb.solve(NewtonOptions{}, [](int it, const NewtonStep& s) {
    if (std::getenv("BENCH_CONTACT_STEPS"))
      std::fprintf(stderr, "  step %d: %ld active, +%ld -%ld (extrapolated %ld), assembly %.3f s, factor %.3f s (%d), solve %.3f s "
                   "(%d CG), factor nnz %.3g\n", it, long(s.active), long(s.entered), long(s.left), long(s.extrapolated),
                   s.assembly_seconds, s.factor_seconds, s.factorizations, s.solve_seconds, s.linear_iterations,
                   s.factor_nonzeros);
  });
  const double t4 = now();
  const auto& h = pb.solution().history;
  double step = 0;
  for (const auto& s : h) step += s.seconds;
  int factorizations = 0, cg = 0;
  double factor_nnz = 0;
  for (const auto& s : h) factorizations += s.factorizations, cg += s.linear_iterations,
                          factor_nnz = std::max(factor_nnz, s.factor_nonzeros);
  std::printf("%ld,%ld,%zu,%.3f,%.3f,%.3f,%d,%d,%d,%.4g,%.3f,%.1f\n", long(m.num_points()), long(m.num_points() * 3),
              pb.contact().nodes.size(), t2 - t1, t3 - t2, step / double(h.size()), pb.solution().iterations,
              factorizations, cg, factor_nnz, t4 - t0, double(peak_rss_bytes()) / (1024.0 * 1024.0));
  std::fflush(stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--size") return one(std::atoi(argv[2]));
  std::vector<int> sizes;
  for (int i = 1; i < argc; ++i) sizes.push_back(std::atoi(argv[i]));
  if (sizes.empty()) sizes = {8, 12, 18, 26, 44};
  std::printf("nodes,dofs,contact_nodes,mortar_s,assembly_s,s_per_newton_step,newton_steps,factorizations,cg_iterations,"
              "factor_nnz,total_s,peak_MiB\n");
  std::fflush(stdout);
  int rc = 0;
  for (int n : sizes) {
    const std::string cmd = std::string(argv[0]) + " --size " + std::to_string(n);
    rc |= std::system(cmd.c_str());
  }
  return rc == 0 ? 0 : 1;
}
