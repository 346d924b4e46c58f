// box-mesh: a structured quadrilateral/hexahedral (or simplicial) box mesh with named sides.
//   box-mesh --dim 2 --size 0.01,0.005 --cells 80,40 -o fluid.h5
#include "app/tool.hpp"
#include "base/memory_limit.hpp"
#include "io/mesh_io.hpp"
#include "io/output_file.hpp"
#include "mesh/box.hpp"

using namespace fracfsi;

int main(int argc, char** argv) {
  Options opts("box-mesh", "--size LX,LY[,LZ] --cells NX,NY[,NZ] [options] -o OUT.h5",
               "Structured box mesh of quadrilaterals (2D) or hexahedra (3D), or of triangles/tetrahedra\n"
               "with --simplex. Sides are named left/right (x), bottom/top (y), front/back (z); the cells\n"
               "form the region 'domain'.");
  opts.option("size", "LX,LY[,LZ]", "box edge lengths in m; their count sets the dimension");
  opts.option("origin", "X,Y[,Z]", "lowest corner in m", "0,0,0");
  opts.option("cells", "NX,NY[,NZ]", "cells per direction");
  opts.flag("simplex", "split into triangles / tetrahedra (Kuhn subdivision)");
  opts.output(true);
  return run_tool(argc, argv, opts, [&](Run& run) {
    run.output();  // checked before any work
    // 1. Parse the box.
    if (!opts.has("size") || !opts.has("cells")) throw UsageError("need --size and --cells");
    auto size = opts.get_numbers("size");
    auto cells = opts.get_numbers("cells", int(size.size()));
    if (size.size() != 2 && size.size() != 3) throw UsageError("option '--size': give 2 or 3 lengths");
    auto origin = opts.get_numbers("origin");
    origin.resize(3, 0.0);
    BoxSpec spec;
    spec.dim = int(size.size());
    spec.simplex = opts.has("simplex");
    for (int d = 0; d < spec.dim; ++d) {
      if (!(size[d] > 0)) throw UsageError("option '--size': lengths must be positive");
      if (cells[d] < 1 || cells[d] > 1e6 || cells[d] != double(long(cells[d]))) throw UsageError("option '--cells': integers from 1 to 1e6 expected");
      spec.lo[d] = origin[d], spec.hi[d] = origin[d] + size[d], spec.n[d] = int(cells[d]);
    }
    // 2. The memory, estimated before any allocation.
    require_memory(box_memory_bytes(spec), "the box of " + opts.get("cells") + " cells",
                   "give fewer --cells or raise --max-memory");
    // 3. Mesh it.
    set_stage("meshing the box of " + opts.get("cells") + " cells");  // named by a std::bad_alloc
    Mesh m = make_box(spec);
    // 4. Write it.
    set_stage("writing " + opts.output_path());
    OutputFile& out = run.open(opts.output_path());
    write_mesh(out.h5(), m);
    run.commit();
    run.summary = "wrote " + opts.output_path() + ": " + std::to_string(m.num_points()) + " points, " +
                  std::to_string(m.num_cells()) + " " + cell_type_name(m.cell_block().type) + " cells";
  });
}
