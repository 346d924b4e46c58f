// Several fracture planes as one FractureSurface (docs/reynolds.md, "Intersections"): coincident
// nodes (within a tolerance) are merged, so planes meeting at a junction line share its nodes; the
// pressure is then continuous there and the P1 equations conserve the flux across it. Each
// triangle keeps its plane's apertures (FractureSurface::corner_aperture).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "reynolds/fracture_surface.hpp"

namespace fracfsi {

// Boundaries become "<plane name>_<boundary>"; the nodal aperture at a merged node is the mean of
// the planes' values. `tolerance` is absolute (m).
FractureSurface merge_fracture_planes(const std::vector<std::pair<std::string, FractureSurface>>& planes,
                                      double tolerance);

}  // namespace fracfsi
