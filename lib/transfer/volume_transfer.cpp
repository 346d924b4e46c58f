// Volume transfer (paper Sec. "Variational Transfer Operators"): for every cell E of the
// destination W, the source cells whose boxes overlap E (bucket-grid search), the exact
// intersection of each pair as simplices (lib/geom), and quadrature on it for B; D from the
// whole cells of W. Cost: linear in the number of intersecting pairs.
#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <chrono>
#include <memory>

#include "base/error.hpp"
#include "base/parallel.hpp"
#include "base/resources.hpp"
#include "fe/quadrature.hpp"
#include "geom/cell_intersect.hpp"
#include "geom/search.hpp"
#include "geom/simplex_quadrature.hpp"
#include "mesh/lookup.hpp"
#include "transfer/affine_local_matrix.hpp"
#include "transfer/cell_evaluator.hpp"
#include "transfer/rank_distribution.hpp"
#include "transfer/source_cell_cache.hpp"
#include "transfer/sparse_accumulator.hpp"
#include "transfer/transfer.hpp"

namespace fracfsi {

namespace {

using Clock = std::chrono::steady_clock;

// Total polynomial degree of a P1/Q1 shape function on an affine cell.
int degree(CellType t) { return is_simplex(t) ? 1 : cell_dim(t); }

std::vector<Index> selected_cells(const Mesh& m, const std::string& region, const char* what) {
  if (!region.empty()) return region_cells(m, region, std::string(what) + " mesh");
  std::vector<Index> all(m.num_cells());
  for (Index c = 0; c < m.num_cells(); ++c) all[c] = c;
  return all;
}

struct CellRef {
  const CellBlock* block;
  Index row;
};
// Same point set: every node of a is a node of b (cells of identical or partly shared meshes).
bool same_cell(const NodeCoords& a, const NodeCoords& b) {
  if (a.rows() != b.rows()) return false;
  const double tol = 1e-13 * (b.colwise().maxCoeff() - b.colwise().minCoeff()).norm();
  for (Index i = 0; i < a.rows(); ++i) {
    bool found = false;
    for (Index j = 0; j < b.rows() && !found; ++j) found = (a.row(i) - b.row(j)).norm() <= tol;
    if (!found) return false;
  }
  return true;
}

CellRef cell_ref(const Mesh& m, Index id) {
  auto [b, r] = m.locate_cell(id);
  return {&m.cells[b], r};
}

// 1. Cells of the two volumes and the search structure over the source cells.
struct VolumeSearch {
  std::vector<Index> vcells, wcells, mine;
  geom::BucketGrid grid;
  bool distributed = false;
  std::vector<int> blocks;  // blocks per row of B and D: every destination cell merges one into each of its rows
  const std::vector<Index>& cells() const { return distributed ? mine : wcells; }
};

// The box of the destination volume: source cells whose padded box misses it are never
// candidates, so the grid holds only the others (a background mesh larger than W stays out).
void keep_candidate_sources(const Mesh& src, const Mesh& dst, VolumeSearch& s) {
  geom::Aabb wbox;
  for (Index wc : s.wcells) {
    const CellRef w = cell_ref(dst, wc);
    wbox.add(geom::cell_box(dst, *w.block, w.row));
  }
  std::vector<geom::Aabb> vboxes;
  std::size_t kept = 0;
  for (Index vc : s.vcells) {
    const CellRef v = cell_ref(src, vc);
    const geom::Aabb b = geom::cell_box(src, *v.block, v.row);
    if (geom::overlaps(b.padded(geom::kSearchPad), wbox)) s.vcells[kept++] = vc, vboxes.push_back(b);
  }
  s.vcells.resize(kept);
  s.grid = geom::BucketGrid(std::move(vboxes));
}

// Under MPI: this rank's destination cells, a spatial block balanced by candidate pairs.
void share_destination_cells(const Mesh& dst, VolumeSearch& s) {
  const auto box = [&](Index i) {
    const CellRef w = cell_ref(dst, s.wcells[std::size_t(i)]);
    return geom::cell_box(dst, *w.block, w.row);
  };
  for (Index i : share_items(
           Index(s.wcells.size()), [&](Index i) { const geom::Aabb b = box(i); return 0.5 * (b.lo + b.hi); },
           [&](Index i) {
             long long n = 0;
             s.grid.for_each(box(i), [&](Index) { ++n; });
             return n;
           }))
    s.mine.push_back(s.wcells[std::size_t(i)]);
}

VolumeSearch search_volumes(const Mesh& src, const Mesh& dst, const TransferOptions& opt) {
  VolumeSearch s;
  s.vcells = selected_cells(src, opt.src_region, "source");
  s.wcells = selected_cells(dst, opt.dst_region, "destination");
  keep_candidate_sources(src, dst, s);
  s.distributed = mpi_size() > 1;
  if (s.distributed) share_destination_cells(dst, s);
  s.blocks.assign(std::size_t(dst.num_points()), 0);
  for (Index wc : s.cells()) {
    const CellRef w = cell_ref(dst, wc);
    for (int k = 0; k < nodes_per_cell(w.block->type); ++k) ++s.blocks[std::size_t(w.block->conn(w.row, k))];
  }
  return s;
}

using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxCellNodes, kMaxCellNodes>;

// One destination cell E.
struct DestCell {
  Index id;
  CellRef w;
  CellType wt;
  int nw;
  NodeCoords Xw;
  Index wnodes[kMaxCellNodes];
  DestCell(const Mesh& dst, Index wc)
      : id(wc), w(cell_ref(dst, wc)), wt(w.block->type), nw(nodes_per_cell(wt)), Xw(cell_coordinates(dst, *w.block, w.row)) {
    for (int k = 0; k < nw; ++k) wnodes[k] = w.block->conn(w.row, k);
  }
};

// One intersecting pair of the current destination cell: its simplices [begin, end) in tets/tris,
// or (points) quadrature points [begin, end) in qp.
struct Hit {
  Index vc;
  std::size_t begin, end;
  bool points;
};

// 2. Per destination cell: dual coefficients, D, candidates, intersections, B. The clock is read
// per phase of each destination cell (intersect all candidates, then assemble), not per pair.
class VolumeAssembler {
 public:
  VolumeAssembler(const Mesh& src, const Mesh& dst, const TransferOptions& opt, VolumeSearch& search, TransferOperator& op)
      : src_(src), dst_(dst), opt_(opt), op_(op), dim_(dst.dim), vcells_(search.vcells), grid_(search.grid),
        Bacc_(dst.num_points(), src.num_points()), Dacc_(dst.num_points(), dst.num_points()),
        cov_(Eigen::VectorXd::Zero(dst.num_points())), lumped_(Eigen::VectorXd::Zero(dst.num_points())), cache_(src) {
    Bacc_.stream_rows(search.blocks);  // rows stream out to CSR when their last destination cell is done
    Dacc_.stream_rows(std::move(search.blocks));
    if (dim_ == 3) wp3_ = std::make_unique<geom::CellPieces3>();
    else wp2_ = std::make_unique<geom::CellPieces2>(), vp2_ = std::make_unique<geom::CellPieces2>();
  }

  void cell(Index wc) {
    const DestCell e(dst_, wc);
    auto ta = Clock::now();
    ew_.reinit(e.wt, e.Xw);
    dual_coefficients_of(e);
    mass(e);
    auto ts = Clock::now();
    t_asm_ += std::chrono::duration<double>(ts - ta).count();
    // Candidates.
    cand_.clear();
    grid_.query(geom::cell_box(dst_, *e.w.block, e.w.row), cand_);
    auto ti = Clock::now();
    op_.stats.seconds_search += std::chrono::duration<double>(ti - ts).count();
    if (cand_.empty()) {  // an empty block: B's rows of E are done
      Bacc_.block_begin(e.wnodes, e.nw);
      Bacc_.block_end();
      return;
    }
    intersect(e);
    ta = Clock::now();
    t_int_ += std::chrono::duration<double>(ta - ti).count();
    assemble_pairs(e);
    t_asm_ += seconds_since(ta);
  }

  // 3. Assemble B, D (under MPI: the ranks' parts summed, the same on every rank); T = D^-1 B for
  // dual multipliers; covered nodes.
  void finish(bool distributed, Clock::time_point t_start, double cpu_start) {
    op_.stats.seconds_intersection = t_int_;
    const Index nW = dst_.num_points();
    auto ta = Clock::now();
    {
      CsrMatrix B = Bacc_.finish(), D = Dacc_.finish();
      op_.B.swap(B);  // Eigen's operator= would copy
      op_.D.swap(D);
    }
    const double t_work = seconds_since(t_start), cpu_work = thread_cpu_seconds() - cpu_start;
    if (distributed) {
      sum_over_ranks(op_.B);
      sum_over_ranks(op_.D);
      sum_over_ranks(cov_.data(), std::size_t(nW));
      sum_over_ranks(lumped_.data(), std::size_t(nW));
    }
    op_.coverage = Eigen::VectorXd::Zero(nW);
    for (Index r = 0; r < nW; ++r)
      if (lumped_(r) > 0) op_.coverage(r) = std::min(1.0, std::max(0.0, cov_(r) / lumped_(r)));
    op_.covered.assign(size_t(nW), 0);
    for (Index r = 0; r < nW; ++r)
      if (op_.B.outerIndexPtr()[r + 1] > op_.B.outerIndexPtr()[r]) op_.covered[size_t(r)] = 1;
    if (opt_.multiplier == Multiplier::Dual) {
      op_.T = op_.B;
      for (Index r = 0; r < nW; ++r) {
        const double d = op_.D.coeff(r, r);
        for (CsrMatrix::InnerIterator it(op_.T, r); it; ++it) it.valueRef() /= d;
      }
    }
    t_asm_ += seconds_since(ta);
    op_.stats.seconds_assembly = t_asm_;
    reduce_stats(op_.stats, t_work, cpu_work, seconds_since(t_start));
  }

 private:
  // Dual coefficients: geometry independent on affine cells (A = diag(M1) M^-1 scales away).
  void dual_coefficients_of(const DestCell& e) {
    if (opt_.multiplier != Multiplier::Dual) return;
    if (ew_.affine()) {
      if (aref_type_ != e.wt) {
        aref_type_ = e.wt;
        Aref_cache_ = dual_coefficients(e.wt, e.Xw, 2 * degree(e.wt));
      }
      A_ = Aref_cache_;
    } else {
      A_ = dual_coefficients(e.wt, e.Xw, 2 * degree(e.wt) + 2);
    }
  }

  // D: lumped mass (dual) or the mass matrix (L2) of the whole cell.
  void mass(const DestCell& e) {
    const int nw = e.nw;
    const int dorder = 2 * degree(e.wt) + (ew_.affine() ? 0 : 2);
    if (qD_.type != e.wt || qD_.order != dorder || qD_.size() == 0) qD_ = rule(e.wt, dorder);
    NodeMatrix dN;
    SmallMatrix M = SmallMatrix::Zero(nw, nw);
    for (Index p = 0; p < qD_.size(); ++p) {
      const Eigen::Vector3d xi = qD_.points.row(p).transpose();
      shape_values(e.wt, xi, Nw_);
      shape_gradients(e.wt, xi, dN);
      const double jw = qD_.weights(p) * std::abs(jacobian_determinant(jacobian(e.Xw, dN.topRows(nw))));
      M += jw * Nw_.head(nw) * Nw_.head(nw).transpose();
    }
    Dacc_.block_begin(e.wnodes, nw);
    for (int k = 0; k < nw; ++k) {
      lumped_(e.wnodes[k]) += M.row(k).sum();
      if (opt_.multiplier == Multiplier::Dual) {
        Dacc_.block_add(k, e.wnodes[k], M.row(k).sum());
      } else {
        for (int j = 0; j < nw; ++j) Dacc_.block_add(k, e.wnodes[j], M(k, j));
      }
    }
    Dacc_.block_end();
  }

  // 2a. Exact intersection of every candidate pair as simplices. Coinciding cells integrate in
  // the reference coordinates of E instead (quadrature points): exact also for non-affine Q1 cells.
  void intersect(const DestCell& e) {
    if (dim_ == 3) geom::cell_pieces(dst_, e.id, *wp3_); else geom::cell_pieces(dst_, e.id, *wp2_);
    hits_.clear();
    tets_.clear();
    tris_.clear();
    qp_.clear();
    for (Index ci : cand_) {
      const Index vc = vcells_[size_t(ci)];
      ++op_.stats.candidate_pairs;
      const SourceCell& v = cache_.get(vc);
      double meas = 0;
      Hit h{vc, 0, 0, false};
      if (v.block->type == e.wt && !ew_.affine() && same_cell(v.X, e.Xw)) meas = coinciding_points(e, h);
      else if (dim_ == 3) {
        h.begin = tets_.size();
        if (v.npieces == 1) meas = geom::intersect(*wp3_, v.piece, &tets_);
        else if (v.npieces == 2) meas = geom::intersect(*wp3_, cache_.pieces3(vc), &tets_);
        h.end = tets_.size();
      } else {
        geom::cell_pieces(src_, vc, *vp2_);
        h.begin = tris_.size();
        meas = geom::intersect(*wp2_, *vp2_, &tris_);
        h.end = tris_.size();
      }
      if (!(meas > 0)) {  // empty, or only round-off slivers: drop what was appended
        if (h.points) qp_.resize(h.begin);
        else if (dim_ == 3) tets_.resize(h.begin);
        else tris_.resize(h.begin);
        continue;
      }
      ++op_.stats.intersecting_pairs;
      op_.stats.overlap_measure += meas;
      hits_.push_back(h);
    }
  }

  // A source cell that coincides with E: quadrature points of E's own rule; returns the measure.
  double coinciding_points(const DestCell& e, Hit& h) {
    const QuadratureRule q = rule(e.wt, opt_.quadrature_order >= 0 ? opt_.quadrature_order : 2 * degree(e.wt) + 2);
    NodeMatrix dN;
    double meas = 0;
    h.points = true;
    h.begin = qp_.size();
    for (Index k = 0; k < q.size(); ++k) {
      const Eigen::Vector3d xi = q.points.row(k).transpose();
      shape_gradients(e.wt, xi, dN);
      const double jw = q.weights(k) * std::abs(jacobian_determinant(jacobian(e.Xw, dN.topRows(e.nw))));
      const Eigen::Vector3d x = map_to_physical(e.wt, e.Xw, xi);
      qp_.push_back({{x.x(), x.y(), x.z()}, jw});
      meas += jw;
    }
    h.end = qp_.size();
    return meas;
  }

  // 2b. B_loc(k, i) = sum_q w_q psi_k(x_q) phi_i(x_q) on the simplices of each pair: affine
  // pairs by mapped simplex vertices (affine_local_matrix), others pointwise.
  void assemble_pairs(const DestCell& e) {
    const int nw = e.nw;
    Bacc_.block_begin(e.wnodes, nw);
    for (const Hit& h : hits_) {
      const SourceCell& v = cache_.get(h.vc);
      const int nv = nodes_per_cell(v.block->type);
      double acc[kMaxCellNodes][kMaxCellNodes] = {};
      local_matrix(e, h, v, acc);
      for (int k = 0; k < nw; ++k) {
        double row = 0;
        for (int i = 0; i < nv; ++i) row += acc[k][i];
        cov_(e.wnodes[k]) += row;
      }
      for (int i = 0; i < nv; ++i) {
        double* col = Bacc_.block_column(v.block->conn(v.row, i));
        if (opt_.multiplier == Multiplier::Dual) {
          for (int k = 0; k < nw; ++k) {
            double b = 0;
            for (int j = 0; j < nw; ++j) b += A_(k, j) * acc[j][i];
            col[k] += b;
          }
        } else {
          for (int k = 0; k < nw; ++k) col[k] += acc[k][i];
        }
      }
    }
    Bacc_.block_end();
  }

  void local_matrix(const DestCell& e, const Hit& h, const SourceCell& v, double (&acc)[kMaxCellNodes][kMaxCellNodes]) {
    const int nw = e.nw, nv = nodes_per_cell(v.block->type);
    const int order = opt_.quadrature_order >= 0 ? opt_.quadrature_order : degree(e.wt) + degree(v.block->type);
    if (!h.points && ew_.affine() && v.ev.affine()) {
      if (dim_ == 3) affine_local_matrix(ew_, v.ev, tets_.data() + h.begin, h.end - h.begin, geom::tet_rule(order), acc);
      else affine_local_matrix(ew_, v.ev, tris_.data() + h.begin, h.end - h.begin, geom::triangle_rule(order), acc);
      return;
    }
    std::size_t p0 = h.begin, p1 = h.end;
    if (!h.points) {
      p0 = qp_.size();
      if (dim_ == 3) geom::append_quadrature(tets_.data() + h.begin, h.end - h.begin, order, qp_);
      else geom::append_quadrature(tris_.data() + h.begin, h.end - h.begin, order, qp_);
      p1 = qp_.size();
    }
    for (std::size_t q = p0; q < p1; ++q) {  // the outer products by hand: no GEMM for 8 x 4
      const Eigen::Vector3d x(qp_[q].x.x, qp_[q].x.y, qp_[q].x.z);
      ew_.values(x, Nw_);
      v.ev.values(x, Nv_);
      for (int k = 0; k < nw; ++k) {
        const double wk = qp_[q].w * Nw_[k];
        for (int i = 0; i < nv; ++i) acc[k][i] += wk * Nv_[i];
      }
    }
  }

  const Mesh &src_, &dst_;
  const TransferOptions& opt_;
  TransferOperator& op_;
  const int dim_;
  const std::vector<Index>& vcells_;
  const geom::BucketGrid& grid_;
  SparseAccumulator Bacc_, Dacc_;
  Eigen::VectorXd cov_, lumped_;
  SourceCellCache cache_;
  std::unique_ptr<geom::CellPieces3> wp3_;
  std::unique_ptr<geom::CellPieces2> wp2_, vp2_;
  std::vector<geom::Tet> tets_;
  std::vector<geom::Triangle2> tris_;
  std::vector<geom::QuadPoint> qp_;
  std::vector<Index> cand_;
  std::vector<Hit> hits_;
  CellEvaluator ew_;
  ShapeVector Nw_, Nv_;
  SmallMatrix A_, Aref_cache_;
  CellType aref_type_ = CellType::Vertex;
  QuadratureRule qD_;  // D's rule, rebuilt only when the type or order changes
  double t_int_ = 0, t_asm_ = 0;
};

}  // namespace

TransferOperator assemble_volume_transfer(const Mesh& src, const Mesh& dst, const TransferOptions& opt) {
  if (src.dim != dst.dim)
    throw InputError("assemble-transfer: source mesh is " + std::to_string(src.dim) + "D, destination " +
                     std::to_string(dst.dim) + "D");
  TransferOperator op;
  op.multiplier = opt.multiplier;
  const auto t_start = Clock::now();
  const double cpu_start = thread_cpu_seconds();
  VolumeSearch search = search_volumes(src, dst, opt);
  op.stats.seconds_search += seconds_since(t_start);
  VolumeAssembler assembler(src, dst, opt, search, op);
  for (Index wc : search.cells()) assembler.cell(wc);
  assembler.finish(search.distributed, t_start, cpu_start);
  return op;
}

Eigen::MatrixXd TransferOperator::apply(const Eigen::MatrixXd& v) const {
  if (v.rows() != B.cols())
    throw InputError("transfer: field has " + std::to_string(v.rows()) + " rows, the operator expects " +
                     std::to_string(B.cols()));
  if (multiplier == Multiplier::Dual) return T * v;
  // L2: solve D w = B v on the covered nodes (D restricted there is SPD).
  std::vector<Index> map(covered.size(), -1), nodes;
  for (size_t k = 0; k < covered.size(); ++k)
    if (covered[k]) map[k] = Index(nodes.size()), nodes.push_back(Index(k));
  std::vector<Eigen::Triplet<double>> t;
  for (Index r : nodes)
    for (CsrMatrix::InnerIterator it(D, r); it; ++it)
      if (map[size_t(it.col())] >= 0) t.emplace_back(int(map[size_t(r)]), int(map[size_t(it.col())]), it.value());
  Eigen::SparseMatrix<double> Dc(Index(nodes.size()), Index(nodes.size()));
  Dc.setFromTriplets(t.begin(), t.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> chol(Dc);
  if (chol.info() != Eigen::Success) throw SolverError("transfer: the L2 mass matrix D is singular on the covered nodes");
  const Eigen::MatrixXd rhs = B * v;
  Eigen::MatrixXd rc(Index(nodes.size()), v.cols());
  for (size_t k = 0; k < nodes.size(); ++k) rc.row(Index(k)) = rhs.row(nodes[k]);
  const Eigen::MatrixXd wc = chol.solve(rc);
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(B.rows(), v.cols());
  for (size_t k = 0; k < nodes.size(); ++k) w.row(nodes[k]) = wc.row(Index(k));
  return w;
}

}  // namespace fracfsi
