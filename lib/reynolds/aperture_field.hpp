// Aperture fields for the Reynolds model, route (a) of docs/reynolds.md: synth-fracture's grid
// (a 2D quadrilateral mesh with the point field `aperture`, m) as a triangulated FractureSurface.
#pragma once

#include <string>

#include "reynolds/fracture_surface.hpp"

namespace fracfsi {

// InputError naming the file (and dataset) when it is not a surface mesh with an aperture field.
FractureSurface read_aperture_grid(const std::string& path);

}  // namespace fracfsi
