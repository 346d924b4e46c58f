// Face-based ghost penalty on the faces of cut cells (Burman 2010; Burman & Hansbo 2012, 2014;
// Massing, Larson, Logg & Rognes 2014 for the equal-order pressure), docs/fluid.md "Cut cells":
//
//   R_v += gamma_u s_u int_F [grad v n] . [grad w n],   s_u = mu h + rho |v| h^2 + rho h^3 / dt
//   R_p += gamma_p s_p int_F [grad p . n][grad q . n],  s_p = h^3 / (mu + rho |v| h + rho h^2 / dt)
//
// ([.] the jump across the face F, h its size, |v| the largest nodal speed of the two cells, frozen
// in the Jacobian; the convective and transient parts only for Navier-Stokes / transient runs).
// For Q1 the first normal-derivative jump is the only one needed: inside a Q1 cell d^2/dn^2 = 0, and
// the mixed derivatives' jumps are tangential derivatives of [d/dn] on F, so penalising it extends
// the coercivity of the full cells to the cut ones whatever the cut (the ghost penalty of order p = 1).
// s_p scales like PSPG's tau_M / rho: the pressure term is the face form of that stabilisation.
#pragma once

#include <Eigen/Core>

#include "fe/geometry.hpp"
#include "transfer/cut_cells.hpp"

namespace fracfsi {

struct GhostPenaltySettings {
  double rho = 1, mu = 1;
  bool stokes = false;
  double dt = 0;
  double gamma_u = 0.01, gamma_p = 0.1;
};

// Local dofs: the nodes of cell[0] then those of cell[1], (d+1) per node (a * (d+1) + comp).
// x_local: the nodal values in that order. Fe = Ke x_local (the form is linear with frozen scales).
void ghost_penalty_face(const GhostFace& f, CellType type, const NodeCoords& X0, const NodeCoords& X1,
                        const Eigen::VectorXd& x_local, const GhostPenaltySettings& s, Eigen::VectorXd& Fe,
                        Eigen::MatrixXd* Ke);

}  // namespace fracfsi
