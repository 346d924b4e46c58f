// Flow diagnostics of a velocity field on a fluid mesh: flow rates through named boundaries and
// through cross-sections (planes), divergence norm. Velocity: n_points x dim nodal values.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "mesh/mesh.hpp"

namespace fracfsi {

// Q = int_Gamma v . n ds with the outward normal (orientation: facet_orientation()): positive
// for outflow. m^3/s in 3D, m^2/s in 2D.
double boundary_flow_rate(const Mesh& mesh, const Eigen::MatrixXd& v, const std::string& boundary,
                          const std::vector<double>& orientation);

struct FluxPlane {
  std::string name;
  Eigen::Vector3d point = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::UnitX();  // normal: unit
};
// "NAME=X,Y[,Z],NX,NY[,NZ]" (2*dim numbers); UsageError naming the option otherwise.
FluxPlane parse_flux_plane(const std::string& option, const std::string& value, int dim);

// Q = int_{plane ∩ Omega} v . normal dA: each cell is split into simplices (Kuhn), the plane cuts
// them (marching simplices, a node on the plane counts on the + side so shared faces count once),
// v is evaluated with the cell's own shape functions at Gauss points of the cut. Exact for affine
// cells (boxes, simplices); second order on distorted Q1 cells.
// in_fluid(cell, x): whether the point x of that cell is fluid (cut cells: not inside the solid;
// empty: everywhere). With the cut cells the rule is exact only where the cut is resolved by the
// rule's points: 2 Gauss points per segment (2D), 3 per triangle (3D), so a plane through a cut cell
// is second order in the cell size there.
using FluidPoint = std::function<bool(Index, const Eigen::Vector3d&)>;
double plane_flow_rate(const Mesh& mesh, const Eigen::MatrixXd& v, const FluxPlane& plane,
                       const FluidPoint& in_fluid = {});

// ( int (div v)^2 )^1/2 and ( int |grad v|^2 )^1/2 (to judge the former).
double divergence_l2(const Mesh& mesh, const Eigen::MatrixXd& v);
double gradient_l2(const Mesh& mesh, const Eigen::MatrixXd& v);

}  // namespace fracfsi
