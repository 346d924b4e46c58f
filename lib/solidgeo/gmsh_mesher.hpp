// The gmsh side of surf2solid: one gmsh session per tool run, the Distance + Threshold size field
// toward the fracture faces, and the extraction of a meshed gmsh model into a fracfsi::Mesh with
// named regions and boundaries (cells positively oriented, boundary facets outward).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "mesh/mesh.hpp"

namespace fracfsi::solid {

// Mesh sizes: h_fracture on the fracture faces, growing linearly with the distance d beyond
// dist_min = h_fracture at the rate `grading` (size per distance) up to h_far:
//   h(d) = h_fracture                                   for d <= h_fracture
//        = min(h_far, h_fracture + grading (d - h_fracture)) beyond
// i.e. gmsh's Threshold field on a Distance field with SizeMin = h_fracture, SizeMax = h_far,
// DistMin = h_fracture, DistMax = h_fracture + (h_far - h_fracture) / grading.
struct SizeSpec {
  double h_fracture = 1e-3;
  double h_far = 4e-3;
  double grading = 0.3;
  double dist_max() const { return h_fracture + (h_far - h_fracture) / grading; }
};

// gmsh::initialize on construction (quiet unless verbose; one thread; Frontal-Delaunay 2D, HXT 3D), finalize
// on destruction. Not re-entrant: one session at a time in a process.
class GmshSession {
 public:
  explicit GmshSession(bool verbose);
  ~GmshSession();
  GmshSession(const GmshSession&) = delete;
  GmshSession& operator=(const GmshSession&) = delete;
  // Starts a new empty model.
  void new_model(const std::string& name);
  // Runs gmsh::model::mesh::generate(dim), turning gmsh errors into SolverError.
  void generate(int dim, const std::string& what);
};

// Distance to the given points / curves / surfaces (samples: NumPointsPerCurve) and Threshold as
// the background size field; all other size sources (points, curvature, boundary) off.
void set_size_field(const std::vector<int>& points, const std::vector<int>& curves, const std::vector<int>& surfaces,
                    int samples, const SizeSpec& s);

struct EntityNames {
  int tag;
  std::vector<std::string> names;
};

// Cells of the `cells` entities (dimension dim) become regions, elements of the `facets` entities
// (dimension dim - 1) boundary facets with the given names.
Mesh extract_mesh(int dim, const std::vector<EntityNames>& cells, const std::vector<EntityNames>& facets);

// Orients cells positively and boundary facets outward (mesh/orientation.hpp; facets on two
// cells keep gmsh's order). SolverError if a facet bounds no cell.
void orient_mesh(Mesh& m);

struct RegionQuality {
  Index cells = 0;
  double measure = 0, min_quality = 0, mean_quality = 0, min_h = 0, max_h = 0;
};
RegionQuality region_quality(const Mesh& m, const std::string& region);

}  // namespace fracfsi::solid
