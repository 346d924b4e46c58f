// Geometric data on named boundaries for the fluid conditions: outward facet orientation, nodal
// normals (free slip), the fully developed inflow profile, Neumann tractions (docs/fluid.md).
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "la/types.hpp"
#include "mesh/mesh.hpp"
#include "mesh/orientation.hpp"  // facet_orientation

namespace fracfsi {

// Area-weighted mean outward unit normal at every node of the named boundaries.
std::map<Index, Eigen::Vector3d> nodal_normals(const Mesh& mesh, const std::vector<std::string>& boundaries,
                                               const std::vector<double>& orientation);

// Mean outward unit normal and measure of a boundary.
Eigen::Vector3d boundary_normal(const Mesh& mesh, const std::string& boundary, const std::vector<double>& orientation,
                                double* measure = nullptr);

// Fully developed laminar profile on a boundary: phi with -lap_Gamma phi = 1 on the boundary
// surface, phi = 0 on its rim (P1/Q1 on the facets), scaled to max phi = 1. Exact at the nodes
// for the parabola of a 2D channel; the duct profile in 3D. Node -> phi.
std::map<Index, double> developed_profile(const Mesh& mesh, const std::string& boundary);

// F_(a, i) = int_Gamma h_i N_a ds with h = -p n (eq_bc_f_nm), added into an interleaved vector
// with `components` per node (the first mesh.dim are velocity).
void add_pressure_traction(const Mesh& mesh, const std::string& boundary, double p, const std::vector<double>& orientation,
                           int components, Vector& F);

}  // namespace fracfsi
