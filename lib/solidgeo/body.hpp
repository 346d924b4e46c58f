// Solid bodies before meshing: closed polygons (2D) and closed triangulated boundaries (3D) with a
// boundary name per edge / triangle, and their validity checks with CGAL (Polygon_2 in 2D,
// Polygon_mesh_processing in 3D: is_closed, is_outward_oriented, does_self_intersect, volume,
// pairwise do_intersect). docs/geometry.md.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "mesh/mesh.hpp"

namespace fracfsi::solid {

using P2 = std::array<double, 2>;
using P3 = std::array<double, 3>;

// A simple polygon, counter-clockwise, with the boundary names of edge k = (v[k], v[k+1]).
struct LabeledPolygon {
  std::string name;
  std::vector<P2> v;
  std::vector<std::vector<std::string>> edge_names;
};

// A closed triangulated surface bounding one body; triangles oriented with outward normals.
struct BodySurface {
  std::string name;
  std::vector<P3> points;
  std::vector<std::array<Index, 3>> tris;
  std::vector<int> label;               // per triangle: index into labels
  std::vector<std::string> labels;      // boundary name of each label
  std::vector<bool> refine_toward;      // per label: a fracture face (mesh refined toward it)
};

struct BodyCheck {
  std::string name;
  bool closed = false, outward = false, self_intersecting = true, simple = false;
  double measure = 0;  // volume (3D) or area (2D) of the boundary representation
  std::string problem;  // empty if valid
};

double polygon_area(const LabeledPolygon& p);  // signed, > 0 counter-clockwise
BodyCheck check_polygon(const LabeledPolygon& p);
// Bodies pairwise interior-disjoint (CGAL do_intersect of the closed polygons: touching counts).
std::vector<std::pair<std::string, std::string>> intersecting_polygons(const std::vector<LabeledPolygon>& ps);

double surface_volume(const BodySurface& s);  // divergence theorem over the triangles
BodyCheck check_surface(const BodySurface& s);
std::vector<std::pair<std::string, std::string>> intersecting_surfaces(const std::vector<BodySurface>& ss);

// "body NAME: closed, outward, no self-intersection; volume 1.234e-06 m^3" (area in 2D).
std::string check_line(const BodyCheck& c, int dim);

// Throws SolverError naming the body and the failed check.
void require_valid(const BodyCheck& c);

}  // namespace fracfsi::solid
