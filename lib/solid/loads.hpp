// Boundary conditions and loads of the solid problem (paper eq_solid_dc, eq_solid_nm, eq_rhs_s):
// Dirichlet displacements on named boundaries (components may be left free: rollers),
// tractions on named boundaries, a body force density and nodal forces from the fluid.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "fe/dirichlet.hpp"
#include "la/types.hpp"
#include "mesh/mesh.hpp"

namespace fracfsi::solid {

// NAME=UX,UY[,UZ] with 'free' allowed per component.
struct DisplacementSpec {
  std::string boundary;
  std::array<double, 3> value{0, 0, 0};
  std::array<bool, 3> fixed{false, false, false};
};
// NAME=TX,TY[,TZ], Pa.
struct TractionSpec {
  std::string boundary;
  Eigen::Vector3d traction = Eigen::Vector3d::Zero();
};

// UsageError naming `option` unless the text has dim components, numbers or 'free'.
DisplacementSpec parse_displacement(const std::string& option, const std::string& text, int dim);
TractionSpec parse_traction(const std::string& option, const std::string& text, int dim);

struct LoadCase {
  std::vector<DisplacementSpec> displace;  // later entries override earlier ones on shared nodes
  std::vector<TractionSpec> traction;
  Eigen::Vector3d body_force = Eigen::Vector3d::Zero();  // N/m^3
  Eigen::MatrixXd nodal_force;                           // N (N/m in 2D), num_points x dim; empty: none
};

// Dirichlet dofs (dof = node * dim + component); InputError for unknown boundaries.
// InputError "SOURCE: option '--traction': unknown boundary 'X' (known: ...)" for a load on a boundary
// the mesh does not have (checked before any work).
void check_load_boundaries(const Mesh& mesh, const LoadCase& loads, const std::string& source);

DirichletBC dirichlet_conditions(const Mesh& mesh, const LoadCase& loads);
// f = int_Gamma_N t . v + int_Omega b . v + nodal forces.
Vector external_forces(const Mesh& mesh, const LoadCase& loads);

// Nodal forces of the fluid: point field /fields/force of FILE.h5 with one row per point of `mesh`
// and dim (or 3, the extra column 0) columns, in N (N/m in 2D). InputError otherwise.
Eigen::MatrixXd read_nodal_force(const std::string& path, const Mesh& mesh);

}  // namespace fracfsi::solid
