// surf2solid's scenes: benchmark2d, benchmark3d (von Planta et al., benchmark problems) and rough3
// (the rough three-body intersection), from options to checked, meshed bodies and the body-fitted
// fluid mesh of the benchmarks. Layouts, defaults and names: docs/geometry.md.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "io/h5file.hpp"
#include "mesh/mesh.hpp"
#include "rough/surface_io.hpp"
#include "solidgeo/body.hpp"
#include "solidgeo/gmsh_mesher.hpp"

namespace fracfsi::solid {

struct SceneRequest {
  std::string scene;                      // benchmark2d | benchmark3d | rough3
  std::vector<double> size;               // box edge lengths (m)
  double aperture = 3e-4;                 // benchmarks
  double x_intersection = -1;             // m (< 0: scene default)
  double angle_upper = 0, angle_lower = 0;  // degrees
  SizeSpec sizes;
  double h_fluid = 0;                     // benchmarks: body-fitted fluid mesh size
  bool fluid = false;                     // build the body-fitted fluid mesh
  double min_aperture = 1e-5, tip_thickness = -1;  // rough3
  std::array<double, 2> origin{0, 0};
  bool origin_given = false;
  bool verbose = false;                   // gmsh's own log on the terminal
};

struct SceneNumber {
  std::string name;
  double value;
  std::string units;
};

struct SceneResult {
  std::string scene;
  Mesh solid, fluid;
  bool has_fluid = false;
  std::vector<BodyCheck> checks;
  std::vector<SceneNumber> results, fluid_results;  // -> /results of each file
  std::map<std::string, std::string> decisions;     // -> provenance model_decisions
  std::map<std::string, double> layout;             // -> attributes of /scene
  double volume_error = 0;                          // relative, see docs/geometry.md
  std::string summary;
};

using Logger = std::function<void(const std::string&)>;

SceneResult build_scene(const SceneRequest& r, const std::vector<rough::FracturePair>& fractures, const Logger& log);

// Mesh, /results and /scene attributes of the solid (or the fluid) file.
void write_solid(h5::File& f, const SceneResult& s);
void write_fluid(h5::File& f, const SceneResult& s);

}  // namespace fracfsi::solid
