// Fictitious-domain coupling of the fluid velocity to an immersed solid (paper eq_coupling_weak,
// eq_indicator, rows F and C of eq_discrete_system), from T_fsi = D^-1 B (transfer.hpp: rows =
// fluid nodes, columns = solid nodes, dual multipliers so D is diagonal).
//
// Discrete overlap: the indicated fluid nodes k with (T_fsi 1)_k > t (eq_indicator). On them
//   constraint   Dhat_k v_k = (B u')_k,   Dhat_k = (B 1)_k            (row C restricted by I)
// i.e. v_k = g_k := (B u')_k / (B 1)_k, the mean solid velocity over the overlap (for a fully
// covered node T_fsi 1 = 1 and g = T_fsi u'). The three variants (--coupling):
//   multiplier  exact: v_k = g_k eliminated like a Dirichlet value, lambda from the fluid rows;
//   penalty     P_f = eps^-1 I M_f (lumped): R_k += kappa_k (v_k - g_k), lambda = 0;
//   augmented   the penalty plus a multiplier updated by Uzawa's rule Lambda += kappa (v - g)
//               (Fortin & Glowinski 1983, Augmented Lagrangian Methods) until v = g to tolerance.
// Relative penalty: kappa_k = eps^-1 (mu K_kk + rho/dt m_k) with K_kk = int |grad phi_k|^2 and
// m_k = int phi_k: eps is relative to the node's own viscous (~mu/h^2) plus inertial diagonal, so
// eps = 1e-2 leaves a 1 % slip and 1e-12 enforces to round-off on any mesh and in any units.
// In every variant the force density on the fluid's indicated nodes is read off the fluid rows,
// D̂_k lambda_k = -(A_f(v) - f_f)_k, so that lambda_fsi and B^T lambda (the force the fluid exerts
// on the solid, N per solid node) do not depend on eps's round-off.
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "fluid/fluid_problem.hpp"
#include "la/types.hpp"
#include "mesh/mesh.hpp"
#include "transfer/transfer.hpp"

namespace fracfsi {

struct FsiCouplingInput {
  const Mesh* solid = nullptr;
  TransferOperator transfer;                          // B, D: fluid nodes x solid nodes
  Eigen::MatrixXd solid_velocity;                     // n_solid x dim (empty: at rest)
  std::map<std::string, std::vector<Index>> regions;  // solid regions for the force report (empty: whole solid)
};

struct FsiCoupling {
  FsiCouplingInput in;
  CouplingParameters prm;               // kind, relative penalty eps, indicator threshold t
  int dim = 0;
  Eigen::VectorXd t_one;                // (T_fsi 1)_k for every fluid node
  std::vector<Index> nodes;             // indicated fluid nodes
  Eigen::VectorXd dhat;                 // (B 1)_k per indicated node
  Eigen::MatrixXd target;               // g_k per indicated node (x dim)
  Eigen::VectorXd kappa;                // absolute penalty kappa_k = (mu K_kk + rho/dt m_k) / eps per indicated node
  Eigen::MatrixXd uzawa;                // Lambda_k, nodal force (augmented)
  std::vector<Index> index_of;          // fluid node -> row in nodes, or -1

  // Indicator, targets and penalty; viscous_diag / mass_diag: K_kk and m_k of the fluid mesh.
  void setup(const Mesh& fluid, double rho, double mu, double dt, const Eigen::VectorXd& viscous_diag,
             const Eigen::VectorXd& mass_diag);
  // max_k |v_k - g_k| / max(|v|_inf, |g|_inf, tiny) over the indicated nodes (v: n_fluid x dim).
  double violation(const Eigen::MatrixXd& v) const;
  // lambda (n_fluid x dim, N/m^d, 0 off the indicated nodes) from the fluid residual R_f (interleaved).
  Eigen::MatrixXd multiplier(const Vector& fluid_residual, int components) const;
  // B^T lambda: force of the fluid on each solid node (n_solid x dim, N).
  Eigen::MatrixXd solid_force(const Eigen::MatrixXd& lambda) const;
  // Total force per solid region (nodes shared by regions split evenly).
  std::map<std::string, Eigen::Vector3d> region_forces(const Eigen::MatrixXd& solid_nodal_force) const;
};

// T_fsi of the solid's `regions` (the whole solid when empty) onto `fluid`, assembled on the fly
// (dual multipliers, exact intersections; transfer.hpp): B is additive over disjoint regions, D is
// the fluid's.
TransferOperator assemble_fsi_transfer(const Mesh& solid, const Mesh& fluid, const std::vector<std::string>& regions);

}  // namespace fracfsi
