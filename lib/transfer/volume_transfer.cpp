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

}  // namespace

TransferOperator assemble_volume_transfer(const Mesh& src, const Mesh& dst, const TransferOptions& opt) {
  if (src.dim != dst.dim)
    throw InputError("assemble-transfer: source mesh is " + std::to_string(src.dim) + "D, destination " +
                     std::to_string(dst.dim) + "D");
  const int dim = dst.dim;
  TransferOperator op;
  op.multiplier = opt.multiplier;
  const Index nV = src.num_points(), nW = dst.num_points();

  // 1. Cells of the two volumes and the search structure over the source cells.
  auto t0 = Clock::now();
  const auto t_start = t0;
  const double cpu_start = thread_cpu_seconds();
  std::vector<Index> vcells = selected_cells(src, opt.src_region, "source");
  const std::vector<Index> wcells = selected_cells(dst, opt.dst_region, "destination");
  // The box of the destination volume: source cells whose padded box misses it are never
  // candidates, so the grid holds only the others (a background mesh larger than W stays out).
  geom::Aabb wbox;
  for (Index wc : wcells) {
    const CellRef w = cell_ref(dst, wc);
    wbox.add(geom::cell_box(dst, *w.block, w.row));
  }
  std::vector<geom::Aabb> vboxes;
  {
    std::size_t kept = 0;
    for (Index vc : vcells) {
      const CellRef v = cell_ref(src, vc);
      const geom::Aabb b = geom::cell_box(src, *v.block, v.row);
      if (geom::overlaps(b.padded(geom::kSearchPad), wbox)) vcells[kept++] = vc, vboxes.push_back(b);
    }
    vcells.resize(kept);
  }
  const geom::BucketGrid grid(std::move(vboxes));
  // Under MPI: this rank's destination cells, a spatial block balanced by candidate pairs.
  std::vector<Index> mine;
  const bool distributed = mpi_size() > 1;
  if (distributed) {
    const auto box = [&](Index i) {
      const CellRef w = cell_ref(dst, wcells[std::size_t(i)]);
      return geom::cell_box(dst, *w.block, w.row);
    };
    for (Index i : share_items(
             Index(wcells.size()), [&](Index i) { const geom::Aabb b = box(i); return 0.5 * (b.lo + b.hi); },
             [&](Index i) {
               long long n = 0;
               grid.for_each(box(i), [&](Index) { ++n; });
               return n;
             }))
      mine.push_back(wcells[std::size_t(i)]);
  }
  const std::vector<Index>& cells = distributed ? mine : wcells;
  // Blocks per row of B and D: every destination cell merges one block into each of its rows.
  std::vector<int> blocks(std::size_t(nW), 0);
  for (Index wc : cells) {
    const CellRef w = cell_ref(dst, wc);
    for (int k = 0; k < nodes_per_cell(w.block->type); ++k) ++blocks[std::size_t(w.block->conn(w.row, k))];
  }
  op.stats.seconds_search += seconds_since(t0);

  // 2. Per destination cell: dual coefficients, D, candidates, intersections, B. The clock is
  // read per phase of each destination cell (intersect all candidates, then assemble), not per pair.
  using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxCellNodes, kMaxCellNodes>;
  SparseAccumulator Bacc(nW, nV), Dacc(nW, nW);
  Bacc.stream_rows(blocks);  // rows stream out to CSR when their last destination cell is done
  Dacc.stream_rows(std::move(blocks));
  Eigen::VectorXd cov = Eigen::VectorXd::Zero(nW), lumped = Eigen::VectorXd::Zero(nW);
  SourceCellCache cache(src);
  std::unique_ptr<geom::CellPieces3> wp3;
  std::unique_ptr<geom::CellPieces2> wp2, vp2;
  if (dim == 3) wp3 = std::make_unique<geom::CellPieces3>();
  else wp2 = std::make_unique<geom::CellPieces2>(), vp2 = std::make_unique<geom::CellPieces2>();
  std::vector<geom::Tet> tets;
  std::vector<geom::Triangle2> tris;
  std::vector<geom::QuadPoint> qp;
  std::vector<Index> cand;
  // One intersecting pair of the current destination cell: its simplices [begin, end) in tets/tris,
  // or (points) quadrature points [begin, end) in qp.
  struct Hit {
    Index vc;
    std::size_t begin, end;
    bool points;
  };
  std::vector<Hit> hits;
  CellEvaluator ew;
  ShapeVector Nw, Nv;
  SmallMatrix A, Aref_cache;
  CellType aref_type = CellType::Vertex;
  QuadratureRule qD;  // D's rule, rebuilt only when the type or order changes
  double t_int = 0, t_asm = 0;

  for (Index wc : cells) {
    const CellRef w = cell_ref(dst, wc);
    const CellType wt = w.block->type;
    const int nw = nodes_per_cell(wt);
    const NodeCoords Xw = cell_coordinates(dst, *w.block, w.row);
    Index wnodes[kMaxCellNodes];
    for (int k = 0; k < nw; ++k) wnodes[k] = w.block->conn(w.row, k);
    auto ta = Clock::now();
    ew.reinit(wt, Xw);
    // Dual coefficients: geometry independent on affine cells (A = diag(M1) M^-1 scales away).
    if (opt.multiplier == Multiplier::Dual) {
      if (ew.affine()) {
        if (aref_type != wt) {
          aref_type = wt;
          Aref_cache = dual_coefficients(wt, Xw, 2 * degree(wt));
        }
        A = Aref_cache;
      } else {
        A = dual_coefficients(wt, Xw, 2 * degree(wt) + 2);
      }
    }
    // D: lumped mass (dual) or the mass matrix (L2) of the whole cell.
    {
      const int dorder = 2 * degree(wt) + (ew.affine() ? 0 : 2);
      if (qD.type != wt || qD.order != dorder || qD.size() == 0) qD = rule(wt, dorder);
      NodeMatrix dN;
      SmallMatrix M = SmallMatrix::Zero(nw, nw);
      for (Index p = 0; p < qD.size(); ++p) {
        const Eigen::Vector3d xi = qD.points.row(p).transpose();
        shape_values(wt, xi, Nw);
        shape_gradients(wt, xi, dN);
        const double jw = qD.weights(p) * std::abs(jacobian_determinant(jacobian(Xw, dN.topRows(nw))));
        M += jw * Nw.head(nw) * Nw.head(nw).transpose();
      }
      Dacc.block_begin(wnodes, nw);
      for (int k = 0; k < nw; ++k) {
        lumped(wnodes[k]) += M.row(k).sum();
        if (opt.multiplier == Multiplier::Dual) {
          Dacc.block_add(k, wnodes[k], M.row(k).sum());
        } else {
          for (int j = 0; j < nw; ++j) Dacc.block_add(k, wnodes[j], M(k, j));
        }
      }
      Dacc.block_end();
    }
    auto ts = Clock::now();
    t_asm += std::chrono::duration<double>(ts - ta).count();

    // Candidates.
    cand.clear();
    grid.query(geom::cell_box(dst, *w.block, w.row), cand);
    auto ti = Clock::now();
    op.stats.seconds_search += std::chrono::duration<double>(ti - ts).count();
    if (cand.empty()) {  // an empty block: B's rows of E are done
      Bacc.block_begin(wnodes, nw);
      Bacc.block_end();
      continue;
    }

    // 2a. Exact intersection of every candidate pair as simplices. Coinciding cells integrate in
    // the reference coordinates of E instead (quadrature points): exact also for non-affine Q1 cells.
    if (dim == 3) geom::cell_pieces(dst, wc, *wp3); else geom::cell_pieces(dst, wc, *wp2);
    hits.clear();
    tets.clear();
    tris.clear();
    qp.clear();
    for (Index ci : cand) {
      const Index vc = vcells[size_t(ci)];
      ++op.stats.candidate_pairs;
      const SourceCell& v = cache.get(vc);
      double meas = 0;
      Hit h{vc, 0, 0, false};
      if (v.block->type == wt && !ew.affine() && same_cell(v.X, Xw)) {
        const QuadratureRule q = rule(wt, opt.quadrature_order >= 0 ? opt.quadrature_order : 2 * degree(wt) + 2);
        NodeMatrix dN;
        h.points = true;
        h.begin = qp.size();
        for (Index k = 0; k < q.size(); ++k) {
          const Eigen::Vector3d xi = q.points.row(k).transpose();
          shape_gradients(wt, xi, dN);
          const double jw = q.weights(k) * std::abs(jacobian_determinant(jacobian(Xw, dN.topRows(nw))));
          const Eigen::Vector3d x = map_to_physical(wt, Xw, xi);
          qp.push_back({{x.x(), x.y(), x.z()}, jw});
          meas += jw;
        }
        h.end = qp.size();
      } else if (dim == 3) {
        h.begin = tets.size();
        if (v.npieces == 1) meas = geom::intersect(*wp3, v.piece, &tets);
        else if (v.npieces == 2) meas = geom::intersect(*wp3, cache.pieces3(vc), &tets);
        h.end = tets.size();
      } else {
        geom::cell_pieces(src, vc, *vp2);
        h.begin = tris.size();
        meas = geom::intersect(*wp2, *vp2, &tris);
        h.end = tris.size();
      }
      if (!(meas > 0)) {  // empty, or only round-off slivers: drop what was appended
        if (h.points) qp.resize(h.begin);
        else if (dim == 3) tets.resize(h.begin);
        else tris.resize(h.begin);
        continue;
      }
      ++op.stats.intersecting_pairs;
      op.stats.overlap_measure += meas;
      hits.push_back(h);
    }
    ta = Clock::now();
    t_int += std::chrono::duration<double>(ta - ti).count();

    // 2b. B_loc(k, i) = sum_q w_q psi_k(x_q) phi_i(x_q) on the simplices of each pair: affine
    // pairs by mapped simplex vertices (affine_local_matrix), others pointwise.
    Bacc.block_begin(wnodes, nw);
    for (const Hit& h : hits) {
      const SourceCell& v = cache.get(h.vc);
      const CellType vt = v.block->type;
      const int nv = nodes_per_cell(vt);
      const int order = opt.quadrature_order >= 0 ? opt.quadrature_order : degree(wt) + degree(vt);
      double acc[kMaxCellNodes][kMaxCellNodes] = {};
      if (!h.points && ew.affine() && v.ev.affine()) {
        if (dim == 3) affine_local_matrix(ew, v.ev, tets.data() + h.begin, h.end - h.begin, geom::tet_rule(order), acc);
        else affine_local_matrix(ew, v.ev, tris.data() + h.begin, h.end - h.begin, geom::triangle_rule(order), acc);
      } else {
        std::size_t p0 = h.begin, p1 = h.end;
        if (!h.points) {
          p0 = qp.size();
          if (dim == 3) geom::append_quadrature(tets.data() + h.begin, h.end - h.begin, order, qp);
          else geom::append_quadrature(tris.data() + h.begin, h.end - h.begin, order, qp);
          p1 = qp.size();
        }
        for (std::size_t q = p0; q < p1; ++q) {  // the outer products by hand: no GEMM for 8 x 4
          const Eigen::Vector3d x(qp[q].x.x, qp[q].x.y, qp[q].x.z);
          ew.values(x, Nw);
          v.ev.values(x, Nv);
          for (int k = 0; k < nw; ++k) {
            const double wk = qp[q].w * Nw[k];
            for (int i = 0; i < nv; ++i) acc[k][i] += wk * Nv[i];
          }
        }
      }
      for (int k = 0; k < nw; ++k) {
        double row = 0;
        for (int i = 0; i < nv; ++i) row += acc[k][i];
        cov(wnodes[k]) += row;
      }
      for (int i = 0; i < nv; ++i) {
        double* col = Bacc.block_column(v.block->conn(v.row, i));
        if (opt.multiplier == Multiplier::Dual) {
          for (int k = 0; k < nw; ++k) {
            double b = 0;
            for (int j = 0; j < nw; ++j) b += A(k, j) * acc[j][i];
            col[k] += b;
          }
        } else {
          for (int k = 0; k < nw; ++k) col[k] += acc[k][i];
        }
      }
    }
    Bacc.block_end();
    t_asm += seconds_since(ta);
  }
  op.stats.seconds_intersection = t_int;

  // 3. Assemble B, D (under MPI: the ranks' parts summed, the same on every rank); T = D^-1 B for dual
  // multipliers; covered nodes.
  auto ta = Clock::now();
  {
    CsrMatrix B = Bacc.finish(), D = Dacc.finish();
    op.B.swap(B);  // Eigen's operator= would copy
    op.D.swap(D);
  }
  const double t_work = seconds_since(t_start), cpu_work = thread_cpu_seconds() - cpu_start;
  if (distributed) {
    sum_over_ranks(op.B);
    sum_over_ranks(op.D);
    sum_over_ranks(cov.data(), std::size_t(nW));
    sum_over_ranks(lumped.data(), std::size_t(nW));
  }
  op.coverage = Eigen::VectorXd::Zero(nW);
  for (Index r = 0; r < nW; ++r)
    if (lumped(r) > 0) op.coverage(r) = std::min(1.0, std::max(0.0, cov(r) / lumped(r)));
  op.covered.assign(size_t(nW), 0);
  for (Index r = 0; r < nW; ++r)
    if (op.B.outerIndexPtr()[r + 1] > op.B.outerIndexPtr()[r]) op.covered[size_t(r)] = 1;
  if (opt.multiplier == Multiplier::Dual) {
    op.T = op.B;
    for (Index r = 0; r < nW; ++r) {
      const double d = op.D.coeff(r, r);
      for (CsrMatrix::InnerIterator it(op.T, r); it; ++it) it.valueRef() /= d;
    }
  }
  t_asm += seconds_since(ta);
  op.stats.seconds_assembly = t_asm;
  reduce_stats(op.stats, t_work, cpu_work, seconds_since(t_start));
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
