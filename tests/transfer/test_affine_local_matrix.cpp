// affine_local_matrix (the affine fast path of the volume transfer's local B): against the
// pointwise path (physical quadrature points, CellEvaluator::values) on random simplices for every
// P1/Q1 cell-type pair, and against the closed-form mass matrices of a cell with itself
// (simplex: |T| (1 + delta_ij) / ((d+1)(d+2)); parallelogram/-piped: |det J| x tensor product of
// the 1D mass matrix [1/3 1/6; 1/6 1/3]).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <vector>

#include "fe/lagrange.hpp"
#include "transfer/affine_local_matrix.hpp"

using namespace fracfsi;

namespace {

// Nodes of `type` under the affine map x = x0 + M xi.
NodeCoords affine_cell(CellType type, const Eigen::Matrix3d& M, const Eigen::Vector3d& x0) {
  const int dim = cell_dim(type);
  const Points ref = reference_nodes(type);
  NodeCoords X(nodes_per_cell(type), dim);
  for (int a = 0; a < X.rows(); ++a) {
    const Eigen::Vector3d x = x0 + M * ref.row(a).transpose();
    for (int d = 0; d < dim; ++d) X(a, d) = x(d);
  }
  return X;
}

Eigen::Matrix3d random_map(std::mt19937& rng, int dim) {
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
  for (int i = 0; i < dim; ++i)
    for (int j = 0; j < dim; ++j) M(i, j) += u(rng);
  if (dim == 2) M(2, 2) = 1, M(0, 2) = M(1, 2) = M(2, 0) = M(2, 1) = 0;
  return M;
}

// acc by the pointwise path of volume_transfer.cpp (append_quadrature + CellEvaluator::values).
template <class S>
void pointwise(const CellEvaluator& w, const CellEvaluator& v, const std::vector<S>& s, int order,
               double acc[kMaxCellNodes][kMaxCellNodes]) {
  std::vector<geom::QuadPoint> qp;
  geom::append_quadrature(s.data(), s.size(), order, qp);
  ShapeVector Nw, Nv;
  for (const auto& p : qp) {
    const Eigen::Vector3d x(p.x.x, p.x.y, p.x.z);
    w.values(x, Nw);
    v.values(x, Nv);
    for (int k = 0; k < w.num_nodes(); ++k)
      for (int i = 0; i < v.num_nodes(); ++i) acc[k][i] += p.w * Nw[k] * Nv[i];
  }
}

int degree(CellType t) { return is_simplex(t) ? 1 : cell_dim(t); }

const geom::SimplexRule& simplex_rule(int dim, int order) {
  return dim == 3 ? geom::tet_rule(order) : geom::triangle_rule(order);
}

}  // namespace

TEST(AffineLocalMatrix, MatchesPointwiseEvaluationForEveryPairType) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.2, 1.2);
  for (int dim : {2, 3}) {
    const CellType types[2] = {dim == 2 ? CellType::Triangle : CellType::Tetrahedron,
                               dim == 2 ? CellType::Quadrilateral : CellType::Hexahedron};
    for (CellType wt : types)
      for (CellType vt : types) {
        CellEvaluator ew, ev;
        ew.reinit(wt, affine_cell(wt, random_map(rng, dim), Eigen::Vector3d(0.1, -0.05, 0.02)));
        ev.reinit(vt, affine_cell(vt, random_map(rng, dim), Eigen::Vector3d(-0.1, 0.07, 0.0)));
        ASSERT_TRUE(ew.affine() && ev.affine());
        const int order = degree(wt) + degree(vt);
        double fast[kMaxCellNodes][kMaxCellNodes] = {}, ref[kMaxCellNodes][kMaxCellNodes] = {};
        double scale = 0;
        if (dim == 3) {
          std::vector<geom::Tet> s(5);
          for (auto& t : s) {
            for (auto& p : t.v) p = {u(rng), u(rng), u(rng)};
            t.w = geom::det3(t.v[0], t.v[1], t.v[2], t.v[3]) / 6;  // either sign
            scale += std::abs(t.w);
          }
          affine_local_matrix(ew, ev, s.data(), s.size(), simplex_rule(3, order), fast);
          pointwise(ew, ev, s, order, ref);
        } else {
          std::vector<geom::Triangle2> s(5);
          for (auto& t : s) {
            for (auto& p : t.v) p = {u(rng), u(rng)};
            t.area = 0.5 * std::abs(geom::cross(t.v[1] - t.v[0], t.v[2] - t.v[0]));
            scale += t.area;
          }
          affine_local_matrix(ew, ev, s.data(), s.size(), simplex_rule(2, order), fast);
          pointwise(ew, ev, s, order, ref);
        }
        double err = 0;
        for (int k = 0; k < ew.num_nodes(); ++k)
          for (int i = 0; i < ev.num_nodes(); ++i) err = std::max(err, std::abs(fast[k][i] - ref[k][i]));
        EXPECT_LT(err, 1e-14 * scale) << cell_type_name(wt) << " x " << cell_type_name(vt);
      }
  }
}

TEST(AffineLocalMatrix, CellWithItselfGivesTheClosedFormMassMatrix) {
  std::mt19937 rng(11);
  const double m1[2][2] = {{1.0 / 3, 1.0 / 6}, {1.0 / 6, 1.0 / 3}};
  const int r[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  for (CellType t : {CellType::Triangle, CellType::Quadrilateral, CellType::Tetrahedron, CellType::Hexahedron}) {
    const int dim = cell_dim(t), nn = nodes_per_cell(t);
    const Eigen::Matrix3d M = random_map(rng, dim);
    const Eigen::Vector3d x0(0.3, -0.2, 0.1);
    const NodeCoords X = affine_cell(t, M, x0);
    CellEvaluator e;
    e.reinit(t, X);
    const double detJ = std::abs(dim == 3 ? M.determinant() : M.topLeftCorner<2, 2>().determinant());
    double acc[kMaxCellNodes][kMaxCellNodes] = {};
    const int order = 2 * degree(t);
    if (dim == 3) {
      // the cell as simplices: itself, or the 6 Kuhn tets of the parallelepiped
      std::vector<geom::Tet> s;
      auto node = [&](const Eigen::Vector3d& xi) {
        const Eigen::Vector3d x = x0 + M * xi;
        return geom::Vec3{x(0), x(1), x(2)};
      };
      if (t == CellType::Tetrahedron) {
        geom::Tet tt;
        for (int a = 0; a < 4; ++a) tt.v[a] = {X(a, 0), X(a, 1), X(a, 2)};
        tt.w = std::abs(geom::det3(tt.v[0], tt.v[1], tt.v[2], tt.v[3])) / 6;
        s.push_back(tt);
      } else {
        const int perm[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
        for (const auto& p : perm) {
          Eigen::Vector3d xi = Eigen::Vector3d::Zero();
          geom::Tet tt;
          tt.v[0] = node(xi);
          for (int a = 0; a < 3; ++a) xi(p[a]) = 1, tt.v[a + 1] = node(xi);
          tt.w = std::abs(geom::det3(tt.v[0], tt.v[1], tt.v[2], tt.v[3])) / 6;
          s.push_back(tt);
        }
      }
      affine_local_matrix(e, e, s.data(), s.size(), simplex_rule(3, order), acc);
    } else {
      std::vector<geom::Triangle2> s;
      const int tris[2][3] = {{0, 1, 2}, {0, 2, 3}};
      for (int k = 0; k < (t == CellType::Triangle ? 1 : 2); ++k) {
        geom::Triangle2 tr;
        for (int a = 0; a < 3; ++a) tr.v[a] = {X(tris[k][a], 0), X(tris[k][a], 1)};
        tr.area = 0.5 * std::abs(geom::cross(tr.v[1] - tr.v[0], tr.v[2] - tr.v[0]));
        s.push_back(tr);
      }
      affine_local_matrix(e, e, s.data(), s.size(), simplex_rule(2, order), acc);
    }
    for (int k = 0; k < nn; ++k)
      for (int i = 0; i < nn; ++i) {
        double exact;
        if (is_simplex(t)) {
          const double meas = detJ / (dim == 3 ? 6.0 : 2.0);
          exact = meas * (k == i ? 2.0 : 1.0) / ((dim + 1) * (dim + 2));
        } else {
          exact = detJ;
          for (int d = 0; d < dim; ++d) exact *= m1[r[k][d]][r[i][d]];
        }
        EXPECT_NEAR(acc[k][i], exact, 1e-15 * detJ) << cell_type_name(t) << " (" << k << ", " << i << ")";
      }
  }
}
