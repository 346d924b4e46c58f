// The fluid part of the mesh-boundary facets of cut cells (docs/fluid.md "Cut cells"): where rock
// slabs reach an inlet or outlet, the traction -p n and the flow rate act on the fluid part of the
// facet only. For the face xi_k = s of an affine cell K and a function m(xi) that does not depend on
// xi_k (a Q1 shape function of the face, restricted to it), the divergence theorem on the fluid
// part F_K with V = (xi_k - (1 - s)) m J e_k (div V = m; V . n = 0 on the other faces) gives
//
//   int_{face cap F} m ds = |J^-T e_k| ( int_{F_K} m dx - int_{Gamma_K} (xi_k - (1 - s)) m (J e_k) . n_f ds )
//
// from the cut cell's volume and wall quadrature alone (n_f = -WallPoint::normal, the fluid's outward
// normal): exact for the Q1 traces, whatever the shape of the cut.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "mesh/mesh.hpp"
#include "transfer/cut_cells.hpp"

namespace fracfsi {

struct FacetPart {
  std::vector<Index> nodes;     // the facet's nodes (global)
  std::vector<double> weight;   // int_{facet cap F} N_node ds per node
  Eigen::Vector3d normal;       // outward unit normal of the facet
};

// Every facet of the named boundary (InputError if unknown) with a nonzero fluid part: full facets
// of Fluid cells, the fluid part of those of Cut cells; none of Solid cells.
std::vector<FacetPart> cut_boundary_facets(const Mesh& mesh, const CutCells& cc, const std::string& boundary);

// int v . n over the fluid part of the boundary (v: nodal, n x d).
double cut_boundary_flow_rate(const Mesh& mesh, const CutCells& cc, const Eigen::MatrixXd& v, const std::string& boundary);

}  // namespace fracfsi
