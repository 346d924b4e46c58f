// Linear elasticity with P1 (and Q1) elements on every volume cell of a multibody mesh
// (paper eq_eldynamics quasi-static, eq_solid_weak without the contact term):
//   K_(a i),(b j) = int lambda dN_a/dx_i dN_b/dx_j + mu (dN_a/dx_j dN_b/dx_i + delta_ij grad N_a . grad N_b),
// 2D = plane strain. Dofs interleaved as in fe/assembly.hpp: dof = node * dim + component.
#pragma once

#include <Eigen/Core>

#include "la/types.hpp"
#include "mesh/mesh.hpp"
#include "solid/material.hpp"

namespace fracfsi::solid {

// Global cell id of row `row` of the volume block `block` (a member of mesh.cells).
Index global_cell_id(const Mesh& mesh, const CellBlock& block, Index row);

// Stiffness matrix K (num_points*dim square, SPD on each body once rigid motions are held).
SparseMatrix assemble_stiffness(const Mesh& mesh, const MaterialMap& materials);

// Cauchy stress per cell at its centroid, Voigt order xx, yy, zz, yz, xz, xy (Pa); plane strain
// has sigma_zz = lambda (eps_xx + eps_yy). Rows = cells.
Eigen::MatrixXd cell_stress(const Mesh& mesh, const MaterialMap& materials, const Vector& u);
// von Mises equivalent stress of Voigt rows (Pa).
Eigen::VectorXd von_mises(const Eigen::MatrixXd& stress);

}  // namespace fracfsi::solid
