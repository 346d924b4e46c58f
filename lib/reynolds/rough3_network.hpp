// The rough3 scene's fracture network for the Reynolds model (docs/reynolds.md, "rough3"): the main
// fracture's mid-plane z = LZ/2 for XI <= x <= LX and the two branch mid-planes rising and falling
// from the intersection line x = XI to x = 0 at the branch angles (the layout of
// solidgeo/rough_scene.hpp), each carrying its own synth-fracture aperture sampled at
// origin + (x, y). The three planes share the nodes of the line x = XI.
#pragma once

#include <array>
#include <vector>

#include "reynolds/fracture_surface.hpp"
#include "rough/heightfield.hpp"

namespace fracfsi {

struct Rough3NetworkParams {
  double lx = 0.096, ly = 0.044, lz = 0.044;  // the scene's box, m
  double x_intersection = -1;                 // m; < 0: 0.4 lx (as rough_scene)
  double angle_upper = 15, angle_lower = 15;  // degrees between the main and the branch mid-planes
  std::array<double, 2> origin{0, 0};         // surface coordinates of the box corner (0, 0)
  bool origin_given = false;                  // false: the main aperture grid's lower-left corner
};

// apertures: main, upper branch, lower branch (vertical apertures on their grids; the planes'
// normal aperture is a cos(angle)). The node spacing is the main grid's. Boundaries: left (x = 0,
// both branches), right (x = LX), front (y = 0), back (y = LY), and the planes' own
// main_/upper_/lower_ + left/right/bottom/top. InputError when the box is not inside a grid.
FractureSurface rough3_network(const Rough3NetworkParams& p, const std::vector<rough::Heightfield>& apertures);

// The aperture field of a synth-fracture output as a heightfield on its grid (InputError naming the file).
rough::Heightfield read_aperture_heightfield(const std::string& path);

}  // namespace fracfsi
