// Generic FE assembly over cell blocks (and named boundaries) of a Mesh, P1/Q1, 2D/3D.
//
// Dofs: `components` per mesh point, interleaved: global dof = node * components + comp, local
// element dof = a * components + comp (a = local node). Matrices are Eigen column-major
// SparseMatrix (la/types.hpp) of size (num_points * components)^2, assembled into a precomputed
// pattern (fe/sparsity.hpp). Points touched by no assembled element get empty rows: constrain them
// (dirichlet.hpp) before solving. Mesh::constraints (hanging nodes) are not applied here.
//
// Element kernels receive the ElementValues of the current cell and a zeroed element matrix
// (num_nodes*components square) or vector; elasticity / Navier-Stokes build on these.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "fe/element_values.hpp"
#include "fe/functions.hpp"
#include "fe/sparsity.hpp"
#include "la/types.hpp"
#include "mesh/mesh.hpp"

namespace fracfsi {

struct AssemblyOptions {
  int components = 1;   // dofs per node
  int order = 2;        // quadrature degree (2: mass/stiffness exact on affine P1/Q1 cells)
  std::string region;   // only the cells of mesh.regions[region]; empty = all cells of dimension mesh.dim
  // assemble_matrix under MPI (docs/scale.md): each rank integrates the cells of its METIS part
  // (mesh/partition.hpp) and the values are summed over the ranks, the whole matrix on every rank.
  bool distribute = false;
};

using MatrixKernel = std::function<void(const ElementValues& ev, Eigen::MatrixXd& Ke)>;
using VectorKernel = std::function<void(const ElementValues& ev, Eigen::VectorXd& Fe)>;
using CellVisitor = std::function<void(const ElementValues& ev)>;

// Cells of dimension mesh.dim (all, or of a region; InputError if the region is unknown), by block.
std::vector<ElementSet> cell_sets(const Mesh& mesh, const std::string& region = "");
// The volume cells whose cell_part (by global cell id, mesh/partition.hpp) is `part`.
std::vector<ElementSet> part_cell_sets(const Mesh& mesh, const std::vector<int>& cell_part, int part);
// Facets of mesh.boundaries[name] (InputError if unknown), by facet block.
std::vector<ElementSet> boundary_sets(const Mesh& mesh, const std::string& boundary);

// Calls visit(ev) after ev.reinit() for every element of the sets.
void for_each_element(const Mesh& mesh, const std::vector<ElementSet>& sets, int order, const CellVisitor& visit);

// Pattern of the cells selected by opt (values 0).
SparseMatrix sparsity_pattern(const Mesh& mesh, const AssemblyOptions& opt = {});
// A += sum_e Ke over the cells selected by opt; A must contain their pattern (e.g. re-assembly).
void add_matrix(SparseMatrix& A, const Mesh& mesh, const MatrixKernel& kernel, const AssemblyOptions& opt = {});
SparseMatrix assemble_matrix(const Mesh& mesh, const MatrixKernel& kernel, const AssemblyOptions& opt = {});
Vector assemble_vector(const Mesh& mesh, const VectorKernel& kernel, const AssemblyOptions& opt = {});
// The same over the facets of a named boundary (opt.region ignored); ev.normal(q) is available.
SparseMatrix assemble_boundary_matrix(const Mesh& mesh, const std::string& boundary, const MatrixKernel& kernel,
                                      const AssemblyOptions& opt = {});
Vector assemble_boundary_vector(const Mesh& mesh, const std::string& boundary, const VectorKernel& kernel,
                                const AssemblyOptions& opt = {});

// --- standard operators (each component independently for components > 1) ---
// M_ij = int N_i N_j
SparseMatrix mass_matrix(const Mesh& mesh, const AssemblyOptions& opt = {});
// K_ij = int grad N_i . grad N_j
SparseMatrix stiffness_matrix(const Mesh& mesh, const AssemblyOptions& opt = {});
// F_i = int f N_i (opt.components must be 1)
Vector load_vector(const Mesh& mesh, const ScalarFunction& f, const AssemblyOptions& opt = {});
// F_(i,c) = int f_c N_i, c < opt.components (<= 3)
Vector vector_load_vector(const Mesh& mesh, const VectorFunction& f, const AssemblyOptions& opt = {});
// F_i = int_boundary g N_i ds (Neumann data)
Vector boundary_load_vector(const Mesh& mesh, const std::string& boundary, const ScalarFunction& g,
                            const AssemblyOptions& opt = {});
// F_(i,c) = int_boundary t_c(x, n) N_i ds, n = outward unit normal (traction data)
using TractionFunction = std::function<Eigen::Vector3d(const Eigen::Vector3d& x, const Eigen::Vector3d& n)>;
Vector boundary_traction_vector(const Mesh& mesh, const std::string& boundary, const TractionFunction& t,
                                const AssemblyOptions& opt = {});

}  // namespace fracfsi
