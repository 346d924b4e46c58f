// assemble-transfer: variational transfer operators T = D^-1 B between non-matching meshes
// (paper Sec. "Variational Transfer Operators"), volume (solid <-> fluid) or surface (mortar).
//   assemble-transfer solid.h5 fluid.h5 -o T.h5 --field ones
//   assemble-transfer solid.h5 solid.h5 --src-boundary top_face --dst-boundary bottom_face -o TC.h5
#include <algorithm>

#include "base/format.hpp"
#include "app/side_names.hpp"
#include "app/tool.hpp"
#include "io/mesh_io.hpp"
#include "io/output_file.hpp"
#include "transfer/transfer_io.hpp"

using namespace fracfsi;

namespace {
// Under MPI: how the pairs were distributed (docs/scale.md, "Parallel transfer assembly").
void log_distribution(const Run& run, const TransferStats& s) {
  if (s.ranks < 2) return;
  std::string pairs, secs;
  for (std::size_t r = 0; r < s.candidate_pairs_per_rank.size(); ++r) {
    pairs += (r ? ", " : "") + format_number(s.candidate_pairs_per_rank[r], 10);
    secs += (r ? ", " : "") + format_number(s.seconds_per_rank[r], 3);
  }
  run.log(std::to_string(s.ranks) + " ranks: candidate pairs " + pairs + "; seconds " + secs + " (assembly " +
          format_number(s.seconds, 3) + " s on the slowest rank)");
}
}  // namespace

int main(int argc, char** argv) {
  Options opts("assemble-transfer", "SRC DST -o OUT.h5 [options]",
               "Assembles B (int phi^SRC_i psi_k), D (int phi^DST_j psi_k) and T = D^-1 B from the P1/Q1 space\n"
               "of SRC to that of DST, with exact element intersections. Volume transfer by default;\n"
               "surface (mortar) transfer between --src-boundary (mortar side) and --dst-boundary\n"
               "(non-mortar side, carrying the multiplier), with the discrete gap and normals.\n"
               "OUT holds the DST mesh, the operators, the field `covered` and projected fields.");
  opts.positionals("SRC DST", "source and destination meshes (.h5 or .msh)", 2, 2);
  opts.output(true);
  opts.option("multiplier", "dual|l2", "multiplier space: dual (biorthogonal, D diagonal, T stored) or l2", "dual");
  opts.option("src-region", "NAME", "restrict the source volume to a region");
  opts.option("dst-region", "NAME", "restrict the destination volume to a region");
  opts.option("src-boundary", "NAME", "surface transfer: the mortar boundary of SRC");
  opts.option("dst-boundary", "NAME", "surface transfer: the non-mortar boundary of DST");
  opts.option("field", "NAME", "project a point field of SRC into OUT; 'ones' writes the indicator T.1 "
              "(eq_indicator)", "", true);
  opts.option("quadrature-order", "N", "polynomial degree integrated exactly on intersections (-1: exact "
              "for the integrands)", "-1");
  opts.option("search-distance", "D", "surface transfer: how far along the normal to look, m (-1: half "
              "the size of the two boundaries)", "-1");
  return run_tool(argc, argv, opts, [&](Run& run) {
    run.output();  // checked before any work
    // 1. Read the two meshes.
    const std::string src_path = run.input(opts.inputs()[0]), dst_path = run.input(opts.inputs()[1]);
    Mesh src = read_mesh(src_path), dst = read_mesh(dst_path);
    add_axis_sides(src, opts);
    add_axis_sides(dst, opts);
    const bool surface = opts.has("src-boundary") || opts.has("dst-boundary");
    if (surface && !(opts.has("src-boundary") && opts.has("dst-boundary")))
      throw UsageError("surface transfer needs both --src-boundary and --dst-boundary");
    const std::string mult = opts.get("multiplier");
    if (mult != "dual" && mult != "l2") throw UsageError("option '--multiplier': expected dual or l2, got '" + mult + "'");
    OutputFile& out = run.open(opts.output_path());
    write_mesh(out.h5(), dst);

    if (surface) {
      // 2a. Mortar operator T_C, gap and normals on the non-mortar boundary.
      if (mult != "dual") throw UsageError("surface transfer uses dual multipliers only");
      boundary_facets(src, opts.get("src-boundary"), src_path);  // unknown names: exit 2 naming the file
      boundary_facets(dst, opts.get("dst-boundary"), dst_path);
      MortarOptions mo;
      mo.mortar_boundary = opts.get("src-boundary");
      mo.nonmortar_boundary = opts.get("dst-boundary");
      mo.quadrature_order = int(opts.get_int("quadrature-order"));
      mo.search_distance = opts.get_double("search-distance");
      const MortarOperator op = assemble_mortar(src, dst, mo);
      log_distribution(run, op.stats);
      if (op.stats.intersecting_pairs == 0)
        throw SolverError("the projection of '" + mo.nonmortar_boundary + "' onto '" + mo.mortar_boundary +
                          "' found nothing (check the boundary names, orientation and --search-distance)");
      write_mortar(out.h5(), op, dst.num_points(), src.num_points(), dst.dim,
                   {src_path + ":P1 trace:" + mo.mortar_boundary, dst_path + ":P1 trace:" + mo.nonmortar_boundary});
      run.commit();
      run.summary = "mortar " + mo.nonmortar_boundary + " -> " + mo.mortar_boundary + ": " +
                    std::to_string(op.nonmortar_nodes.size()) + " x " + std::to_string(op.mortar_nodes.size()) +
                    ", " + std::to_string(op.stats.intersecting_pairs) + " facet pairs, area " +
                    std::to_string(op.stats.overlap_measure) + " m^" + std::to_string(dst.dim - 1);
      return;
    }

    // 2b. Volume operator.
    TransferOptions to;
    to.multiplier = mult == "dual" ? Multiplier::Dual : Multiplier::L2;
    to.src_region = opts.get("src-region");
    to.dst_region = opts.get("dst-region");
    to.quadrature_order = int(opts.get_int("quadrature-order"));
    if (!to.src_region.empty()) region_cells(src, to.src_region, src_path);
    if (!to.dst_region.empty()) region_cells(dst, to.dst_region, dst_path);
    const TransferOperator op = assemble_volume_transfer(src, dst, to);
    log_distribution(run, op.stats);
    write_transfer(out.h5(), op, {src_path + ":P1/Q1" + (to.src_region.empty() ? "" : ":" + to.src_region),
                                  dst_path + ":P1/Q1" + (to.dst_region.empty() ? "" : ":" + to.dst_region)});

    // 3. Projected fields: 'ones' -> indicator T.1 (eq_indicator), others from SRC's /fields.
    for (const auto& name : opts.get_all("field")) {
      Field f;
      if (name == "ones") {
        f = {"indicator", Location::Point, "1", op.apply(Eigen::MatrixXd::Ones(src.num_points(), 1))};
      } else {
        if (!h5::is_hdf5(src_path)) throw InputError(src_path + ": --field " + name + ": a .msh file has no fields");
        const Field in = read_field(h5::File::open_read(src_path), name, src);
        if (in.location != Location::Point) throw InputError(src_path + ": /fields/" + name + ": only point fields can be projected");
        f = {name, Location::Point, in.units, op.apply(in.values)};
      }
      write_field(out.h5(), f);
    }
    run.commit();
    const Index uncovered = Index(std::count(op.covered.begin(), op.covered.end(), 0));
    run.summary = "T " + std::to_string(op.B.rows()) + " x " + std::to_string(op.B.cols()) + ", nnz " +
                  std::to_string(op.B.nonZeros()) + ", " + std::to_string(op.stats.intersecting_pairs) + " of " +
                  std::to_string(op.stats.candidate_pairs) + " candidate pairs intersect, overlap " +
                  std::to_string(op.stats.overlap_measure) + " m^" + std::to_string(dst.dim) + ", " +
                  std::to_string(uncovered) + " uncovered nodes";
  });
}
