#include "app/scene_options.hpp"

#include <cmath>

#include "base/error.hpp"

namespace fracfsi::solid {

void declare_scene_options(Options& o) {
  o.option("scene", "NAME", "benchmark2d, benchmark3d or rough3 (docs/geometry.md)");
  o.option("size", "LX,LY[,LZ]",
           "box in m (default: benchmark2d 0.01,0.005; benchmark3d 0.01,0.005,0.005 with y the extrusion width;\n"
           "      rough3 0.096,0.044,0.044)");
  o.option("aperture", "A", "benchmarks: width of the three channels in m", "3e-4");
  o.option("intersection-x", "X", "x in m where the branches meet the main fracture (default: benchmarks 0.002, rough3 0.4 LX)");
  o.option("branch-angles", "UP,LOW", "degrees between main fracture and upper / lower branch (default: benchmarks 30,40;\n"
           "      rough3 15,15)");
  o.option("h-fracture", "H", "mesh size on the fracture faces in m (default: benchmark2d 1e-4, benchmark3d 1.5e-4,\n"
           "      rough3 1e-3; rough3's rough faces are triangulated on a grid of this spacing)");
  o.option("h-far", "H", "mesh size far from the fractures in m (default: benchmarks 5e-4, rough3 4e-3)");
  o.option("grading", "G", "growth of the mesh size per distance from the fractures", "0.3");
  o.option("fluid-mesh", "FILE.h5", "benchmarks: also write the body-fitted fluid mesh of the channels (boundaries inlet,\n"
           "      outlet, walls)");
  o.option("h-fluid", "H", "mesh size of the body-fitted fluid mesh in m (default: aperture/4 in 2D, aperture/3 in 3D)");
  o.option("min-aperture", "A", "rough3: smallest gap kept between touching fracture walls in m", "1e-5");
  o.option("wedge-tip-thickness", "T", "rough3: the wedge ends where it gets thinner than T, in m (default: 2 h-fracture)");
  o.option("surface-origin", "X0,Y0", "rough3: surface coordinates of the box corner (0,0) (default: the main surfaces' corner)");
  o.option("input-scale", "F", "factor applied to text/STL/PLY surface coordinates (1e-3 for mm)", "1");
  o.flag("gmsh-verbose", "show gmsh's own log");
}

SceneRequest scene_request_from_options(const Options& o) {
  SceneRequest r;
  if (!o.has("scene")) throw UsageError("need --scene (benchmark2d, benchmark3d or rough3)");
  r.scene = o.get("scene");
  if (r.scene != "benchmark2d" && r.scene != "benchmark3d" && r.scene != "rough3")
    throw UsageError("option '--scene': unknown scene '" + r.scene + "' (benchmark2d, benchmark3d, rough3)");
  const bool b2 = r.scene == "benchmark2d", b3 = r.scene == "benchmark3d", bench = b2 || b3;
  r.size = o.has("size") ? o.get_numbers("size", b2 ? 2 : 3)
                         : (b2 ? std::vector<double>{0.01, 0.005}
                               : b3 ? std::vector<double>{0.01, 0.005, 0.005} : std::vector<double>{0.096, 0.044, 0.044});
  for (double v : r.size)
    if (!(v > 0) || !std::isfinite(v)) throw UsageError("option '--size': lengths must be positive");
  r.aperture = o.get_double("aperture");
  if (o.has("intersection-x")) r.x_intersection = o.get_double("intersection-x");
  else r.x_intersection = bench ? 0.002 : -1;
  const auto ang = o.has("branch-angles") ? o.get_numbers("branch-angles", 2)
                                          : (bench ? std::vector<double>{30, 40} : std::vector<double>{15, 15});
  r.angle_upper = ang[0], r.angle_lower = ang[1];
  r.sizes.h_fracture = o.has("h-fracture") ? o.get_double("h-fracture") : (b2 ? 1e-4 : b3 ? 1.5e-4 : 1e-3);
  r.sizes.h_far = o.has("h-far") ? o.get_double("h-far") : (bench ? 5e-4 : 4e-3);
  r.sizes.grading = o.get_double("grading");
  if (!(r.sizes.h_fracture > 0)) throw UsageError("option '--h-fracture': must be positive");
  if (!(r.sizes.h_far >= r.sizes.h_fracture)) throw UsageError("option '--h-far': must be >= --h-fracture");
  if (!(r.sizes.grading > 0)) throw UsageError("option '--grading': must be positive");
  r.fluid = o.has("fluid-mesh");
  if (r.fluid && !bench) throw UsageError("option '--fluid-mesh': only for the benchmark scenes");
  if (r.fluid && o.get("fluid-mesh") == o.output_path())
    throw UsageError("option '--fluid-mesh': must differ from the solid output -o");
  if (!(o.get_double("input-scale") > 0)) throw UsageError("option '--input-scale': must be positive");
  r.h_fluid = o.has("h-fluid") ? o.get_double("h-fluid") : r.aperture / (b2 ? 4.0 : 3.0);
  if (!(r.h_fluid > 0)) throw UsageError("option '--h-fluid': must be positive");
  r.min_aperture = o.get_double("min-aperture");
  if (o.has("wedge-tip-thickness")) r.tip_thickness = o.get_double("wedge-tip-thickness");
  if (o.has("surface-origin")) {
    const auto v = o.get_numbers("surface-origin", 2);
    r.origin = {v[0], v[1]}, r.origin_given = true;
  }
  r.verbose = o.has("gmsh-verbose");
  return r;
}

}  // namespace fracfsi::solid
