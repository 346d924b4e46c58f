// Meshing of labelled polygons with gmsh's built-in kernel: triangles in 2D, or tetrahedra of the
// polygons extruded along y in 3D (polygon point (x, v) at (x, 0, v), extruded to y = width).
#pragma once

#include <string>
#include <vector>

#include "mesh/mesh.hpp"
#include "solidgeo/body.hpp"
#include "solidgeo/gmsh_mesher.hpp"

namespace fracfsi::solid {

struct PolygonMeshSpec {
  int dim = 2;
  double width = 0;                          // 3D extrusion length
  std::vector<std::string> refine_toward;    // edge names the size field refines toward
  SizeSpec sizes;                            // used if refine_toward is not empty
  double h_uniform = 0;                      // otherwise: uniform size
  std::vector<std::string> front_names, back_names;  // 3D: names of the faces y = 0 and y = width
};

// Regions: the polygon names; boundaries: the edge names (and front/back names in 3D).
// Must run inside a GmshSession; starts a new gmsh model.
Mesh mesh_polygons(GmshSession& gmsh, const std::vector<LabeledPolygon>& polys, const PolygonMeshSpec& spec);

}  // namespace fracfsi::solid
