#include "fluid/block_ilu_gmres.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

#include "base/error.hpp"
#include "la/solver_checks.hpp"
#include "mesh/mesh.hpp"

namespace fracfsi {

namespace {

using la_detail::Stopwatch;
using BlockMap = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;
using ConstBlockMap = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;

// Node-block ILU(0): the block pattern of A, L (unit lower) and U stored in place, D^-1 apart.
class BlockIlu0 {
 public:
  void compute(const SparseMatrix& A, int bs) {
    bs_ = bs;
    const Index n = A.rows();
    if (n % bs) throw SolverError("gmres-bilu0: matrix size " + std::to_string(n) + " is not a multiple of " +
                                  std::to_string(bs));
    nb_ = n / bs;
    // Block pattern (rows), sorted.
    std::vector<std::vector<int>> rows(static_cast<size_t>(nb_));
    for (int j = 0; j < A.outerSize(); ++j)
      for (SparseMatrix::InnerIterator it(A, j); it; ++it) rows[size_t(it.row() / bs)].push_back(int(j / bs));
    ptr_.assign(size_t(nb_) + 1, 0);
    for (Index i = 0; i < nb_; ++i) {
      auto& r = rows[size_t(i)];
      r.push_back(int(i));
      std::sort(r.begin(), r.end());
      r.erase(std::unique(r.begin(), r.end()), r.end());
      ptr_[size_t(i) + 1] = ptr_[size_t(i)] + Index(r.size());
    }
    col_.resize(size_t(ptr_.back()));
    diag_.resize(size_t(nb_));
    for (Index i = 0; i < nb_; ++i) {
      std::copy(rows[size_t(i)].begin(), rows[size_t(i)].end(), col_.begin() + ptr_[size_t(i)]);
      diag_[size_t(i)] = ptr_[size_t(i)] + Index(std::lower_bound(rows[size_t(i)].begin(), rows[size_t(i)].end(), int(i)) -
                                                   rows[size_t(i)].begin());
      std::vector<int>().swap(rows[size_t(i)]);
    }
    const size_t b2 = size_t(bs) * size_t(bs);
    val_.assign(size_t(ptr_.back()) * b2, 0.0);
    for (int j = 0; j < A.outerSize(); ++j)
      for (SparseMatrix::InnerIterator it(A, j); it; ++it) {
        const Index bi = it.row() / bs, bj = j / bs;
        const Index k = find(bi, bj);
        val_[size_t(k) * b2 + size_t(it.row() % bs) * size_t(bs) + size_t(j % bs)] += it.value();
      }
    inv_.assign(size_t(nb_) * b2, 0.0);
    // IKJ block ILU(0).
    std::vector<Index> pos(static_cast<size_t>(nb_), -1);
    Eigen::MatrixXd L(bs, bs);
    for (Index i = 0; i < nb_; ++i) {
      for (Index p = ptr_[size_t(i)]; p < ptr_[size_t(i) + 1]; ++p) pos[size_t(col_[size_t(p)])] = p;
      for (Index p = ptr_[size_t(i)]; p < diag_[size_t(i)]; ++p) {
        const Index k = col_[size_t(p)];
        BlockMap Aik(&val_[size_t(p) * b2], bs, bs);
        L = Aik * ConstBlockMap(&inv_[size_t(k) * b2], bs, bs);
        Aik = L;
        for (Index q = diag_[size_t(k)] + 1; q < ptr_[size_t(k) + 1]; ++q) {
          const Index pj = pos[size_t(col_[size_t(q)])];
          if (pj < 0) continue;
          BlockMap(&val_[size_t(pj) * b2], bs, bs).noalias() -= L * ConstBlockMap(&val_[size_t(q) * b2], bs, bs);
        }
      }
      Eigen::MatrixXd Dii = ConstBlockMap(&val_[size_t(diag_[size_t(i)]) * b2], bs, bs);
      Eigen::FullPivLU<Eigen::MatrixXd> lu(Dii);
      if (!lu.isInvertible() || !std::isfinite(Dii.norm())) {
        // Zero pivot block (e.g. a pressure dof no element touches): shift it.
        const double s = std::max(Dii.norm(), 1e-300);
        Dii += s * Eigen::MatrixXd::Identity(bs, bs);
        lu.compute(Dii);
        ++shifted_;
      }
      BlockMap(&inv_[size_t(i) * b2], bs, bs) = lu.inverse();
      for (Index p = ptr_[size_t(i)]; p < ptr_[size_t(i) + 1]; ++p) pos[size_t(col_[size_t(p)])] = -1;
    }
  }

  // z = (LU)^-1 r
  void apply(const Vector& r, Vector& z) const {
    const size_t b2 = size_t(bs_) * size_t(bs_);
    z = r;
    Eigen::VectorXd acc(bs_);
    for (Index i = 0; i < nb_; ++i) {
      acc = z.segment(i * bs_, bs_);
      for (Index p = ptr_[size_t(i)]; p < diag_[size_t(i)]; ++p)
        acc.noalias() -= ConstBlockMap(&val_[size_t(p) * b2], bs_, bs_) * z.segment(Index(col_[size_t(p)]) * bs_, bs_);
      z.segment(i * bs_, bs_) = acc;
    }
    for (Index i = nb_ - 1; i >= 0; --i) {
      acc = z.segment(i * bs_, bs_);
      for (Index p = diag_[size_t(i)] + 1; p < ptr_[size_t(i) + 1]; ++p)
        acc.noalias() -= ConstBlockMap(&val_[size_t(p) * b2], bs_, bs_) * z.segment(Index(col_[size_t(p)]) * bs_, bs_);
      z.segment(i * bs_, bs_) = ConstBlockMap(&inv_[size_t(i) * b2], bs_, bs_) * acc;
    }
  }

  int shifted() const { return shifted_; }

 private:
  Index find(Index bi, Index bj) const {
    const auto b = col_.begin() + ptr_[size_t(bi)], e = col_.begin() + ptr_[size_t(bi) + 1];
    return Index(std::lower_bound(b, e, int(bj)) - col_.begin());
  }
  int bs_ = 1;
  Index nb_ = 0;
  std::vector<Index> ptr_, diag_;
  std::vector<int> col_;
  std::vector<double> val_, inv_;
  int shifted_ = 0;
};

class BlockIluGmres : public LinearSolver {
 public:
  BlockIluGmres(const SolverOptions& opt, int bs) : opt_(opt), bs_(bs) { info_.method = "gmres+bilu0"; }

  void factorize(const SparseMatrix& A) override {
    la_detail::check_matrix(A, info_.method);
    Stopwatch sw;
    A_ = A;
    A_.makeCompressed();
    ilu_.compute(A_, bs_);
    info_.setup_seconds = sw.seconds();
    ready_ = true;
  }

  Vector solve(const Vector& b) override {
    if (!ready_) throw SolverError(info_.method + ": solve() without factorize()");
    la_detail::check_rhs(A_, b, info_.method);
    Stopwatch sw;
    const Index n = b.size();
    const int m = std::max(5, opt_.gmres_restart);
    const int max_it = opt_.max_iterations > 0 ? opt_.max_iterations : 3000;
    const double bnorm = b.norm();
    Vector x = Vector::Zero(n);
    info_.iterations = 0;
    if (bnorm == 0) {
      info_.residual = 0;
      info_.seconds = sw.seconds();
      return x;
    }
    std::vector<Vector> V(size_t(m) + 1);
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(m + 1, m);
    Eigen::VectorXd cs(m), sn(m), g(m + 1);
    Vector z, w;
    double rel = 1;
    while (info_.iterations < max_it) {
      Vector r = b - A_ * x;
      double beta = r.norm();
      rel = beta / bnorm;
      if (rel <= opt_.tolerance) break;
      V[0] = r / beta;
      g.setZero();
      g[0] = beta;
      int j = 0;
      for (; j < m && info_.iterations < max_it; ++j) {
        ++info_.iterations;
        ilu_.apply(V[size_t(j)], z);
        w = A_ * z;
        for (int i = 0; i <= j; ++i) {  // modified Gram-Schmidt
          H(i, j) = w.dot(V[size_t(i)]);
          w -= H(i, j) * V[size_t(i)];
        }
        H(j + 1, j) = w.norm();
        const bool happy = !(H(j + 1, j) > 0);  // Krylov space invariant: the solution is in it
        if (!happy) V[size_t(j) + 1] = w / H(j + 1, j);
        for (int i = 0; i < j; ++i) {  // previous Givens rotations
          const double t = cs[i] * H(i, j) + sn[i] * H(i + 1, j);
          H(i + 1, j) = -sn[i] * H(i, j) + cs[i] * H(i + 1, j);
          H(i, j) = t;
        }
        const double den = std::hypot(H(j, j), H(j + 1, j));
        cs[j] = den > 0 ? H(j, j) / den : 1.0;
        sn[j] = den > 0 ? H(j + 1, j) / den : 0.0;
        H(j, j) = den;
        H(j + 1, j) = 0;
        g[j + 1] = -sn[j] * g[j];
        g[j] = cs[j] * g[j];
        rel = std::abs(g[j + 1]) / bnorm;
        if (!std::isfinite(rel)) throw SolverError(info_.method + ": breakdown (non-finite residual)");
        if (rel <= opt_.tolerance || happy) {
          ++j;
          break;
        }
      }
      // x += M^-1 V y, H y = g (upper triangular j x j)
      Eigen::VectorXd y = H.topLeftCorner(j, j).triangularView<Eigen::Upper>().solve(g.head(j));
      Vector s = Vector::Zero(n);
      for (int i = 0; i < j; ++i) s += y[i] * V[size_t(i)];
      ilu_.apply(s, z);
      x += z;
      if (rel <= opt_.tolerance) break;
    }
    la_detail::check_finite(x, info_.method);
    info_.residual = la_detail::relative_residual(A_, x, b);
    info_.seconds = sw.seconds();
    if (!(info_.residual <= 10 * opt_.tolerance))
      throw SolverError(info_.method + ": no convergence after " + std::to_string(info_.iterations) +
                        " iterations, relative residual " + std::to_string(info_.residual) + " (tolerance " +
                        std::to_string(opt_.tolerance) + ")");
    return x;
  }

  SolveInfo info() const override { return info_; }

 private:
  SolverOptions opt_;
  int bs_;
  SparseMatrix A_;
  BlockIlu0 ilu_;
  SolveInfo info_;
  bool ready_ = false;
};

}  // namespace

std::unique_ptr<LinearSolver> make_block_ilu_gmres(const SolverOptions& opt, int block_size) {
  return std::make_unique<BlockIluGmres>(opt, block_size);
}

std::unique_ptr<LinearSolver> make_fluid_linear_solver(const std::string& kind, int dim, long num_nodes,
                                                      const SolverOptions& opt, std::string* chosen) {
  std::string k = kind;
  if (k == "auto") k = (dim == 2 || num_nodes <= kAutoIterativeNodeLimit) ? "umfpack" : "gmres-bilu0";
  if (chosen) *chosen = k;
  if (k == "gmres-bilu0") return make_block_ilu_gmres(opt, dim + 1);
  if (k == "petsc") {  // rows split by whole nodes, the (d+1) x (d+1) node blocks known to PETSc
    SolverOptions o = opt;
    o.block_size = dim + 1;
    return make_solver(k, o);
  }
  try {
    return make_solver(k, opt);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("option '--linear-solver': ") + e.what() + " or gmres-bilu0");
  }
}

}  // namespace fracfsi
