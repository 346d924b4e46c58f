// Element residual and Jacobian of the stabilised incompressible Navier-Stokes equations
// (paper eq_navier / eq_fluid_weak) for equal-order P1/Q1, local dofs a * (d+1) + c (c = d: p):
//
//   R_v = int rho (dv/dt + (v.grad) v) . w + mu grad v : grad w - p div w - f . w       (Galerkin)
//       + sum_K int tau_M (v . grad w) . r_M                                               (SUPG)
//       + sum_K int tau_C rho (div v)(div w)                                               (grad-div, LSIC)
//   R_p = int q div v + sum_K int (tau_M / rho) grad q . r_M                              (PSPG)
//   r_M = rho (dv/dt + (v.grad) v) + grad p - mu div(G_h) - f
//
// mu lap v vanishes inside P1/Q1 cells, which makes r_M inconsistent (for Poiseuille flow
// r_M = grad p != 0, an O(tau) error that grows with Re and cell anisotropy). It is restored by
// the divergence of the lumped L2 projection G_h of grad v onto the nodal space (Jansen, Collis,
// Whiting & Shakib 1999, CMAME 174:153-170), lagged in the Jacobian (G_h couples a two-ring patch).
//
// The viscous term is in the Laplacian form mu grad v : grad w (equal to the symmetric form
// 2 mu eps(v) : eps(w) for div v = 0 and constant mu), whose natural condition
// mu dv/dn - p n = h is the "do-nothing" condition of Heywood, Rannacher & Turek (1996),
// Int. J. Numer. Meth. Fluids 22:325-352: fully developed channel flow satisfies it exactly.
// dv/dt is BDF: (a0 v + a1 v_old + a2 v_old2) / dt. tau_M, tau_C: stabilization.hpp, frozen in
// the linearisation (Newton differentiates everything else, including SUPG's advective test
// function; Picard freezes the advective velocity).
#pragma once

#include <Eigen/Core>

#include "fe/element_values.hpp"
#include "fluid/fluid_problem.hpp"

namespace fracfsi {

struct NsElementSettings {
  double rho = 1, mu = 1;
  bool stokes = false;
  bool picard = false;           // Picard linearisation instead of Newton
  double dt = 0;                 // <= 0: steady
  double a0 = 0, a1 = 0, a2 = 0; // BDF coefficients
  const SpaceTimeVector* force = nullptr;
  double time = 0;
  // sigma (1/s) of a reaction rho sigma v in tau_M (stabilization.hpp); > 0 on fictitious-domain
  // cells whose nodes are all tied to the solid, where the velocity is prescribed: there PSPG's
  // (tau_M / rho) grad q . grad p would otherwise carry a spurious Darcy flux through the solid.
  double reaction = 0;
};

// Nodal values of one element: velocities nn x d, pressures nn, old velocities (transient).
struct NsElementState {
  Eigen::MatrixXd v, v_old, v_old2;  // nn x d
  Eigen::VectorXd p;                 // nn
  Eigen::MatrixXd grad_proj;         // nn x (d*d): projected grad v (row-major (i,j) = dv_i/dx_j); empty: none
};

// Fe (size nn*(d+1)) = residual; Ke (if non-null) = its Jacobian. Both are overwritten.
void ns_element(const ElementValues& ev, const NsElementSettings& s, const NsElementState& st, Eigen::VectorXd& Fe,
                Eigen::MatrixXd* Ke);

}  // namespace fracfsi
