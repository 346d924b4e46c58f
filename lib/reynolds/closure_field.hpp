// The closure of a contact solve superposed on an aperture grid (docs/reynolds.md, "rough3 closure
// curve"): the grid keeps the roughness the solid mesh cannot resolve, the contact solution says
// how much each point has closed. For one pair the closure is g_ref - g, the non-mortar nodes'
// deformed gap in a reference state (the unloaded one) minus that in the loaded state, linear on
// the non-mortar facets projected onto the x-y plane (the fractures are graphs over it); the
// aperture becomes max(a - closure, 0), contact where it is <= the contact aperture.
#pragma once

#include <string>
#include <vector>

#include "reynolds/fracture_surface.hpp"

namespace fracfsi {

class ClosureSampler {
 public:
  // InputError naming `source` for an unknown or empty boundary.
  // With `constrained` (1 where the node carries a contact row in both states), the other nodes' closure
  // is their defined neighbours' (reynolds/gap_extension.hpp): gap 0 there is not contact.
  ClosureSampler(const Mesh& solid, const Eigen::VectorXd& gap_ref, const Eigen::VectorXd& gap,
                 const std::string& nonmortar, const std::string& source, const Eigen::VectorXd& constrained = {});
  // The closure at (x, y): linear in the projected facet that holds the point, else the value of
  // the nearest non-mortar node (points beyond the surface, e.g. the intersection zone).
  double operator()(double x, double y) const;

 private:
  std::vector<Eigen::Vector2d> xy_;
  std::vector<double> value_;
  std::vector<std::array<Index, 3>> tri_;
  Eigen::Vector2d lo_, cell_;
  int nb_ = 1;
  std::vector<std::vector<Index>> bins_;  // triangles overlapping each bin
};

// Corner apertures of every triangle of `s` reduced by the closure of its plane's sampler
// (samplers[s.plane[t]]), clipped at 0; the nodal aperture becomes the mean of its corners.
void superpose_closure(FractureSurface& s, const std::vector<ClosureSampler>& samplers);

// One sampler per pair ("MORTAR:NONMORTAR", in plane order) from a loaded state and its reference
// (solve-contact outputs or fsi-step states of the same solid mesh, /fields/gap). InputError naming
// the file for a missing gap field or different meshes.
std::vector<ClosureSampler> read_closure(const std::string& state, const std::string& reference,
                                         const std::vector<std::string>& pairs);

}  // namespace fracfsi
