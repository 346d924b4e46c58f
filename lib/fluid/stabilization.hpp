// Element-level stabilisation parameters of SUPG/PSPG and grad-div (LSIC) for equal-order P1/Q1
// Navier-Stokes, in the metric-tensor form of Shakib, Hughes & Johan (1991), Comput. Methods
// Appl. Mech. Engrg. 89:141-219, as written by Bazilevs et al. (2007), Comput. Methods Appl. Mech.
// Engrg. 197:173-201 (their tau_M and tau_C):
//   tau_M = ( 4/dt^2 + u . G u + C_I nu^2 G : G )^(-1/2)    [s]
//   tau_C = 1 / ( tau_M tr G )                                [m^2/s]
// with the element metric G = (dxi/dx)^T (dxi/dx) for reference coordinates xi in [-1,1]^d
// (so G = 4/h^2 I on a square of side h), nu = mu / rho, dt = infinity for steady solves and
// C_I = 36 (the inverse-estimate constant for linear elements used by Bazilevs et al.).
// G adapts to anisotropic cells (aspect ratios 1:50) direction by direction.
// Simplices use the same factor: a right triangle with legs h gets the G of the square of side h.
// Bounds: on degenerate cells (G -> infinity) tau_M -> 0 and tau_C stays O(nu + |u| h); tau_M is
// capped by its viscous limit (C_I nu^2 G:G)^(-1/2) (finite since nu > 0) and both are 0 for
// non-finite input, so neither can blow up.
#pragma once

#include <Eigen/Core>

namespace fracfsi {

constexpr double kStabilizationCI = 36.0;

struct Tau {
  double momentum = 0;    // tau_M, s
  double continuity = 0;  // tau_C, m^2/s
};

// G from the inverse Jacobian of the map from the fem reference cell ([0,1]^d or the unit
// simplex): invJ is cell_dim x sdim (dxi/dx); the factor for [-1,1] is applied inside.
Eigen::Matrix3d element_metric(const Eigen::MatrixXd& invJ, int dim);

// dt <= 0 means steady (no 4/dt^2 term). reaction sigma (1/s) adds sigma^2 under the root, the
// Brinkman/Darcy-type reaction term of stabilised methods for rho sigma v (Codina 2001, CMAME
// 190:1579-1599; Badia & Codina 2009, SINUM 47:1971-2000): the fictitious-domain penalty on cells
// whose nodes are all tied to the solid (fluid_solver.cpp).
Tau stabilization_tau(const Eigen::Matrix3d& G, const Eigen::Vector3d& u, double nu, double dt, int dim,
                      double reaction = 0);

}  // namespace fracfsi
