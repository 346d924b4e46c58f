// Variational transfer operators T = D^-1 B between non-matching meshes (paper, Sec. "Variational
// Transfer Operators", eq_l2projection / eq_l2inter): V = P1/Q1 space of the source mesh, W = P1/Q1
// space of the destination mesh, multiplier space M either the dual (biorthogonal) basis of W
// (Wohlmuth 2000; D diagonal) or W itself (standard L2 projection).
//   B_ki = int_{overlap} phi^V_i psi_k,   D_kj = int_{Omega_W} phi^W_j psi_k.
// Volume transfer: overlap = cells(V) ∩ cells(W). Surface (mortar) transfer: see mortar.hpp.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "io/operator_io.hpp"
#include "mesh/mesh.hpp"

namespace fracfsi {

enum class Multiplier { Dual, L2 };

struct TransferOptions {
  Multiplier multiplier = Multiplier::Dual;
  std::string src_region, dst_region;  // restrict the volumes (empty: all cells)
  int quadrature_order = -1;           // -1: exact for the integrands of B and D
};

struct TransferStats {
  Index candidate_pairs = 0;     // pairs whose bounding boxes overlap
  Index intersecting_pairs = 0;  // pairs with an intersection of positive measure
  double overlap_measure = 0;    // sum of all intersection measures (= sum of B's entries)
  double seconds_search = 0, seconds_intersection = 0, seconds_assembly = 0;
  // Distribution over the MPI ranks (rank_distribution.hpp): per rank its candidate pairs and the
  // wall and CPU seconds of its own items; `seconds` the whole assembly on the slowest rank.
  int ranks = 1;
  std::vector<double> candidate_pairs_per_rank, seconds_per_rank, cpu_seconds_per_rank;
  double seconds = 0;
};

struct TransferOperator {
  Multiplier multiplier = Multiplier::Dual;
  CsrMatrix B;                 // n_W x n_V
  CsrMatrix D;                 // n_W x n_W (diagonal for Dual)
  CsrMatrix T;                 // n_W x n_V, D^-1 B (Dual only; empty for L2)
  std::vector<char> covered;   // per W node: touched by the overlap
  Eigen::VectorXd coverage;    // per W node: int_overlap phi_k / int phi_k in [0, 1] (lumped L2)
  TransferStats stats;
  // w = T v for nodal values v of V (several columns = components); for L2 through a solve with
  // D restricted to covered nodes. Uncovered nodes get 0.
  Eigen::MatrixXd apply(const Eigen::MatrixXd& v) const;
};

TransferOperator assemble_volume_transfer(const Mesh& src, const Mesh& dst, const TransferOptions& opt);

}  // namespace fracfsi
