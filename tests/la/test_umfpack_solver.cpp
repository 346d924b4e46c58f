// la/umfpack_solver: the ordering, the kept symbolic analysis and the memory check before the
// factorization (issue 17, the direct path).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "base/error.hpp"
#include "base/memory_limit.hpp"
#include "la/linear_solver.hpp"

using namespace fracfsi;

namespace {

// A 3D 27-point stencil on an m^3 grid with `c` unknowns per node (interleaved, as the fluid's
// velocity-pressure blocks), nonsymmetric through a convection-like skew part, diagonally dominant.
SparseMatrix grid3d(int m, int c, double skew = 0.3) {
  std::vector<Eigen::Triplet<double>> t;
  auto id = [m](int i, int j, int k) { return i + m * (j + m * k); };
  for (int k = 0; k < m; ++k)
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i)
        for (int dk = -1; dk <= 1; ++dk)
          for (int dj = -1; dj <= 1; ++dj)
            for (int di = -1; di <= 1; ++di) {
              const int ii = i + di, jj = j + dj, kk = k + dk;
              if (ii < 0 || jj < 0 || kk < 0 || ii >= m || jj >= m || kk >= m) continue;
              const bool self = di == 0 && dj == 0 && dk == 0;
              for (int a = 0; a < c; ++a)
                for (int b = 0; b < c; ++b) {
                  double v = self ? (a == b ? 60.0 : 0.5) : (a == b ? -1.0 + skew * di : 0.1);
                  t.emplace_back(c * id(i, j, k) + a, c * id(ii, jj, kk) + b, v);
                }
            }
  const int n = c * m * m * m;
  SparseMatrix A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

SolverOptions with_ordering(const std::string& o) {
  SolverOptions so;
  so.ordering = o;
  return so;
}

TEST(UmfpackSolver, SolvesAndReportsTheFactors) {
  const SparseMatrix A = grid3d(6, 4);
  const Vector x_exact = Vector::LinSpaced(A.rows(), -1.0, 2.0).array().sin();
  auto s = make_solver("umfpack");
  s->factorize(A);
  const Vector x = s->solve(A * x_exact);
  EXPECT_LT((x - x_exact).norm() / x_exact.norm(), 1e-10);
  const SolveInfo i = s->info();
  EXPECT_EQ(i.method, "umfpack");
  EXPECT_GE(i.factor_nonzeros, A.nonZeros());  // L + U hold at least A's pattern
  EXPECT_GT(i.memory_estimate_bytes, 16 * i.factor_nonzeros / 2);
}

// The estimate covers the factors and is not the loose worst-case bound (which was 5x the factors
// of the 18^3 fluid box and refused the 36^3 box at 77.6 GiB): the symmetric strategy's count.
TEST(UmfpackSolver, MemoryEstimateCoversTheFactorsWithinAMargin) {
  const SparseMatrix A = grid3d(12, 4);
  auto s = make_solver("umfpack");
  s->factorize(A);
  const SolveInfo i = s->info();
  const double ratio = double(i.memory_estimate_bytes) / (16.0 * double(i.factor_nonzeros));
  std::printf("L+U %lld nonzeros, estimate %.2f x their 16 bytes each\n", static_cast<long long>(i.factor_nonzeros), ratio);
  EXPECT_GE(ratio, 1.0);
  EXPECT_LE(ratio, 2.0);
}

// Nested dissection (METIS) fills a 3D grid less than AMD; "auto" takes the better of the two.
TEST(UmfpackSolver, AutoOrderingFillsA3DGridNoWorseThanAmdAndMetisBeatsAmd) {
  const SparseMatrix A = grid3d(10, 4);
  auto fill = [&](const std::string& o) {
    auto s = make_solver("umfpack", with_ordering(o));
    s->factorize(A);
    return s->info().factor_nonzeros;
  };
  const auto amd = fill("amd"), metis = fill("metis"), automatic = fill("auto");
  RecordProperty("lu_nonzeros_amd", std::to_string(amd));
  RecordProperty("lu_nonzeros_metis", std::to_string(metis));
  EXPECT_LT(metis, amd);
  EXPECT_LE(automatic, amd);
  EXPECT_THROW(make_solver("umfpack", with_ordering("colamd")), UsageError);
}

// Newton steps and coupling iterations: same pattern -> the symbolic analysis is kept.
TEST(UmfpackSolver, KeepsTheSymbolicAnalysisWhileThePatternIsTheSame) {
  SparseMatrix A = grid3d(5, 2);
  auto s = make_solver("umfpack");
  s->factorize(A);
  A.coeffs() *= 2.0;
  s->factorize(A);
  EXPECT_EQ(s->info().symbolic_analyses, 1);
  const Vector x_exact = Vector::Ones(A.rows());
  EXPECT_LT((s->solve(A * x_exact) - x_exact).norm(), 1e-9);  // the new values were factored
  s->factorize(grid3d(4, 2));
  EXPECT_EQ(s->info().symbolic_analyses, 2);
}

// A factorization that does not fit is refused before it starts, naming estimate and limit.
TEST(UmfpackSolver, RefusesFactorsThatDoNotFitTheMemoryLimit) {
  const SparseMatrix A = grid3d(8, 4);
  set_memory_limit(1 << 20, "--max-memory");
  auto s = make_solver("umfpack");
  try {
    s->factorize(A);
    set_memory_limit(0, "");
    FAIL() << "expected SolverError";
  } catch (const SolverError& e) {
    set_memory_limit(0, "");
    const std::string m = e.what();
    EXPECT_NE(m.find("LU factors need about"), std::string::npos) << m;
    EXPECT_NE(m.find("--max-memory"), std::string::npos) << m;
  }
  s->factorize(A);  // the limit lifted: the same solver factors
  EXPECT_GT(s->info().factor_nonzeros, 0);
}

TEST(MemoryLimit, ReadsTheMachineAndTakesTheSmallestLimit) {
  const MemoryLimit m = memory_limit();
  EXPECT_GT(m.bytes, 0);
  EXPECT_FALSE(m.source.empty());
  set_memory_limit(12345, "--max-memory");
  EXPECT_EQ(memory_limit().bytes, 12345);
  EXPECT_EQ(memory_limit().source, "--max-memory");
  set_memory_limit(0, "");
  EXPECT_NE(memory_limit().source, "--max-memory");  // cleared
}

}  // namespace
