// deal.II peer of bench_transfer: NonMatching::create_coupling_mass_matrix (deal.II 9.4) on the
// mesh pairs of ../bench_geometry.hpp. deal.II couples an immersed space to a background space by
// quadrature on the immersed cells: the quadrature points of every immersed cell are located in
// the background (GridTools::compute_point_locations, R-tree of background cell boxes + inverse
// mapping); points outside the background are silently dropped (9.4 documentation of
// compute_point_locations). No cell intersections are computed.
//
//   background ("space")   FE_Q<d>(1) on GridGenerator::subdivided_hyper_rectangle (quads/hexes)
//   immersed               FE_SimplexP<d>(1) + MappingFE on the same triangles/Kuhn tetrahedra as
//                          bench_transfer (built from the shared vertex/cell lists)
//   quadrature             QGaussSimplex<d>(q) on the immersed cells, q = --q (default 2)
//
// Timed per repetition (process CPU and wall): a new GridTools::Cache, the sparsity pattern
// (create_coupling_sparsity_pattern, which builds the cache's R-tree and locates the points),
// SparsityPattern/SparseMatrix set-up, and create_coupling_mass_matrix (locates the points
// again). That is what a user needs to obtain the matrix, like one assemble_volume_transfer call.
// CSV columns shared with bench_transfer; here search_s = sparsity pattern (incl. R-tree),
// assembly_s = create_coupling_mass_matrix, intersection_s = 0, *_pairs = 0 (no cell pairs),
// qpoints = immersed quadrature points; overlap = sum of all entries of the coupling mass matrix.
//
// Usage: dealii_coupling [--dim 2|3] [--n N] [--reps R] [--geometry cross|inside] [--q Q]
#include <deal.II/base/function.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_simplex_p.h>
#include <deal.II/fe/mapping_fe.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools_cache.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>
#include <deal.II/non_matching/coupling.h>
#include <deal.II/numerics/vector_tools.h>
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "bench_geometry.hpp"

using namespace dealii;
namespace fb = fracfsi_bench;

namespace {

double cpu_now() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}
double wall_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}
double rss_mib() {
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

template <int dim>
class MomentField : public Function<dim> {
 public:
  double value(const Point<dim>& p, const unsigned int = 0) const override {
    double x[3] = {0, 0, 0};
    for (int a = 0; a < dim; ++a) x[a] = p[a];
    return fb::moment_field(x, dim);
  }
};

template <int dim>
int run(const fb::Geometry& g, int reps, int q, const std::string& geometry) {
  const double exact = fb::exact_overlap(g);

  Triangulation<dim> space;
  Point<dim> lo, hi;
  for (int a = 0; a < dim; ++a) hi[a] = 1.0;
  GridGenerator::subdivided_hyper_rectangle(space, std::vector<unsigned int>(dim, unsigned(g.nb())), lo, hi);
  FE_Q<dim> space_fe(1);
  DoFHandler<dim> space_dh(space);
  space_dh.distribute_dofs(space_fe);
  const MappingQ1<dim> space_mapping;

  Triangulation<dim> immersed;
  {
    const fb::SimplexMesh s = fb::immersed_mesh(g);
    std::vector<Point<dim>> vertices(s.points.size());
    for (size_t p = 0; p < s.points.size(); ++p)
      for (int a = 0; a < dim; ++a) vertices[p][a] = s.points[p][a];
    std::vector<CellData<dim>> cells(size_t(s.num_cells()), CellData<dim>(dim + 1));
    for (size_t c = 0; c < cells.size(); ++c)
      for (int a = 0; a <= dim; ++a) cells[c].vertices[a] = unsigned(s.cells[c * (dim + 1) + a]);
    immersed.create_triangulation(vertices, cells, SubCellData());
  }
  FE_SimplexP<dim> immersed_fe(1);
  const MappingFE<dim> immersed_mapping(FE_SimplexP<dim>(1));
  DoFHandler<dim> immersed_dh(immersed);
  immersed_dh.distribute_dofs(immersed_fe);
  const QGaussSimplex<dim> quad{static_cast<unsigned int>(q)};

  Vector<double> f(space_dh.n_dofs());
  VectorTools::interpolate(space_mapping, space_dh, MomentField<dim>(), f);
  const double rss_setup = rss_mib();

  std::vector<double> cpu, wall, tsp, tmat;
  double overlap = 0, moment = 0;
  for (int r = 0; r < reps; ++r) {
    const double c0 = cpu_now(), w0 = wall_now();
    GridTools::Cache<dim, dim> cache(space, space_mapping);
    DynamicSparsityPattern dsp(space_dh.n_dofs(), immersed_dh.n_dofs());
    NonMatching::create_coupling_sparsity_pattern(cache, space_dh, immersed_dh, quad, dsp,
                                                  AffineConstraints<double>(), ComponentMask(),
                                                  ComponentMask(), immersed_mapping);
    SparsityPattern sp;
    sp.copy_from(dsp);
    SparseMatrix<double> M(sp);
    const double c1 = cpu_now();
    NonMatching::create_coupling_mass_matrix(cache, space_dh, immersed_dh, quad, M, AffineConstraints<double>(),
                                             ComponentMask(), ComponentMask(), immersed_mapping);
    const double c2 = cpu_now();
    cpu.push_back(c2 - c0);
    wall.push_back(wall_now() - w0);
    tsp.push_back(c1 - c0);
    tmat.push_back(c2 - c1);
    // overlap = 1^T M 1, moment = f^T M 1 (M: n_space x n_immersed)
    Vector<double> ones(immersed_dh.n_dofs()), Mone(space_dh.n_dofs());
    ones = 1.0;
    M.vmult(Mone, ones);
    overlap = 0;
    for (double v : Mone) overlap += v;
    moment = f * Mone;
  }
  const double t = median(cpu);
  const long long nq = (long long)immersed.n_active_cells() * (long long)quad.size();
  std::printf("dealii,%d,%s,%d,%u,%u,q%d,%d,%.6g,%.6g,%.6g,%.6g,0,%.6g,0,0,0,%lld,%.17g,%.17g,%.3e,%.17g,%.1f,%.1f\n",
              dim, geometry.c_str(), g.n, space.n_active_cells(), immersed.n_active_cells(), q, reps, t,
              median(wall), *std::min_element(cpu.begin(), cpu.end()), median(tsp), median(tmat), nq, overlap,
              exact, (overlap - exact) / exact, moment, rss_setup, peak_rss_mib());
  std::fprintf(stderr,
               "deal.II %dD %s n=%d: %u background x %u immersed cells, QGaussSimplex(%d) = %u points/cell: "
               "%.3f s CPU (%.3f s wall) median of %d [sparsity %.3f, matrix %.3f], overlap rel. error %.2e, "
               "peak RSS %.0f MiB\n",
               dim, geometry.c_str(), g.n, space.n_active_cells(), immersed.n_active_cells(), q, quad.size(), t,
               median(wall), reps, median(tsp), median(tmat), (overlap - exact) / exact, peak_rss_mib());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // One MPI rank, one thread: the comparison is on one core.
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  int dim = 3, n = 8, reps = 3, q = 2;
  std::string geometry = "cross";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) { std::fprintf(stderr, "dealii_coupling: %s needs a value\n", a.c_str()); std::exit(2); }
      return argv[++i];
    };
    if (a == "--dim") dim = std::atoi(next().c_str());
    else if (a == "--n") n = std::atoi(next().c_str());
    else if (a == "--reps") reps = std::max(1, std::atoi(next().c_str()));
    else if (a == "--geometry") geometry = next();
    else if (a == "--q") q = std::atoi(next().c_str());
    else {
      std::fprintf(stderr, "usage: dealii_coupling [--dim 2|3] [--n N] [--reps R] [--geometry cross|inside] [--q Q]\n");
      return 2;
    }
  }
  const fb::Geometry g = fb::parse_geometry(dim, n, geometry);
  return dim == 2 ? run<2>(g, reps, q, geometry) : run<3>(g, reps, q, geometry);
}
