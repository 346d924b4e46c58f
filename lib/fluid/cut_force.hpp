// The force of the fluid on the solid under the cut coupling (docs/fsi.md "Cut mode"): the
// residual-based Nitsche wall flux of nitsche.hpp (the per-region force of FluidSolver) at each wall
// point, distributed to the nodes of the solid cell that carries the point by its barycentric
// coordinates (WallPoint::bary), so that the nodal forces sum to the region forces exactly:
//   f_a = sum_{wall points q of solid cells containing node a} w_q bary_{q,a} t_q      (N; N/m in 2D)
// Only the solid's surface nodes get a force (the node opposite a boundary facet has bary 0).
// Everything comes from the solver's public data (nodal velocity and pressure in mesh-node numbering,
// CutCells), independent of how the solver numbers its unknowns.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <map>
#include <string>

#include "fe/element_values.hpp"
#include "fluid/fluid_problem.hpp"
#include "fluid/nitsche.hpp"
#include "mesh/mesh.hpp"
#include "transfer/cut_cells.hpp"

namespace fracfsi {

struct CutForce {
  Eigen::MatrixXd nodal;                           // n_solid x dim
  std::map<std::string, Eigen::Vector3d> regions;  // per solid region (CutCells::region_names; "solid": none)
  Eigen::Vector3d unassigned = Eigen::Vector3d::Zero();  // of wall points without a solid cell (none in fsi-step)
};

// f(block, row, ElementValues on its wall points, first and end wall point) for every active cell of
// `fluid` with wall points (also FluidSolver's loop over the wall).
void for_each_cut_wall_cell(const Mesh& fluid, const CutCells& cc,
                            const std::function<void(const CellBlock&, Index, const ElementValues&, Index, Index)>& f);

// The Nitsche settings of the force: dt = 0 steady, else the time step of the last BDF step.
NitscheSettings cut_force_settings(const FluidParameters& prm, const CouplingParameters& cp, double dt);

// Solid velocity g at each wall point (rows of cc.wall x 3) from nodal solid velocities (n_solid x d;
// empty: zero) by WallPoint::bary.
Eigen::MatrixXd cut_wall_velocity(const CutCells& cc, const Mesh& solid, const Eigen::MatrixXd& solid_velocity);

// v: n_fluid x d, p: n_fluid (the solver's velocity() and pressure()); cc: the solver's cut cells
// (after its setup, FluidSolver::cut_cells()); solid: the mesh the cut was computed against.
CutForce cut_solid_force(const Mesh& fluid, const CutCells& cc, const Eigen::MatrixXd& v, const Eigen::VectorXd& p,
                         const Mesh& solid, const Eigen::MatrixXd& solid_velocity, const NitscheSettings& s);

}  // namespace fracfsi
