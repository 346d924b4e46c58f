// mesh-convert: any mesh fracfsi reads (gmsh .msh 2.2/4.1, fracfsi .h5) into the HDF5 contract.
//   mesh-convert channels.msh -o channels.h5
#include "app/tool.hpp"
#include "io/mesh_io.hpp"
#include "io/output_file.hpp"

using namespace fracfsi;

int main(int argc, char** argv) {
  Options opts("mesh-convert", "MESH -o OUT.h5",
               "Reads a gmsh .msh (format 2.2 or 4.1; physical groups become named regions and boundaries)\n"
               "or a fracfsi .h5 mesh, validates it and writes it in the fracfsi HDF5 layout with an XDMF\n"
               "sidecar. Other formats: `meshio convert IN OUT.msh` first.");
  opts.positionals("MESH", "input mesh (.msh or .h5)", 1, 1);
  opts.output(true);
  return run_tool(argc, argv, opts, [&](Run& run) {
    run.output();  // checked before any work
    // 1. Read and validate.
    Mesh m = read_mesh(run.input(opts.inputs()[0]));
    // 2. Write.
    OutputFile& out = run.open(opts.output_path());
    write_mesh(out.h5(), m);
    run.commit();
    run.summary = "wrote " + opts.output_path() + ": " + std::to_string(m.num_points()) + " points, " +
                  std::to_string(m.num_cells()) + " cells, " + std::to_string(m.regions.size()) + " regions, " +
                  std::to_string(m.boundaries.size()) + " boundaries";
  });
}
