// fracfsi-info: describe a fracfsi .h5 file (mesh, fields, operators, results, provenance) or a mesh.
//   fracfsi-info fluid.h5
#include <iostream>

#include "app/tool.hpp"
#include "io/describe.hpp"

using namespace fracfsi;

int main(int argc, char** argv) {
  Options opts("fracfsi-info", "FILE...",
               "Mesh statistics (counts by type, bounding box, measures, quality, regions, boundaries),\n"
               "fields, operators (shape, nnz, row sums), results and provenance of fracfsi files.");
  opts.positionals("FILE", "fracfsi .h5 files or .msh meshes", 1, 1000);
  return run_tool(argc, argv, opts, [&](Run& run) {
    for (const auto& path : opts.inputs()) std::cout << describe_file(run.input(path)) << "\n";
    run.summary = "described " + std::to_string(opts.inputs().size()) + " file(s)";
  });
}
