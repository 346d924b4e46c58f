// Acceptance of the volume transfer operators (assemble_volume_transfer): identity on identical
// meshes, sum(B) = overlap measure for every element pair type on rotated/perturbed meshes,
// reproduction of constants (dual) and linears (l2), L2 convergence rate 2, degenerate cases.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <iostream>
#include <random>

#include "fe/error_norms.hpp"
#include "mesh/box.hpp"
#include "mesh/quality.hpp"
#include "transfer/transfer.hpp"

using namespace fracfsi;

namespace {

Mesh box(int dim, bool simplex, int n, std::array<double, 3> lo = {0, 0, 0}, std::array<double, 3> hi = {1, 1, 1}) {
  BoxSpec s;
  s.dim = dim, s.simplex = simplex, s.lo = lo, s.hi = hi, s.n = {n, n, n};
  return make_box(s);
}

// Moves interior nodes randomly by up to `frac` of the cell width: the mesh still tiles the box.
void perturb_interior(Mesh& m, double h, double frac, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-frac * h, frac * h);
  Eigen::Vector3d lo = m.points.colwise().minCoeff(), hi = m.points.colwise().maxCoeff();
  for (Index i = 0; i < m.num_points(); ++i) {
    bool interior = true;
    for (int d = 0; d < m.dim; ++d)
      interior = interior && m.points(i, d) > lo(d) + 1e-12 && m.points(i, d) < hi(d) - 1e-12;
    if (!interior) continue;
    for (int d = 0; d < m.dim; ++d) m.points(i, d) += u(rng);
  }
}

void rotate(Mesh& m, double angle, const Eigen::Vector3d& centre) {
  Eigen::Matrix3d R = Eigen::AngleAxisd(angle, m.dim == 2 ? Eigen::Vector3d::UnitZ()
                                                           : Eigen::Vector3d(1, 2, 3).normalized())
                          .toRotationMatrix();
  for (Index i = 0; i < m.num_points(); ++i) {
    Eigen::Vector3d p = m.points.row(i).transpose();
    m.points.row(i) = (R * (p - centre) + centre).transpose();
  }
}

double mesh_measure(const Mesh& m) {
  double s = 0;
  for (const auto& b : m.cells)
    for (Index r = 0; r < b.size(); ++r) s += cell_measure(m, b, r);
  return s;
}

double sum(const CsrMatrix& A) {
  double s = 0;
  for (Index k = 0; k < A.nonZeros(); ++k) s += A.valuePtr()[k];
  return s;
}

struct PairType {
  int dim;
  bool src_simplex, dst_simplex;
  const char* name;
};
const PairType kPairs[] = {{2, true, true, "tri-tri"},   {2, true, false, "tri-quad"}, {2, false, true, "quad-tri"},
                           {2, false, false, "quad-quad"}, {3, true, true, "tet-tet"},  {3, true, false, "tet-hex"},
                           {3, false, true, "hex-tet"},   {3, false, false, "hex-hex"}};

}  // namespace

TEST(VolumeTransfer, IdenticalMeshesGiveIdentity) {
  for (const auto& p : {kPairs[0], kPairs[3], kPairs[4], kPairs[7]}) {
    // perturbed, so the quadrilaterals and hexahedra are not affine (and hexahedra warped)
    Mesh a = box(p.dim, p.src_simplex, p.dim == 2 ? 6 : 3);
    perturb_interior(a, 1.0 / (p.dim == 2 ? 6 : 3), 0.2, 7);
    const TransferOperator op = assemble_volume_transfer(a, a, {});
    Eigen::MatrixXd T = Eigen::MatrixXd(op.T.cast<double>());
    const double err = (T - Eigen::MatrixXd::Identity(T.rows(), T.cols())).cwiseAbs().maxCoeff();
    std::cout << p.name << " identical meshes: max |T - I| = " << err << "\n";
    EXPECT_LT(err, 1e-12) << p.name;
  }
}

TEST(VolumeTransfer, SumOfBIsOverlapMeasureRotatedPerturbed) {
  for (const auto& p : kPairs) {
    const int n = p.dim == 2 ? 7 : 4;
    // Source: a rotated, perturbed unit box placed inside a larger destination box.
    Mesh src = box(p.dim, p.src_simplex, n);
    perturb_interior(src, 1.0 / n, 0.2, 11);
    rotate(src, 0.3, Eigen::Vector3d(0.5, 0.5, p.dim == 3 ? 0.5 : 0.0));
    Mesh dst = box(p.dim, p.dst_simplex, n + 1, {-0.5, -0.5, -0.5}, {1.5, 1.5, 1.5});
    perturb_interior(dst, 2.0 / (n + 1), 0.2, 13);
    const TransferOperator op = assemble_volume_transfer(src, dst, {});
    const double exact = mesh_measure(src);
    EXPECT_NEAR(sum(op.B), exact, 1e-12 * exact) << p.name;
    EXPECT_NEAR(op.stats.overlap_measure, exact, 1e-12 * exact) << p.name;
    // Partial overlap of two axis-aligned boxes (boundaries planar): analytic intersection.
    Mesh a = box(p.dim, p.src_simplex, n, {0.3, 0.2, 0.1}, {1.3, 1.2, 1.1});
    perturb_interior(a, 1.0 / n, 0.2, 17);
    Mesh b = box(p.dim, p.dst_simplex, n + 2);
    perturb_interior(b, 1.0 / (n + 2), 0.2, 19);
    const double ov = 0.7 * 0.8 * (p.dim == 3 ? 0.9 : 1.0);
    const TransferOperator op2 = assemble_volume_transfer(a, b, {});
    EXPECT_NEAR(sum(op2.B), ov, 1e-12 * ov) << p.name;
    std::cout << p.name << ": sum(B) rel. error " << std::abs(sum(op.B) - exact) / exact << " (inside), "
              << std::abs(sum(op2.B) - ov) / ov << " (partial)\n";
  }
}

TEST(VolumeTransfer, DualReproducesConstantsOnFullyCoveredNodes) {
  for (const auto& p : kPairs) {
    const int n = p.dim == 2 ? 8 : 4;
    Mesh src = box(p.dim, p.src_simplex, n + 1, {-0.2, -0.2, -0.2}, {1.2, 1.2, 1.2});
    perturb_interior(src, 1.4 / (n + 1), 0.2, 5);
    rotate(src, 0.1, Eigen::Vector3d(0.5, 0.5, 0.5 * (p.dim == 3)));
    Mesh dst = box(p.dim, p.dst_simplex, n);
    const TransferOperator op = assemble_volume_transfer(src, dst, {});
    const Eigen::MatrixXd one = op.apply(Eigen::MatrixXd::Ones(src.num_points(), 1));
    EXPECT_LT((one.array() - 1.0).abs().maxCoeff(), 1e-12) << p.name;
    EXPECT_LT((op.coverage.array() - 1.0).abs().maxCoeff(), 1e-12) << p.name;
  }
}

TEST(VolumeTransfer, L2ReproducesLinearFunctions) {
  for (const auto& p : kPairs) {
    const int n = p.dim == 2 ? 6 : 3;
    Mesh src = box(p.dim, p.src_simplex, n + 1, {-0.2, -0.2, -0.2}, {1.2, 1.2, 1.2});
    perturb_interior(src, 1.4 / (n + 1), 0.2, 5);
    Mesh dst = box(p.dim, p.dst_simplex, n);
    rotate(dst, 0.05, Eigen::Vector3d(0.5, 0.5, 0.5 * (p.dim == 3)));
    auto f = [](const Eigen::Vector3d& x) { return 1.0 + 2.0 * x.x() - 3.0 * x.y() + 0.5 * x.z(); };
    Eigen::MatrixXd v(src.num_points(), 1), w_exact(dst.num_points(), 1);
    for (Index i = 0; i < src.num_points(); ++i) v(i, 0) = f(src.points.row(i).transpose());
    for (Index i = 0; i < dst.num_points(); ++i) w_exact(i, 0) = f(dst.points.row(i).transpose());
    TransferOptions o;
    o.multiplier = Multiplier::L2;
    const Eigen::MatrixXd w = assemble_volume_transfer(src, dst, o).apply(v);
    EXPECT_LT((w - w_exact).cwiseAbs().maxCoeff(), 1e-11) << p.name;
    // the dual operator reproduces linears too, on fully covered nodes of affine cells
    const Eigen::MatrixXd wd = assemble_volume_transfer(src, dst, {}).apply(v);
    if (p.dim == 2 || p.dst_simplex) {
      EXPECT_LT((wd - w_exact).cwiseAbs().maxCoeff(), 1e-11) << p.name;
    }
  }
}

TEST(VolumeTransfer, ProjectionConvergesAtRateTwo) {
  auto f = [](const Eigen::Vector3d& x) { return std::sin(2 * x.x()) * std::cos(1.5 * x.y()) * std::exp(0.5 * x.z()); };
  for (const auto& p : {kPairs[1], kPairs[5], kPairs[2], kPairs[7]}) {
    std::vector<double> h, e;
    const std::vector<int> levels = p.dim == 2 ? std::vector<int>{8, 16, 32, 64} : std::vector<int>{4, 8, 16};
    for (int n : levels) {
      // finer source (h_src ~ 0.9 h), covering dst when rotated: the projection error dominates
      Mesh src = box(p.dim, p.src_simplex, 2 * n + 1, {-0.4, -0.4, -0.4}, {1.4, 1.4, 1.4});
      rotate(src, 0.2, Eigen::Vector3d(0.5, 0.5, 0.5 * (p.dim == 3)));
      Mesh dst = box(p.dim, p.dst_simplex, n);
      Eigen::MatrixXd v(src.num_points(), 1);
      for (Index i = 0; i < src.num_points(); ++i) v(i, 0) = f(src.points.row(i).transpose());
      const Eigen::MatrixXd w = assemble_volume_transfer(src, dst, {}).apply(v);
      h.push_back(1.0 / n);
      e.push_back(l2_error(dst, w.col(0), f, 6));
    }
    // least-squares slope of log e against log h
    const int k = int(h.size());
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int i = 0; i < k; ++i) {
      const double x = std::log(h[i]), y = std::log(e[i]);
      sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
    const double rate = (k * sxy - sx * sy) / (k * sxx - sx * sx);
    std::cout << p.name << " L2 projection errors:";
    for (double x : e) std::cout << " " << x;
    std::cout << "  fitted rate " << rate << "\n";
    EXPECT_NEAR(rate, 2.0, 0.15) << p.name;
  }
}

// Degenerate configurations of structured meshes: the totals stay right.
TEST(VolumeTransferDegenerate, CoincidentNodesAndSharedFaces) {
  for (const auto& p : kPairs) {
    const int n = p.dim == 2 ? 4 : 2;
    Mesh a = box(p.dim, p.src_simplex, n), b = box(p.dim, p.dst_simplex, 2 * n);  // all nodes of a are nodes of b
    EXPECT_NEAR(sum(assemble_volume_transfer(a, b, {}).B), 1.0, 1e-12) << p.name;
    // neighbours sharing only a face: nothing overlaps
    Mesh c = box(p.dim, p.dst_simplex, n, {1, 0, 0}, {2, 1, 1});
    const TransferOperator op = assemble_volume_transfer(a, c, {});
    EXPECT_NEAR(sum(op.B), 0.0, 1e-14) << p.name;
    EXPECT_EQ(op.stats.intersecting_pairs, 0) << p.name;
  }
}

TEST(VolumeTransferDegenerate, VerticesOnFacesAndTinyOffsets) {
  for (const auto& p : kPairs) {
    const int n = p.dim == 2 ? 4 : 2;
    const double hc = 0.5 / n;  // half a cell: vertices of one mesh on faces/edges of the other
    for (double off : {hc, 1e-14, -1e-14}) {
      Mesh a = box(p.dim, p.src_simplex, n, {off, off, p.dim == 3 ? off : 0.0}, {1 + off, 1 + off, 1 + off});
      Mesh b = box(p.dim, p.dst_simplex, n);
      const double l = 1 - std::abs(off);
      const double exact = std::pow(l, p.dim);
      EXPECT_NEAR(sum(assemble_volume_transfer(a, b, {}).B), exact, 1e-12 * exact) << p.name << " offset " << off;
    }
  }
}

TEST(VolumeTransfer, UncoveredNodesHaveEmptyRows) {
  Mesh src = box(2, true, 4, {0, 0, 0}, {0.5, 1, 1});
  Mesh dst = box(2, false, 8);
  const TransferOperator op = assemble_volume_transfer(src, dst, {});
  for (Index r = 0; r < dst.num_points(); ++r) {
    const bool touched = dst.points(r, 0) <= 0.5 + 1e-12;  // the next column only shares a face
    EXPECT_EQ(bool(op.covered[size_t(r)]), touched) << r;
    if (!touched) {
      EXPECT_EQ(op.B.outerIndexPtr()[r + 1] - op.B.outerIndexPtr()[r], 0);
    }
  }
}
