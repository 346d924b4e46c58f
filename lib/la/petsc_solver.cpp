#include "la/petsc_solver.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "base/error.hpp"
#include "base/format.hpp"
#include "base/parallel.hpp"
#include "la/petsc_fieldsplit.hpp"
#include "la/solver_checks.hpp"

#ifdef FRACFSI_HAVE_PETSC
#include <petscksp.h>
#endif

namespace fracfsi {

#ifdef FRACFSI_HAVE_PETSC

namespace {

std::string num(double v) { return format_number(v); }

void check(PetscErrorCode ierr, const char* what) {
  if (ierr != 0) throw SolverError(std::string("petsc: ") + what + " failed (PETSc error " + std::to_string(ierr) + ")");
}

// Symmetric to rounding with a positive diagonal on every row that has entries (a rank's partial
// matrix leaves the rows of other ranks' elements empty), the same answer on every rank.
bool partial_looks_spd(const SparseMatrix& A) {
  bool ok = A.rows() == A.cols();
  for (int j = 0; ok && j < A.outerSize(); ++j)
    if (A.outerIndexPtr()[j + 1] > A.outerIndexPtr()[j] && !(A.coeff(j, j) > 0)) ok = false;
  if (ok) {
    const SparseMatrix At = A.transpose();
    ok = (A - At).norm() <= 1e-12 * A.norm();
  }
  return mpi_max(ok ? 0.0 : 1.0) == 0.0;
}

class PetscSolver : public LinearSolver {
 public:
  PetscSolver(const SolverOptions& opt, bool fieldsplit) : opt_(opt), fieldsplit_(fieldsplit) {}
  ~PetscSolver() override { destroy(); }

  bool supports_partial() const override { return true; }

  // Replicated matrix: every rank holds the whole A and inserts its own rows.
  void factorize(const SparseMatrix& A) override { setup(A, false); }
  // Distributed assembly: the sum of the ranks' partial matrices (part-boundary rows sent to their owner).
  void factorize_partial(const SparseMatrix& local) override { setup(local, true); }
  void factorize_partial_and_free(SparseMatrix& local) override { setup(local, true, &local); }
  void free_preconditioner() override {  // fieldsplit: setup() makes a new KSP and S_p anyway
    if (!fieldsplit_ || !petsc_initialized()) return;
    if (ksp_) KSPDestroy(&ksp_);
    if (Sp_) MatDestroy(&Sp_);
#ifdef __GLIBC__
    malloc_trim(0);  // the hierarchies' many small blocks back to the system before the next matrix
#endif
  }

  Vector solve(const Vector& b) override {
    if (!M_ || !ksp_) throw SolverError("petsc: solve() without factorize()");
    if (b.size() != n_) throw SolverError(info_.method + ": right-hand side of size " + std::to_string(b.size()) +
                                          " for a matrix of size " + std::to_string(n_));
    la_detail::Stopwatch sw;
    PetscScalar* pb;
    VecGetArray(b_, &pb);
    for (PetscInt i = 0; i < nloc_; ++i) pb[i] = b[old_of_local(i)];
    if (!flip_.empty())
      for (PetscInt i = 0; i < nloc_; ++i) pb[i] *= flip_[std::size_t(i)];
    VecRestoreArray(b_, &pb);
    check(KSPSolve(ksp_, b_, x_), "KSPSolve");
    KSPConvergedReason reason;
    PetscInt its;
    KSPGetConvergedReason(ksp_, &reason);
    KSPGetIterationNumber(ksp_, &its);
    info_.iterations = int(its);
    // true residual |b - A x| / |b| on the distributed vectors
    PetscReal nb = 0, nr = 0;
    check(MatMult(M_, x_, r_), "MatMult");
    check(VecAYPX(r_, -1.0, b_), "VecAYPX");
    VecNorm(r_, NORM_2, &nr);
    VecNorm(b_, NORM_2, &nb);
    info_.residual = nb > 0 ? double(nr / nb) : double(nr);
    check(VecScatterBegin(gather_, x_, xall_, INSERT_VALUES, SCATTER_FORWARD), "VecScatterBegin");
    check(VecScatterEnd(gather_, x_, xall_, INSERT_VALUES, SCATTER_FORWARD), "VecScatterEnd");
    Vector x(b.size());
    const PetscScalar* px;
    VecGetArrayRead(xall_, &px);
    for (Eigen::Index i = 0; i < x.size(); ++i) x[i] = px[new_of_old(i)];
    VecRestoreArrayRead(xall_, &px);
    info_.seconds = sw.seconds();
    PetscReal rtol, atol, dtol;
    PetscInt maxit;
    KSPGetTolerances(ksp_, &rtol, &atol, &dtol, &maxit);
    if (reason < 0)
      throw SolverError(info_.method + ": no convergence (" + KSPConvergedReasons[reason] + ") after " +
                        std::to_string(its) + " iterations, relative residual " + num(info_.residual) + " (tolerance " +
                        num(rtol) + ")");
    la_detail::check_finite(x, info_.method);
    if (opt_.residual_check_factor > 0 && !(info_.residual <= opt_.residual_check_factor * rtol))
      throw SolverError(info_.method + ": true relative residual " + num(info_.residual) + " after " +
                        std::to_string(its) + " iterations, above " + num(opt_.residual_check_factor) +
                        " x tolerance " + num(rtol) + " (singular system?)");
    return x;
  }

  SolveInfo info() const override { return info_; }

 private:
  // Rows of whole nodes per rank: contiguous ranges, or the nodes of opt_.node_rank renumbered rank
  // by rank (perm_: node -> PETSc node, iperm_ its inverse).
  void layout(Eigen::Index n) {
    if (n == n_ && bs_ > 0) return;
    n_ = PetscInt(n);
    nest_ = fieldsplit_ && mpi_size() == 1 && opt_.block_size > 1 && n % opt_.block_size == 0;
    bs_ = opt_.block_size > 1 && n % opt_.block_size == 0 ? opt_.block_size : 1;
    const int size = mpi_size(), rank = mpi_rank();
    const PetscInt nb = n_ / bs_;
    permuted_ = size > 1 && PetscInt(opt_.node_rank.size()) == nb;
    if (size > 1 && !opt_.node_rank.empty() && !permuted_)
      throw SolverError("petsc: node_rank has " + std::to_string(opt_.node_rank.size()) + " entries for " +
                        std::to_string(nb) + " nodes");
    if (permuted_) {
      std::vector<PetscInt> first(std::size_t(size) + 1, 0);
      for (int r : opt_.node_rank) {
        if (r < 0 || r >= size) throw SolverError("petsc: node_rank names rank " + std::to_string(r));
        ++first[std::size_t(r) + 1];
      }
      for (int r = 0; r < size; ++r) first[std::size_t(r) + 1] += first[std::size_t(r)];
      perm_.resize(std::size_t(nb));
      iperm_.resize(std::size_t(nb));
      std::vector<PetscInt> next(first.begin(), first.end() - 1);
      for (PetscInt k = 0; k < nb; ++k) {
        const PetscInt p = next[std::size_t(opt_.node_rank[std::size_t(k)])]++;
        perm_[std::size_t(k)] = p, iperm_[std::size_t(p)] = k;
      }
      first_ = first;
    } else {  // rank r owns nodes [r*q + min(r, m), ...) of q = nb/size, m = nb%size
      const PetscInt q = nb / size, m = nb % size;
      first_.assign(std::size_t(size) + 1, 0);
      for (int r = 0; r < size; ++r) first_[std::size_t(r) + 1] = first_[std::size_t(r)] + q + (r < m ? 1 : 0);
    }
    rstart_ = bs_ * first_[std::size_t(rank)];
    nloc_ = bs_ * (first_[std::size_t(rank) + 1] - first_[std::size_t(rank)]);
    destroy_matrix();
  }
  PetscInt new_of_old(Eigen::Index i) const {
    if (nest_) {  // velocity of node k at k*d + c, its pressure after all velocities
      const PetscInt k = PetscInt(i) / bs_, c = PetscInt(i) % bs_, d = bs_ - 1;
      return c < d ? k * d + c : (n_ / bs_) * d + k;
    }
    return permuted_ ? bs_ * perm_[std::size_t(i / bs_)] + PetscInt(i % bs_) : PetscInt(i);
  }
  Eigen::Index old_of_local(PetscInt i) const {
    const PetscInt g = rstart_ + i;
    if (nest_) {
      const PetscInt d = bs_ - 1, nu = (n_ / bs_) * d;
      return Eigen::Index(g < nu ? (g / d) * bs_ + g % d : (g - nu) * bs_ + d);
    }
    return permuted_ ? Eigen::Index(bs_ * iperm_[std::size_t(g / bs_)] + g % bs_) : Eigen::Index(g);
  }
  void create_matrix() {
    check(MatCreate(PETSC_COMM_WORLD, &M_), "MatCreate");
    check(MatSetSizes(M_, nloc_, nloc_, n_, n_), "MatSetSizes");
    check(MatSetType(M_, MATAIJ), "MatSetType");
    check(MatSetBlockSize(M_, bs_), "MatSetBlockSize");
  }
  // fieldsplit on one rank: the four velocity/pressure blocks of A as CSR arrays that PETSc uses in
  // place (MatCreateSeqAIJWithArrays), composed as a MATNEST, so that PCFIELDSPLIT takes the blocks
  // without copying them; the PETSc numbering is new_of_old's (velocities, then pressures). A
  // matrix of the pattern already held only overwrites the values.
  void set_blocks_serial(const SparseMatrix& A) {
    const PetscInt d = bs_ - 1, nb = n_ / bs_;
    auto part = [&](Eigen::Index i) { return int(i % bs_ == d); };
    auto local = [&](Eigen::Index i) { return part(i) ? PetscInt(i / bs_) : PetscInt(i / bs_) * d + PetscInt(i % bs_); };
    const PetscInt rows[2] = {nb * d, nb};
    std::array<std::vector<PetscInt>, 4> ia;
    for (int b = 0; b < 4; ++b) ia[std::size_t(b)].assign(std::size_t(rows[b / 2]) + 1, 0);
    for (int j = 0; j < A.outerSize(); ++j)
      for (SparseMatrix::InnerIterator it(A, j); it; ++it)
        ++ia[std::size_t(2 * part(it.row()) + part(j))][std::size_t(local(it.row())) + 1];
    for (auto& v : ia)
      for (std::size_t i = 0; i + 1 < v.size(); ++i) v[i + 1] += v[i];
    bool same = M_ != nullptr;
    for (int b = 0; b < 4 && same; ++b) same = ia[std::size_t(b)] == bia_[std::size_t(b)];
    std::array<std::vector<PetscInt>, 4> next;
    for (int b = 0; b < 4; ++b) next[std::size_t(b)].assign(ia[std::size_t(b)].begin(), ia[std::size_t(b)].end() - 1);
    for (int j = 0; same && j < A.outerSize(); ++j)
      for (SparseMatrix::InnerIterator it(A, j); same && it; ++it) {
        const std::size_t b = std::size_t(2 * part(it.row()) + part(j));
        same = bja_[b][std::size_t(next[b][std::size_t(local(it.row()))]++)] == local(j);
      }
    if (!same) {
      if (M_) MatDestroy(&M_);
      for (int b = 0; b < 4; ++b) {
        bia_[std::size_t(b)] = std::move(ia[std::size_t(b)]);
        bja_[std::size_t(b)].assign(std::size_t(bia_[std::size_t(b)].back()), 0);
        bva_[std::size_t(b)].assign(std::size_t(bia_[std::size_t(b)].back()), 0.0);
      }
    }
    for (int b = 0; b < 4; ++b) next[std::size_t(b)].assign(bia_[std::size_t(b)].begin(), bia_[std::size_t(b)].end() - 1);
    for (int j = 0; j < A.outerSize(); ++j)
      for (SparseMatrix::InnerIterator it(A, j); it; ++it) {
        const std::size_t b = std::size_t(2 * part(it.row()) + part(j));
        const std::size_t pos = std::size_t(next[b][std::size_t(local(it.row()))]++);
        bja_[b][pos] = local(j), bva_[b][pos] = it.value();
      }
    // The pressure rows: negated where the diagonal is negative; pinned where only the diagonal is set.
    for (PetscInt k = 0; k < nb; ++k) {
      double diag = 0;
      bool coupled = false;
      for (int b : {2, 3})
        for (PetscInt q = bia_[std::size_t(b)][std::size_t(k)]; q < bia_[std::size_t(b)][std::size_t(k) + 1]; ++q) {
          if (b == 3 && bja_[3][std::size_t(q)] == k) diag = bva_[3][std::size_t(q)];
          else coupled = coupled || bva_[std::size_t(b)][std::size_t(q)] != 0.0;
        }
      if (!coupled) pinned_[std::size_t(k)] = 1;
      if (!(diag < 0)) continue;
      flip_[std::size_t(nb * d + k)] = -1;
      for (int b : {2, 3})
        for (PetscInt q = bia_[std::size_t(b)][std::size_t(k)]; q < bia_[std::size_t(b)][std::size_t(k) + 1]; ++q)
          bva_[std::size_t(b)][std::size_t(q)] = -bva_[std::size_t(b)][std::size_t(q)];
    }
    if (same) {  // new values under the blocks: new object states, the PC is set up again
      for (int b = 0; b < 4; ++b) {
        Mat blk;
        PetscScalar* a;
        check(MatNestGetSubMat(M_, b / 2, b % 2, &blk), "MatNestGetSubMat");
        check(MatSeqAIJGetArray(blk, &a), "MatSeqAIJGetArray");
        check(MatSeqAIJRestoreArray(blk, &a), "MatSeqAIJRestoreArray");
      }
      check(MatAssemblyBegin(M_, MAT_FINAL_ASSEMBLY), "MatAssemblyBegin (nest)");
      check(MatAssemblyEnd(M_, MAT_FINAL_ASSEMBLY), "MatAssemblyEnd (nest)");
      return;
    }
    Mat blk[4];
    for (int b = 0; b < 4; ++b)
      check(MatCreateSeqAIJWithArrays(PETSC_COMM_WORLD, rows[b / 2], rows[b % 2], bia_[std::size_t(b)].data(),
                                      bja_[std::size_t(b)].data(), bva_[std::size_t(b)].data(), &blk[b]),
            "MatCreateSeqAIJWithArrays (block)");
    check(MatSetBlockSize(blk[0], d), "MatSetBlockSize (velocity block)");
    check(MatCreateNest(PETSC_COMM_WORLD, 2, nullptr, 2, nullptr, blk, &M_), "MatCreateNest");
    for (Mat& m : blk) MatDestroy(&m);  // the nest holds them
  }
  // One rank: A's CSR in arrays that the PETSc matrix uses in place (MatCreateSeqAIJWithArrays, no
  // copy); a matrix of the pattern already held only overwrites the values.
  void set_rows_serial(const SparseMatrix& A) {
    std::vector<PetscInt> ia(std::size_t(n_) + 1, 0);
    for (Eigen::Index k = 0; k < A.nonZeros(); ++k) ++ia[std::size_t(A.innerIndexPtr()[k]) + 1];
    for (PetscInt i = 0; i < n_; ++i) ia[std::size_t(i) + 1] += ia[std::size_t(i)];
    bool same = M_ && ia == ia_;
    std::vector<PetscInt> next(ia.begin(), ia.end() - 1);
    for (int j = 0; same && j < A.outerSize(); ++j)  // the same columns in each row
      for (SparseMatrix::InnerIterator it(A, j); same && it; ++it) same = ja_[std::size_t(next[std::size_t(it.row())]++)] == j;
    if (!same) {
      if (M_) MatDestroy(&M_);  // a KSP holding it reads no values of it when it is replaced
      ia_ = std::move(ia);
      ja_.assign(std::size_t(ia_.back()), 0);
      va_.assign(std::size_t(ia_.back()), 0.0);
    }
    next.assign(ia_.begin(), ia_.end() - 1);
    for (int j = 0; j < A.outerSize(); ++j)
      for (SparseMatrix::InnerIterator it(A, j); it; ++it) {
        const std::size_t pos = std::size_t(next[std::size_t(it.row())]++);
        ja_[pos] = j, va_[pos] = it.value();
      }
    if (fieldsplit_)
      for (PetscInt i = bs_ - 1; i < n_; i += bs_) negate_pressure_row(i, ia_, ja_, va_);
    if (same) {  // the values changed under the matrix: a new object state, so the PC is set up again
      PetscScalar* a;
      check(MatSeqAIJGetArray(M_, &a), "MatSeqAIJGetArray");
      check(MatSeqAIJRestoreArray(M_, &a), "MatSeqAIJRestoreArray");
      return;
    }
    check(MatCreateSeqAIJWithArrays(PETSC_COMM_WORLD, n_, n_, ia_.data(), ja_.data(), va_.data(), &M_),
          "MatCreateSeqAIJWithArrays");
    check(MatSetBlockSize(M_, bs_), "MatSetBlockSize");
  }
  // This rank's rows (PETSc numbering) as sorted CSR, preallocated exactly: its own entries of them
  // and, when `partial`, the entries the other ranks assembled for them (rows of nodes on the part
  // boundary), summed; without `partial` A is the whole matrix and the other rows are skipped.
  void set_rows(const SparseMatrix& A, bool partial, SparseMatrix* release) {
    const int size = mpi_size();
    Eigen::SparseMatrix<double, Eigen::RowMajor, int> R = A;
    if (release) SparseMatrix().swap(*release);  // A is gone: the row-major copy is the only one
    using RowIt = Eigen::SparseMatrix<double, Eigen::RowMajor, int>::InnerIterator;
    auto owner = [&](PetscInt g) {
      return int(std::upper_bound(first_.begin(), first_.end(), g / bs_) - first_.begin()) - 1;
    };
    std::vector<long long> ridx;  // received (row, col) pairs
    std::vector<double> rval;
    if (partial && size > 1) {
      std::vector<std::vector<long long>> sidx(static_cast<std::size_t>(size));
      std::vector<std::vector<double>> sval(static_cast<std::size_t>(size));
      for (int i = 0; i < R.outerSize(); ++i) {
        const PetscInt g = new_of_old(i);
        if (g >= rstart_ && g < rstart_ + nloc_) continue;
        const std::size_t r = std::size_t(owner(g));
        for (RowIt it(R, i); it; ++it)
          sidx[r].push_back(g), sidx[r].push_back(new_of_old(it.col())), sval[r].push_back(it.value());
      }
      ridx = mpi_alltoall(sidx);
      rval = mpi_alltoall(sval);
    }
    // received entries bucketed by local row
    std::vector<std::size_t> rstart(std::size_t(nloc_) + 1, 0), rorder(rval.size());
    for (std::size_t k = 0; k < rval.size(); ++k) ++rstart[std::size_t(ridx[2 * k] - rstart_) + 1];
    for (PetscInt i = 0; i < nloc_; ++i) rstart[std::size_t(i) + 1] += rstart[std::size_t(i)];
    {
      std::vector<std::size_t> fill(rstart.begin(), rstart.end() - 1);
      for (std::size_t k = 0; k < rval.size(); ++k) rorder[fill[std::size_t(ridx[2 * k] - rstart_)]++] = k;
    }
    std::vector<PetscInt> ia(std::size_t(nloc_) + 1, 0), ja;
    if (fieldsplit_) flip_.assign(std::size_t(nloc_), 1), pinned_.assign(std::size_t(nloc_ / bs_), 0);
    std::vector<PetscScalar> va;
    ja.reserve(std::size_t(double(R.nonZeros()) / std::max(1, size) * 1.1));
    va.reserve(ja.capacity());
    std::vector<std::pair<PetscInt, double>> row;
    for (PetscInt i = 0; i < nloc_; ++i) {
      row.clear();
      for (RowIt it(R, int(old_of_local(i))); it; ++it) row.emplace_back(new_of_old(it.col()), it.value());
      for (std::size_t k = rstart[std::size_t(i)]; k < rstart[std::size_t(i) + 1]; ++k)
        row.emplace_back(PetscInt(ridx[2 * rorder[k] + 1]), rval[rorder[k]]);
      std::sort(row.begin(), row.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      for (std::size_t k = 0; k < row.size(); ++k) {
        if (k > 0 && row[k].first == row[k - 1].first) va.back() += row[k].second;
        else ja.push_back(row[k].first), va.push_back(row[k].second);
      }
      ia[std::size_t(i) + 1] = PetscInt(ja.size());
      if (fieldsplit_ && (rstart_ + i) % bs_ == bs_ - 1) negate_pressure_row(i, ia, ja, va);
    }
    decltype(R)().swap(R);  // before PETSc's copy of the rows: one matrix fewer at the peak (R = {} keeps
                            // Eigen's allocation)
    if (M_) MatDestroy(&M_);  // the vectors and the gather keep the layout
    create_matrix();
    check(MatSeqAIJSetPreallocationCSR(M_, ia.data(), ja.data(), va.data()), "MatSeqAIJSetPreallocationCSR");
    check(MatMPIAIJSetPreallocationCSR(M_, ia.data(), ja.data(), va.data()), "MatMPIAIJSetPreallocationCSR");
  }
  // The matrix from A (set_rows), the vectors for its layout, the KSP (its type chosen by the
  // first matrix) and the preconditioner.
  // release: A itself, freed once the values are in PETSc's storage (factorize_partial_and_free).
  void setup(const SparseMatrix& A, bool partial, SparseMatrix* release = nullptr) {
    la_detail::Stopwatch sw;
    la_detail::check_matrix(A, fieldsplit_ ? "fieldsplit" : "petsc");
    if (fieldsplit_ && (opt_.block_size < 2 || A.rows() % opt_.block_size != 0))
      throw SolverError("fieldsplit: needs the velocity-pressure layout of block_size = d + 1 unknowns per node (" +
                        std::to_string(A.rows()) + " rows, block_size " + std::to_string(opt_.block_size) + ")");
    petsc_initialize();
    layout(A.rows());
    const bool spd = !fieldsplit_ && !ksp_ && (partial ? partial_looks_spd(A) : la_detail::looks_spd(A));
    if (fieldsplit_) {  // the old S_p and KSP (with the AMG hierarchies) go before the new matrix comes
      if (ksp_) KSPDestroy(&ksp_);
      if (Sp_) MatDestroy(&Sp_);
    }
    if (mpi_size() == 1) {
      if (fieldsplit_) flip_.assign(std::size_t(nloc_), 1), pinned_.assign(std::size_t(nloc_ / bs_), 0);
      if (nest_) set_blocks_serial(A);
      else set_rows_serial(A);
      if (release) SparseMatrix().swap(*release);  // before the preconditioner's set-up (the peak)
    } else {
      set_rows(A, partial, release);
    }
    if (!b_ && nest_) {  // plain vectors in the nest's numbering (MatMult_Nest takes their sub-vectors)
      check(VecCreate(PETSC_COMM_WORLD, &x_), "VecCreate");
      check(VecSetSizes(x_, nloc_, n_), "VecSetSizes");
      check(VecSetType(x_, VECSTANDARD), "VecSetType");
      check(VecDuplicate(x_, &b_), "VecDuplicate");
      check(VecDuplicate(b_, &r_), "VecDuplicate");
      check(VecScatterCreateToAll(x_, &gather_, &xall_), "VecScatterCreateToAll");
    }
    if (!b_) {
      check(MatCreateVecs(M_, &x_, &b_), "MatCreateVecs");
      check(VecDuplicate(b_, &r_), "VecDuplicate");
      check(VecScatterCreateToAll(x_, &gather_, &xall_), "VecScatterCreateToAll");
    }
    if (fieldsplit_) {  // a new KSP for the new operator and S_p (the AMG hierarchies are rebuilt anyway)
      build_schur_preconditioner();
      check(KSPCreate(PETSC_COMM_WORLD, &ksp_), "KSPCreate");
      check(KSPSetOperators(ksp_, M_, M_), "KSPSetOperators");
      const PetscInt maxit = opt_.max_iterations > 0 ? opt_.max_iterations : 10000;
      KSPSetTolerances(ksp_, opt_.tolerance, 1e-300, PETSC_DEFAULT, maxit);
      IS is[2] = {nullptr, nullptr};
      if (nest_) check(MatNestGetISs(M_, is, nullptr), "MatNestGetISs");
      check(la_detail::configure_fieldsplit(ksp_, bs_, Sp_, opt_.gmres_restart, is[0], is[1]), "configuring PCFIELDSPLIT");
    }
    if (!ksp_) create_ksp(spd);
    check(KSPSetOperators(ksp_, M_, M_), "KSPSetOperators");
    check(KSPSetUp(ksp_), "KSPSetUp (preconditioner)");
    no_absolute_pivot_test();
    KSPType kt;
    PCType pt;
    PC pc;
    KSPGetType(ksp_, &kt);
    KSPGetPC(ksp_, &pc);
    PCGetType(pc, &pt);
    const int size = mpi_size();
    info_ = SolveInfo{};
    info_.method = std::string(fieldsplit_ ? "fieldsplit(" : "petsc(") + kt + "+" + pt +
                   (fieldsplit_ ? " schur" : "") + (size > 1 ? ", " + std::to_string(size) + " ranks" : "") + ")";
    info_.setup_seconds = sw.seconds();
  }
  // fieldsplit: the pressure row (local row i, entries ia[i] .. ia[i+1]) negated where its diagonal
  // is negative (the continuity equation written as -div v - C p: the Schur complement is then
  // SPD); a row holding only its diagonal (a pinned or constrained pressure) is recorded in pinned_.
  void negate_pressure_row(PetscInt i, const std::vector<PetscInt>& ia, const std::vector<PetscInt>& ja,
                           std::vector<PetscScalar>& va) {
    const PetscInt g = rstart_ + i;
    bool coupled = false;
    double diag = 0;
    for (PetscInt k = ia[std::size_t(i)]; k < ia[std::size_t(i) + 1]; ++k) {
      if (ja[std::size_t(k)] == g) diag = va[std::size_t(k)];
      else coupled = coupled || va[std::size_t(k)] != 0.0;
    }
    if (!coupled) pinned_[std::size_t(i / bs_)] = 1;
    if (!(diag < 0)) return;
    flip_[std::size_t(i)] = -1;
    for (PetscInt k = ia[std::size_t(i)]; k < ia[std::size_t(i) + 1]; ++k) va[std::size_t(k)] = -va[std::size_t(k)];
  }
  // S_p = A_11 (the PSPG block C, made positive by negate_pressure_row) + the nodal schur_mass on the unpinned pressure nodes,
  // in the layout of the pressure rows (PETSc node numbering).
  void build_schur_preconditioner() {
    if (Sp_) MatDestroy(&Sp_);
    if (nest_) {  // a copy of the pressure block (the nest's own is the operator's)
      Mat A11;
      check(MatNestGetSubMat(M_, 1, 1, &A11), "MatNestGetSubMat");
      check(MatDuplicate(A11, MAT_COPY_VALUES, &Sp_), "MatDuplicate (A_11)");
    } else {
      IS isp;
      check(ISCreateStride(PETSC_COMM_WORLD, nloc_ / bs_, rstart_ + bs_ - 1, bs_, &isp), "ISCreateStride");
      check(MatCreateSubMatrix(M_, isp, isp, MAT_INITIAL_MATRIX, &Sp_), "MatCreateSubMatrix (A_11)");
      ISDestroy(&isp);
    }
    if (!opt_.schur_mass) return;
    const PetscInt nb = n_ / bs_, first = rstart_ / bs_;
    if (mass_.rows() == 0) {
      mass_ = opt_.schur_mass();
      if (mass_.rows() != nb || mass_.cols() != nb)
        throw SolverError("fieldsplit: the Schur mass matrix has " + std::to_string(mass_.rows()) + " rows for " +
                          std::to_string(nb) + " nodes");
    }
    std::vector<double> pinned(std::size_t(nb), 0.0);  // by PETSc node, every rank
    for (std::size_t k = 0; k < pinned_.size(); ++k) pinned[std::size_t(first) + k] = pinned_[k];
    if (mpi_size() > 1) mpi_sum(pinned.data(), pinned.size());
    std::vector<PetscInt> cols;
    std::vector<PetscScalar> vals;
    for (PetscInt r = 0; r < nloc_ / bs_; ++r) {
      const PetscInt g = first + r;
      if (pinned[std::size_t(g)] != 0) continue;
      const Eigen::Index k = permuted_ ? Eigen::Index(iperm_[std::size_t(g)]) : Eigen::Index(g);
      cols.clear(), vals.clear();
      for (SparseMatrix::InnerIterator it(mass_, k); it; ++it) {  // symmetric: column k = row k
        const PetscInt c = permuted_ ? perm_[std::size_t(it.row())] : PetscInt(it.row());
        if (pinned[std::size_t(c)] == 0) cols.push_back(c), vals.push_back(it.value());
      }
      check(MatSetValues(Sp_, 1, &g, PetscInt(cols.size()), cols.data(), vals.data(), ADD_VALUES), "MatSetValues (S_p)");
    }
    check(MatAssemblyBegin(Sp_, MAT_FINAL_ASSEMBLY), "MatAssemblyBegin (S_p)");
    check(MatAssemblyEnd(Sp_, MAT_FINAL_ASSEMBLY), "MatAssemblyEnd (S_p)");
  }
  // ILU(0) of the block-Jacobi blocks: PETSc's zero-pivot test is absolute (2.2e-14), and the PSPG
  // pressure rows of the fluid inside a solid are about 1e-14 in SI units (DIVERGED_PC_FAILED on the
  // 3D benchmark); no pivot test, a true zero pivot shows as a non-finite or unconverged solve.
  // -sub_pc_factor_zeropivot given: that value.
  void no_absolute_pivot_test() {
    PC pc;
    PetscBool is_bjacobi = PETSC_FALSE, given = PETSC_FALSE;
    KSPGetPC(ksp_, &pc);
    PetscObjectTypeCompare(reinterpret_cast<PetscObject>(pc), PCBJACOBI, &is_bjacobi);
    PetscOptionsHasName(nullptr, nullptr, "-sub_pc_factor_zeropivot", &given);
    if (!is_bjacobi || given) return;
    PetscInt nblocks = 0;
    KSP* sub = nullptr;
    check(PCBJacobiGetSubKSP(pc, &nblocks, nullptr, &sub), "PCBJacobiGetSubKSP");
    for (PetscInt k = 0; k < nblocks; ++k) {
      PC spc;
      KSPGetPC(sub[k], &spc);
      PCFactorSetZeroPivot(spc, 0.0);
    }
  }
  // Defaults first, the options database last (KSPSetFromOptions) so that -ksp_*/-pc_* override them.
  void create_ksp(bool spd) {
    check(KSPCreate(PETSC_COMM_WORLD, &ksp_), "KSPCreate");
    PC pc;
    KSPGetPC(ksp_, &pc);
    const PetscInt maxit = opt_.max_iterations > 0 ? opt_.max_iterations : 10000;
    KSPSetTolerances(ksp_, opt_.tolerance, 1e-300, PETSC_DEFAULT, maxit);
    if (spd) {
      KSPSetType(ksp_, KSPCG);
      KSPSetNormType(ksp_, KSP_NORM_UNPRECONDITIONED);
      PCSetType(pc, PCGAMG);  // hypre BoomerAMG: -pc_type hypre (15x slower on the contact steps, docs/scale.md)
    } else {  // BoomerAMG breaks down on the Q1-Q1 SUPG/PSPG Jacobian; fieldsplit/Schur converges but
              // costs 4x block Jacobi + ILU(0) (docs/scale.md)
      KSPSetType(ksp_, KSPGMRES);
      KSPGMRESSetRestart(ksp_, opt_.gmres_restart);
      KSPSetPCSide(ksp_, PC_RIGHT);
      PCSetType(pc, PCBJACOBI);  // ILU(0) per rank
    }
    check(KSPSetFromOptions(ksp_), "KSPSetFromOptions");
  }
  void destroy_matrix() {
    if (!petsc_initialized()) return;
    if (gather_) VecScatterDestroy(&gather_);
    if (xall_) VecDestroy(&xall_);
    if (x_) VecDestroy(&x_);
    if (b_) VecDestroy(&b_);
    if (r_) VecDestroy(&r_);
    if (M_) MatDestroy(&M_);
    if (Sp_) MatDestroy(&Sp_);
    ia_ = {}, ja_ = {}, va_ = {};
    for (int b = 0; b < 4; ++b) bia_[std::size_t(b)] = {}, bja_[std::size_t(b)] = {}, bva_[std::size_t(b)] = {};
  }
  void destroy() {
    if (ksp_ && petsc_initialized()) KSPDestroy(&ksp_);
    destroy_matrix();
  }

  SolverOptions opt_;
  bool fieldsplit_ = false;
  std::vector<PetscScalar> flip_;  // fieldsplit: the sign each local row was given (-1: a negated pressure row)
  std::vector<char> pinned_;       // fieldsplit: local nodes whose pressure row holds only its diagonal
  SparseMatrix mass_;              // fieldsplit: opt_.schur_mass(), nodal numbering
  Mat Sp_ = nullptr;               // fieldsplit: the Schur complement's preconditioning matrix
  std::vector<PetscInt> ia_, ja_;  // one rank: the CSR arrays M_ uses in place
  std::vector<PetscScalar> va_;
  bool nest_ = false;  // fieldsplit on one rank: M_ is a MATNEST of the CSR blocks below
  std::array<std::vector<PetscInt>, 4> bia_, bja_;  // blocks uu, up, pu, pp
  std::array<std::vector<PetscScalar>, 4> bva_;
  Mat M_ = nullptr;
  Vec x_ = nullptr, b_ = nullptr, r_ = nullptr, xall_ = nullptr;
  VecScatter gather_ = nullptr;
  KSP ksp_ = nullptr;
  PetscInt n_ = -1, bs_ = 0, rstart_ = 0, nloc_ = 0;
  bool permuted_ = false;
  std::vector<PetscInt> perm_, iperm_, first_;  // first_: first PETSc node of each rank, and the end
  SolveInfo info_;
};

}  // namespace

bool have_petsc_solver() { return true; }
std::unique_ptr<LinearSolver> make_petsc_solver(const SolverOptions& opt) {
  return std::make_unique<PetscSolver>(opt, false);
}
std::unique_ptr<LinearSolver> make_petsc_fieldsplit_solver(const SolverOptions& opt) {
  return std::make_unique<PetscSolver>(opt, true);
}
std::string fieldsplit_options() { return la_detail::fieldsplit_options_text(); }

#else

bool have_petsc_solver() { return false; }
std::unique_ptr<LinearSolver> make_petsc_solver(const SolverOptions&) {
  throw SolverError("solver kind 'petsc': this fracfsi was built without PETSc (cmake -DFRACFSI_WITH_PETSC=ON)");
}
std::string fieldsplit_options() { return ""; }
std::unique_ptr<LinearSolver> make_petsc_fieldsplit_solver(const SolverOptions&) {
  throw SolverError("solver kind 'fieldsplit': this fracfsi was built without PETSc (cmake -DFRACFSI_WITH_PETSC=ON)");
}

#endif

}  // namespace fracfsi
