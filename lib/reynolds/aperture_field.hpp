// Aperture fields for the Reynolds model (docs/reynolds.md, "Input routes"): route (a),
// synth-fracture's grid (a 2D quadrilateral mesh with the point field `aperture`, m) as a
// triangulated FractureSurface, and the choice between it and route (b) (contact_gap_field.hpp) by
// the file's content.
#pragma once

#include <string>
#include <vector>

#include "reynolds/fracture_surface.hpp"

namespace fracfsi {

// InputError naming the file (and dataset) when it is not a surface mesh with an aperture field.
FractureSurface read_aperture_grid(const std::string& path);

// /fields/aperture: route (a); /fields/gap: route (b) with `pairs` ("MORTAR:NONMORTAR"; empty: the
// file's /results/contact_force pairs). `route` (if given) says which. InputError naming the file
// when it has neither field.
FractureSurface read_fracture_surface(const std::string& path, const std::vector<std::string>& pairs,
                                      std::string* route = nullptr);

// synth-fracture's mismatch length (/surface attribute mismatch_length, m): the walls are mismatched
// below it, so it is the aperture field's correlation length; 0 when the file has none.
double read_mismatch_length(const std::string& path);

}  // namespace fracfsi
