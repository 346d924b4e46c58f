// Cut-cell geometry benchmark (lib/transfer/cut_cells.hpp, compute_cut_cells) against the volume
// transfer assembly (assemble_volume_transfer) on the same mesh pairs (bench_geometry.hpp): the Q1
// background grid is the fluid mesh, the rotated simplex box the solid. The ratio cut / transfer
// tells what the cut-cell setup costs next to the paper's coupling operator.
//
// --coarsen c makes the fluid grid c times coarser (nb = 2n / c cells per direction): the solid is
// then c times finer than the fluid, which is where the fluid part of a cell fragments into many
// convex pieces; the piece count (sub-simplices per cut cell) is reported.
// Measured per repetition (median of --reps): process CPU time of each call. Output: one CSV row
// on stdout (--header first prints the header row), a summary on stderr.
// Usage: bench_cut_cells [--dim 2|3] [--n N] [--coarsen C] [--reps R] [--geometry cross|inside] [--header]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench_mesh.hpp"
#include "geom/simplex_quadrature.hpp"
#include "mesh/box.hpp"
#include "transfer/cut_cells.hpp"
#include "transfer/transfer.hpp"

using namespace fracfsi;
namespace fb = fracfsi_bench;
using fb::cpu_now;
using fb::median;
using fb::to_mesh;

namespace {

const char* kHeader =
    "dim,geometry,n,coarsen,fluid_cells,solid_cells,reps,cut_cpu_s,transfer_cpu_s,ratio,cut_cells,solid_cells_inactive,"
    "cut_cells_per_s,simplices_per_cut_cell,volume_points,wall_points,ghost_faces,fluid_volume,fluid_volume_exact,"
    "rel_err,wall_measure";

}  // namespace

int main(int argc, char** argv) {
  int dim = 3, n = 8, reps = 3, coarsen = 1;
  std::string geometry = "cross";
  bool header = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "bench_cut_cells: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--dim") dim = std::atoi(next().c_str());
    else if (a == "--n") n = std::atoi(next().c_str());
    else if (a == "--coarsen") coarsen = std::max(1, std::atoi(next().c_str()));
    else if (a == "--reps") reps = std::max(1, std::atoi(next().c_str()));
    else if (a == "--geometry") geometry = next();
    else if (a == "--header") header = true;
    else if (a == "--csv-header") {
      std::printf("%s\n", kHeader);
      return 0;
    } else {
      std::fprintf(stderr,
                   "usage: bench_cut_cells [--dim 2|3] [--n N] [--coarsen C] [--reps R] [--geometry cross|inside] "
                   "[--header]\n");
      return 2;
    }
  }
  if (header) std::printf("%s\n", kHeader);
  const fb::Geometry g = fb::parse_geometry(dim, n, geometry);
  const int nb = std::max(1, g.nb() / coarsen);
  BoxSpec bs;
  bs.dim = dim;
  bs.n = {nb, nb, dim == 3 ? nb : 1};
  const Mesh fluid = make_box(bs);
  const Mesh solid = to_mesh(fb::immersed_mesh(g));
  const double exact = 1.0 - fb::exact_overlap(g);

  std::vector<double> tc, tt;
  CutCells cc;
  for (int r = 0; r < reps; ++r) {
    double c0 = cpu_now();
    cc = compute_cut_cells(fluid, solid);
    tc.push_back(cpu_now() - c0);
    c0 = cpu_now();
    const TransferOperator op = assemble_volume_transfer(fluid, solid, TransferOptions{});
    tt.push_back(cpu_now() - c0);
  }
  const double t_cut = median(tc), t_tr = median(tt);
  const Index ncut = cc.count(CutState::Cut);
  const int rule = dim == 3 ? geom::tet_rule(CutOptions{}.volume_order).size()
                            : geom::triangle_rule(CutOptions{}.volume_order).size();
  const double simplices = double(cc.volume.size()) / rule / double(std::max<Index>(1, ncut));
  std::printf("%d,%s,%d,%d,%lld,%lld,%d,%.6g,%.6g,%.4g,%lld,%lld,%.6g,%.4g,%zu,%zu,%zu,%.17g,%.17g,%.3e,%.17g\n", dim,
              geometry.c_str(), n, coarsen, (long long)fluid.num_cells(), (long long)solid.num_cells(), reps, t_cut,
              t_tr, t_cut / t_tr, (long long)ncut, (long long)cc.count(CutState::Solid), double(ncut) / t_cut,
              simplices, cc.volume.size(), cc.wall.size(), cc.ghost_faces.size(), cc.fluid_volume, exact,
              (cc.fluid_volume - exact) / exact, cc.wall_measure);
  std::fprintf(stderr,
               "cut cells %dD %s n=%d coarsen=%d: %lld fluid x %lld solid cells: %.3f s CPU (transfer %.3f s, ratio "
               "%.2f), %lld cut / %lld solid cells, %.0f cut cells/s, %.1f simplices per cut cell, fluid volume rel. "
               "error %.1e\n",
               dim, geometry.c_str(), n, coarsen, (long long)fluid.num_cells(), (long long)solid.num_cells(), t_cut, t_tr,
               t_cut / t_tr, (long long)ncut, (long long)cc.count(CutState::Solid), double(ncut) / t_cut, simplices,
               (cc.fluid_volume - exact) / exact);
  return 0;
}
