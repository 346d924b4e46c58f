// Nitsche's method for the wall velocity of cut cells (docs/fluid.md "Cut cells"), consistent with
// the Laplacian viscous form of ns_element.hpp: on the wall Gamma_K of a cut cell, with the fluid's
// outward normal n (= -WallPoint::normal), u - g the slip against the solid velocity g,
//
//   R_v += int_Gamma -(mu grad v n - p n) . w - mu (grad w n) . (v - g)          (consistency, symmetry)
//                    + pen (v - g) . w - rho min(v.n, 0) (v - g) . w               (penalty, inflow)
//   R_p += int_Gamma -q (v - g) . n                                               (pressure, adjoint)
//   pen  = gamma_N (mu / h_n + rho h_n / (12 dt))   (dt: transient runs only)
//
// Symmetric in the viscous and the pressure term (Burman & Hansbo 2012, 2014; Massing, Larson, Logg
// & Rognes 2014): the discrete operator is adjoint consistent, so functionals (the flow rate, the
// force) converge at the L2 rate; it needs gamma_N above an inverse-estimate constant, which the
// ghost penalty makes independent of the cut. The pressure term keeps the velocity-pressure blocks
// B and -B^T of the volume form and makes the continuity row conserve mass through a moving wall.
// The inflow term (Schott & Wall 2014) is zero on a wall at rest and makes the convective form
// positive where the flow enters through Gamma. h_n = 1 / |J^-T n|: the cell's size across the wall.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "fe/element_values.hpp"
#include "fluid/ns_element.hpp"
#include "transfer/cut_cells.hpp"

namespace fracfsi {

struct NitscheSettings {
  double rho = 1, mu = 1;
  bool stokes = false, picard = false;
  double dt = 0;        // > 0: transient
  double gamma = 20;    // gamma_N
};

// ev: the cell's ElementValues on the wall points' reference coordinates (its weights unused; the
// points' own w are); g: solid velocity per wall point (rows, 3 columns). Fe, Ke as in ns_element
// (overwritten). flux_ev, flux_st (both or neither): the normal fluxes mu grad v n, p n and the test
// functions' mu grad w n, q from another cell's polynomial at the same points (a small cut's root,
// cut_force.hpp WallCell); the local dofs are then the cell's nodes followed by the flux cell's.
void nitsche_wall(const ElementValues& ev, const ElementValues* flux_ev, const WallPoint* wall,
                  const Eigen::MatrixXd& g, const NitscheSettings& s, const NsElementState& st,
                  const NsElementState* flux_st, Eigen::VectorXd& Fe, Eigen::MatrixXd* Ke);

// The force density of the fluid on the solid at each wall point (rows x 3, N/m^(d-1)):
// R_Nitsche with the test function w = e_i, i.e. -(mu grad v n - p n) + pen (v - g) - rho min(v.n,0)(v - g)
// (the flux from flux_ev / flux_st if given). Its integral equals -R_fluid(v, p; w = e_i on the wall
// cells' nodes): the residual-based, variationally consistent force (the penalty part is the discrete
// multiplier's).
Eigen::MatrixXd nitsche_traction(const ElementValues& ev, const ElementValues* flux_ev, const WallPoint* wall,
                                 const Eigen::MatrixXd& g, const NitscheSettings& s, const NsElementState& st,
                                 const NsElementState* flux_st);

}  // namespace fracfsi
