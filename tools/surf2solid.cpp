// surf2solid: closed solid bodies of a fracture scene, checked and meshed with gmsh.
//   surf2solid --scene benchmark2d -o solid.h5 --fluid-mesh channels.h5
//   surf2solid --scene rough3 main.h5 upper.h5 lower.h5 -o solid.h5
#include "app/scene_options.hpp"
#include "app/tool.hpp"
#include "io/output_file.hpp"
#include "rough/surface_io.hpp"
#include "solidgeo/scene.hpp"

using namespace fracfsi;

int main(int argc, char** argv) {
  Options opts("surf2solid", "--scene NAME [FRACTURE...] [options] -o SOLID.h5 [--fluid-mesh FLUID.h5]",
               "Builds the closed solid bodies of a fracture scene (blocks bounded by rough or flat fracture faces\n"
               "and flat sides), checks each body with CGAL (closed, outward oriented, free of self-intersections,\n"
               "pairwise disjoint) and meshes them with gmsh (triangles in 2D, tetrahedra in 3D) refined toward\n"
               "the fracture faces. Regions: one per body; boundaries: the box sides (left/right/bottom/top,\n"
               "front/back in 3D) and each body's fracture faces (e.g. top_body_fracture). Scenes: benchmark2d,\n"
               "benchmark3d (flat channels; --fluid-mesh writes the body-fitted channel mesh with inlet/outlet/\n"
               "walls) and rough3 (top body, wedge, bottom body with rough faces).");
  opts.positionals("FRACTURE", "rough3: main [upper-branch [lower-branch]] fracture surfaces: a synth-fracture .h5,\n"
                   "      a text file x,y,z_upper,z_lower, or UPPER,LOWER (text x,y,z / STL / PLY files each)", 0, 3);
  solid::declare_scene_options(opts);
  opts.output(true);
  opts.epilog("Layouts, defaults and names: docs/geometry.md.");
  return run_tool(argc, argv, opts, [&](Run& run) {
    // 0. Every output, checked before any work (distinct files and sidecars, writable directories).
    OutputPaths outputs{{"--output", opts.output_path()}};
    if (opts.has("fluid-mesh")) outputs.emplace_back("--fluid-mesh", opts.get("fluid-mesh"));
    run.outputs(outputs);
    // 1. Parse the scene and read the fracture surfaces.
    const solid::SceneRequest req = solid::scene_request_from_options(opts);
    const double scale = opts.get_double("input-scale");
    std::vector<rough::FracturePair> fractures;
    for (const auto& spec : opts.inputs()) {
      for (const auto& file : split(spec, ',')) run.input(file);
      fractures.push_back(rough::read_fracture(spec, scale));
      for (const auto* h : {&fractures.back().upper, &fractures.back().lower})
        if (!h->note.empty()) run.decide("surface " + h->source, h->note);
    }
    // 2. Build, check and mesh the bodies (and the benchmarks' channels).
    solid::SceneResult res = solid::build_scene(req, fractures, [&](const std::string& s) { run.log(s); });
    for (const auto& [what, choice] : res.decisions) run.decide(what, choice);
    for (const auto& c : res.checks) run.log(solid::check_line(c, req.scene == "benchmark2d" ? 2 : 3));
    // 3. Write the solid (and fluid) meshes.
    solid::write_solid(run.open(opts.output_path()).h5(), res);
    if (res.has_fluid) solid::write_fluid(run.open(opts.get("fluid-mesh")).h5(), res);
    run.commit();  // both files, or neither
    run.summary = "wrote " + opts.output_path() + (res.has_fluid ? " and " + opts.get("fluid-mesh") : std::string()) +
                  ": " + req.scene + ", " + res.summary;
  });
}
