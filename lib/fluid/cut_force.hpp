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

// A cut cell with a fluid fraction below this takes the normal flux of its wall terms from a
// neighbour's polynomial (WallCell).
constexpr double kWallRootFraction = 0.1;

// The wall points [w0, w1) of one active cell with wall points, and the cell whose polynomial carries
// their normal flux mu grad v n - p n (and the test functions' mu grad w n, q): the cell itself, or
// for a small cut (fluid fraction < kWallRootFraction) its ghost-face neighbour with fluid fraction
// >= kWallRootFraction whose reference cell the points lie closest to (extrapolated there). The
// traces v - g, w stay the cell's own. On a sliver the fluid part does not control the cell's
// gradient (the inverse estimate |grad v n|_Gamma^2 <= C / h |grad v|_K^2 holds with C ~ 1 / fraction),
// and the symmetric Nitsche form is indefinite below a fraction ~ 1 / gamma_N unless the ghost
// penalty is strong (measured: gamma_u = 0.01, gamma_N = 20: negative below 0.04, the force has a
// pole there); the neighbour's fluid part controls its gradient whatever the cut (Johansson &
// Larson 2013, the normal flux of small cut elements from a neighbour; the cell aggregation of
// Badia, Verdugo & Martin 2018). Consistent: the exact flux is one smooth field.
struct WallCell {
  const CellBlock* block = nullptr;
  Index row = -1;
  const ElementValues* ev = nullptr;  // the cell's shape functions at the wall points
  const CellBlock* flux_block = nullptr;
  Index flux_row = -1;
  const ElementValues* flux_ev = nullptr;  // the flux cell's at the same points
  Index w0 = 0, w1 = 0;
  bool split() const { return flux_block != block || flux_row != row; }
};

// f for every active cell of `fluid` with wall points (FluidSolver's Nitsche terms and region
// forces, cut_solid_force).
void for_each_cut_wall_cell(const Mesh& fluid, const CutCells& cc, const std::function<void(const WallCell&)>& f);

// The Nitsche state of the flux cell (nullptr unless wc.split()) and the traction of nitsche.hpp.
Eigen::MatrixXd wall_cell_traction(const WallCell& wc, const CutCells& cc, const Eigen::MatrixXd& g,
                                   const NitscheSettings& s, const NsElementState& st, const NsElementState* flux_st);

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
