#include "transfer/transfer_io.hpp"

#include "base/error.hpp"
#include "io/mesh_io.hpp"
#include "io/operator_io.hpp"

namespace fracfsi {

namespace {

void write_stats(h5::File& f, const TransferStats& s) {
  write_result(f, "transfer/candidate_pairs", {double(s.candidate_pairs)}, "1");
  write_result(f, "transfer/intersecting_pairs", {double(s.intersecting_pairs)}, "1");
  write_result(f, "transfer/overlap_measure", {s.overlap_measure}, "m^d");
  write_result(f, "transfer/seconds_search", {s.seconds_search}, "s");
  write_result(f, "transfer/seconds_intersection", {s.seconds_intersection}, "s");
  write_result(f, "transfer/seconds_assembly", {s.seconds_assembly}, "s");
  // the distribution over the MPI ranks (1 when serial) and the whole assembly on the slowest rank
  write_result(f, "transfer/ranks", {double(s.ranks)}, "1");
  write_result(f, "transfer/candidate_pairs_per_rank", s.candidate_pairs_per_rank, "1");
  write_result(f, "transfer/seconds_per_rank", s.seconds_per_rank, "s");
  write_result(f, "transfer/cpu_seconds_per_rank", s.cpu_seconds_per_rank, "s");
  write_result(f, "transfer/seconds", {s.seconds}, "s");
}

OperatorInfo info(const SpaceNames& n, const TransferStats& s, const char* what) {
  OperatorInfo i;
  i.row_space = n.dst;
  i.col_space = n.src;
  i.text["meaning"] = what;
  i.numbers["candidate_pairs"] = double(s.candidate_pairs);
  i.numbers["intersecting_pairs"] = double(s.intersecting_pairs);
  i.numbers["overlap_measure"] = s.overlap_measure;
  i.numbers["ranks"] = double(s.ranks);
  return i;
}

}  // namespace

void write_transfer(h5::File& f, const TransferOperator& op, const SpaceNames& names) {
  const char* mult = op.multiplier == Multiplier::Dual ? "dual" : "l2";
  auto iB = info(names, op.stats, "B_ki = int phi^src_i psi_k over the overlap");
  auto iD = info(names, op.stats, "D_kj = int phi^dst_j psi_k over the destination cells");
  iD.row_space = iD.col_space = names.dst;
  iB.text["multiplier"] = iD.text["multiplier"] = mult;
  write_operator(f, "B", op.B, iB);
  write_operator(f, "D", op.D, iD);
  if (op.multiplier == Multiplier::Dual) {
    auto iT = info(names, op.stats, "T = D^-1 B");
    iT.text["multiplier"] = mult;
    write_operator(f, "T", op.T, iT);
  }
  Field cov{"covered", Location::Point, "1", {}};
  cov.values.resize(Index(op.covered.size()), 1);
  for (size_t k = 0; k < op.covered.size(); ++k) cov.values(Index(k), 0) = op.covered[k];
  write_field(f, cov);
  if (op.coverage.size() == Index(op.covered.size()))
    write_field(f, Field{"coverage", Location::Point, "1", op.coverage});
  write_stats(f, op.stats);
}

void write_mortar(h5::File& f, const MortarOperator& op, Index rows, Index cols, int dim, const SpaceNames& names) {
  auto expand = [&](const CsrMatrix& A) {
    std::vector<Eigen::Triplet<double, Index>> t;
    for (Index r = 0; r < A.outerSize(); ++r)
      for (CsrMatrix::InnerIterator it(A, r); it; ++it)
        t.emplace_back(op.nonmortar_nodes[size_t(r)], op.mortar_nodes[size_t(it.col())], it.value());
    CsrMatrix G(rows, cols);
    G.setFromTriplets(t.begin(), t.end());
    return G;
  };
  CsrMatrix Dg(rows, rows);
  std::vector<Eigen::Triplet<double, Index>> td;
  for (size_t k = 0; k < op.nonmortar_nodes.size(); ++k)
    td.emplace_back(op.nonmortar_nodes[k], op.nonmortar_nodes[k], op.D(Index(k)));
  Dg.setFromTriplets(td.begin(), td.end());
  auto iB = info(names, op.stats, "mortar B_ki = int psi_k (phi^mortar_i o Phi) over the non-mortar boundary");
  auto iD = info(names, op.stats, "mortar D_kk = int phi_k psi_k over the non-mortar boundary");
  auto iT = info(names, op.stats, "T_C = D^-1 B (eq_contact_constr_discrete)");
  iD.col_space = names.dst;
  write_operator(f, "B", expand(op.B), iB);
  write_operator(f, "D", Dg, iD);
  write_operator(f, "T", expand(op.T), iT);
  Field gap{"gap", Location::Point, "m", {}}, nrm{"normal", Location::Point, "1", {}},
      nm{"nonmortar", Location::Point, "1", {}};
  gap.values.setZero(rows, 1);
  nrm.values.setZero(rows, dim);
  nm.values.setZero(rows, 1);
  for (size_t k = 0; k < op.nonmortar_nodes.size(); ++k) {
    const Index n = op.nonmortar_nodes[k];
    gap.values(n, 0) = op.gap(Index(k));
    nrm.values.row(n) = op.normals.row(Index(k)).head(dim);
    nm.values(n, 0) = op.projected[k] ? 1.0 : 0.5;  // 0.5: on the boundary but no mortar image
  }
  write_field(f, gap);
  write_field(f, nrm);
  write_field(f, nm);
  write_stats(f, op.stats);
}

TransferOperator read_transfer(const h5::File& f) {
  TransferOperator op;
  op.B = read_operator(f, "B");
  op.D = read_operator(f, "D");
  const bool dual = f.exists("/operators/T");
  op.multiplier = dual ? Multiplier::Dual : Multiplier::L2;
  if (dual) op.T = read_operator(f, "T");
  if (op.D.rows() != op.B.rows() || op.D.cols() != op.B.rows())
    throw InputError(f.where("/operators/D") + "shape does not match B");
  op.covered.assign(size_t(op.B.rows()), 0);
  for (Index r = 0; r < op.B.rows(); ++r) op.covered[size_t(r)] = op.B.outerIndexPtr()[r + 1] > op.B.outerIndexPtr()[r];
  return op;
}

}  // namespace fracfsi
