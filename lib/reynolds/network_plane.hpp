// One plane of a layered fracture network (docs/reynolds.md: rough3, benchmark2d, benchmark3d): the
// strip x0 <= x <= x1, 0 <= y <= ly of triangles, lifted to z = zc + slope (xi - x), with an aperture
// per node; and the union of the merged planes' boundaries under one name.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "reynolds/fracture_surface.hpp"

namespace fracfsi {

// nx x ny cells (each split into two triangles); boundaries left, right, bottom (y = 0), top (y = ly).
// aperture(x, y) at each node, m.
FractureSurface network_plane(double x0, double x1, double ly, int nx, int ny, double zc, double xi, double slope,
                              const std::function<double(double, double)>& aperture, const std::string& source);

// s.mesh.boundaries[name] = the union of the boundaries `parts` (sorted facet ids).
void join_boundaries(FractureSurface& s, const std::string& name, const std::vector<std::string>& parts);

}  // namespace fracfsi
