// Surface (mortar) transfer for contact (paper eq_contact_phi, eq_contact_constr_discrete):
// the non-mortar boundary Γ2 is projected along its normals onto the mortar boundary Γ1 (the
// approximation Φ̂ of Φ); on each pair of facets the images are intersected on a common plane.
// Multipliers: the dual basis of the non-mortar trace space (Wohlmuth 2000), so D is diagonal.
//   D_kk = int_Γ2 φ_k ψ_k,   B_ki = int_Γ2 ψ_k (φ^1_i ∘ Φ̂),   T_C = D^-1 B,
//   g_k  = D_kk^-1 int_Γ2 ψ_k g(x) ds  with g(x) = |Φ̂(x) - x| (signed: < 0 when penetrating),
//   n_k  = normalised D_kk^-1 int_Γ2 ψ_k n^Φ(x) ds.
// The linearised non-penetration condition is  (u2_k - (T_C u1)_k) · n_k <= g_k.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "transfer/transfer.hpp"

namespace fracfsi {

struct MortarOptions {
  std::string mortar_boundary;      // Γ1 (master)
  std::string nonmortar_boundary;   // Γ2 (slave), carries the multiplier
  int quadrature_order = -1;        // -1: exact for the integrands on flat facets
  double search_distance = -1;      // how far along the normal to look; -1: 0.5 x body size
};

struct MortarOperator {
  std::vector<Index> nonmortar_nodes;  // mesh node of each row (sorted)
  std::vector<Index> mortar_nodes;     // mesh node of each column (sorted)
  CsrMatrix B;                         // rows: nonmortar_nodes, cols: mortar_nodes
  Eigen::VectorXd D;                   // diagonal of D, per row
  CsrMatrix T;                         // D^-1 B
  Eigen::MatrixXd normals;             // n_k per row (rows x 3, unit)
  Eigen::VectorXd gap;                 // g_k per row (m)
  std::vector<char> projected;         // row's support found a mortar image
  TransferStats stats;
};

// Both boundaries may belong to the same (multibody) mesh or to two meshes.
MortarOperator assemble_mortar(const Mesh& mortar_mesh, const Mesh& nonmortar_mesh, const MortarOptions& opt);

}  // namespace fracfsi
