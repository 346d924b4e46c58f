// The fluid of fsi-step --flow reynolds (docs/fsi.md, "fsi-step --flow reynolds"): the Reynolds
// equation (local cubic law, lib/reynolds) on the fracture surfaces of the current contact solution,
// and its pressure as the fluid force on the solid.
//   surface   every contact pair's non-mortar boundary at x + u, aperture max(g_k - n_k . [u]_k, 0),
//             0 at active nodes (route (b) of docs/reynolds.md, built once: only positions and
//             apertures change between coupling iterations); nodes without a contact row (rim nodes
//             projected in part) take their neighbours' mean aperture
//             (route (b) of a state file sees 0 there: contact)
//   force     non-mortar face: f_i = -int p phi_i n_out dA (n_out the non-mortar body's outward normal,
//             into the gap; reference configuration, as the linearised contact); mortar face: the equal
//             and opposite force spread by T_C as the contact force is (solid::mortar_reaction); nodes
//             without a contact row by their mortar-operator row scaled to sum 1 (no image: their
//             neighbours' mean row), so the two faces' forces are equal and opposite.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "io/h5file.hpp"
#include "mesh/mesh.hpp"
#include "reynolds/fracture_surface.hpp"
#include "reynolds/hydraulic_aperture.hpp"
#include "reynolds/reynolds_problem.hpp"
#include "solid/contact_constraints.hpp"

namespace fracfsi {

struct ReynoldsConditions {
  ReynoldsParameters prm;
  ReynoldsBoundaryConditions bc;
};

// The total fluid force on the two faces of one contact pair (N).
struct FaceForces {
  std::string pair;  // MORTAR:NONMORTAR
  Eigen::Vector3d nonmortar = Eigen::Vector3d::Zero(), mortar = Eigen::Vector3d::Zero();
  double area = 0;  // of the non-mortar face (reference configuration), m^2
};

class ReynoldsCoupling {
 public:
  // The pairs' non-mortar boundaries of the 3D `solid` (reference configuration), merged at coincident
  // nodes; boundaries "<NONMORTAR>_rim". InputError naming `source` for a 2D mesh or no pair.
  ReynoldsCoupling(const Mesh& solid, const std::vector<solid::ContactPair>& pairs, const std::string& source);

  // The surface, for naming its axis sides and checking the boundary names (before the first solve).
  FractureSurface& surface() { return surface_; }
  const FractureSurface& surface() const { return surface_; }
  ReynoldsConditions conditions;

  // Moves the surface to x + u with the apertures of the contact rows of `cs` (u: n_solid x 3; active
  // per contact row), then solves. SolverError when no open node reaches a pressure boundary.
  void solve(const solid::ContactSystem& cs, const std::vector<char>& active, const Eigen::MatrixXd& u);
  const ReynoldsSolution& solution() const { return solution_; }
  HydraulicAperture hydraulic() const;

  // Surface nodes without a contact row whose aperture came from their neighbours (last solve).
  Index rowless() const { return rowless_; }

  // The fluid force on the solid's nodes (n_solid x dim, N) from the last solve; faces() its totals.
  // ops: the pairs' mortar operators (for the non-mortar nodes that have no contact row).
  Eigen::MatrixXd solid_force(const Mesh& solid, const solid::ContactSystem& cs, const std::vector<MortarOperator>& ops);
  const std::vector<FaceForces>& faces() const { return faces_; }

  // /reynolds: the surface layout of solve-reynolds (mesh, fields, results) and
  // /reynolds/results/force_{nonmortar,mortar}/<pair>, area/<pair>.
  void output(h5::File& f) const;

 private:
  // Transfer rows for the non-mortar nodes without a contact row (cs): their mortar-operator rows
  // scaled to sum 1, else (no image) the mean row of their surface neighbours'.
  solid::ContactSystem rowless_transfer(const Mesh& solid, const solid::ContactSystem& cs,
                                        const std::vector<MortarOperator>& ops) const;

  const Mesh* solid_;  // the solid of the constructor (outlives this)
  std::vector<solid::ContactPair> pairs_;
  std::string source_;
  FractureSurface surface_;
  Eigen::MatrixXi corner_node_;                // per triangle corner: its solid node
  std::vector<std::vector<Index>> node_solid_;  // per surface node: its solid nodes (several where merged)
  std::vector<std::vector<Index>> neighbours_;  // per surface node: the nodes of its triangles
  Index rowless_ = 0;
  ReynoldsSolution solution_;
  std::vector<FaceForces> faces_;
};

}  // namespace fracfsi
