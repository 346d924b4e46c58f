#include "mesh/quality.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

namespace fracfsi {

namespace {

// Corner neighbours ordered so that the corner frame is right-handed in a valid cell.
const int kTri[3][2] = {{1, 2}, {2, 0}, {0, 1}};
const int kQuad[4][2] = {{1, 3}, {2, 0}, {3, 1}, {0, 2}};
const int kTet[4][3] = {{1, 2, 3}, {2, 0, 3}, {0, 1, 3}, {0, 2, 1}};
const int kHex[8][3] = {{1, 3, 4}, {2, 0, 5}, {3, 1, 6}, {0, 2, 7},
                        {7, 5, 0}, {4, 6, 1}, {5, 7, 2}, {6, 4, 3}};

Eigen::Vector3d pt(const Mesh& m, const CellBlock& b, Index row, int a) {
  return m.points.row(b.conn(row, a)).transpose();
}

double scaled2(const Eigen::Vector3d& e1, const Eigen::Vector3d& e2) {
  const double n = e1.head<2>().norm() * e2.head<2>().norm();
  return n > 0 ? (e1.x() * e2.y() - e1.y() * e2.x()) / n : 0.0;
}
double scaled3(const Eigen::Vector3d& e1, const Eigen::Vector3d& e2, const Eigen::Vector3d& e3) {
  const double n = e1.norm() * e2.norm() * e3.norm();
  return n > 0 ? e1.dot(e2.cross(e3)) / n : 0.0;
}

}  // namespace

double cell_quality(const Mesh& m, const CellBlock& b, Index r) {
  double q = std::numeric_limits<double>::infinity();
  auto P = [&](int a) { return pt(m, b, r, a); };
  switch (b.type) {
    case CellType::Triangle:
      for (auto& c : kTri) q = std::min(q, scaled2(P(c[0]) - P(&c - kTri), P(c[1]) - P(&c - kTri)));
      return q * 2.0 / std::sqrt(3.0);
    case CellType::Quadrilateral:
      for (auto& c : kQuad) q = std::min(q, scaled2(P(c[0]) - P(&c - kQuad), P(c[1]) - P(&c - kQuad)));
      return q;
    case CellType::Tetrahedron:
      for (auto& c : kTet) {
        const int a = int(&c - kTet);
        q = std::min(q, scaled3(P(c[0]) - P(a), P(c[1]) - P(a), P(c[2]) - P(a)));
      }
      return q * std::sqrt(2.0);
    case CellType::Hexahedron:
      for (auto& c : kHex) {
        const int a = int(&c - kHex);
        q = std::min(q, scaled3(P(c[0]) - P(a), P(c[1]) - P(a), P(c[2]) - P(a)));
      }
      return q;
    case CellType::Line: return (P(1) - P(0)).norm() > 0 ? 1.0 : 0.0;
    case CellType::Vertex: return 1.0;
  }
  return 0.0;
}

double cell_measure(const Mesh& m, const CellBlock& b, Index r) {
  auto P = [&](int a) { return pt(m, b, r, a); };
  switch (b.type) {
    case CellType::Vertex: return 0.0;
    case CellType::Line: return (P(1) - P(0)).norm();
    case CellType::Triangle: {
      Eigen::Vector3d c = (P(1) - P(0)).cross(P(2) - P(0));
      return m.dim == 2 ? 0.5 * c.z() : 0.5 * c.norm();
    }
    case CellType::Quadrilateral: {
      if (m.dim == 2) {  // shoelace: exact for the bilinear map
        double s = 0;
        for (int a = 0; a < 4; ++a) {
          Eigen::Vector3d p = P(a), q = P((a + 1) % 4);
          s += p.x() * q.y() - q.x() * p.y();
        }
        return 0.5 * s;
      }
      // surface quad in 3D: 2x2 Gauss on |x_u x x_v|
      double s = 0, g = 0.5 / std::sqrt(3.0);
      for (double u : {0.5 - g, 0.5 + g})
        for (double v : {0.5 - g, 0.5 + g}) {
          Eigen::Vector3d xu = (1 - v) * (P(1) - P(0)) + v * (P(2) - P(3));
          Eigen::Vector3d xv = (1 - u) * (P(3) - P(0)) + u * (P(2) - P(1));
          s += 0.25 * xu.cross(xv).norm();
        }
      return s;
    }
    case CellType::Tetrahedron: return (P(1) - P(0)).dot((P(2) - P(0)).cross(P(3) - P(0))) / 6.0;
    case CellType::Hexahedron: {
      // 2x2x2 Gauss integrates det J of the trilinear map exactly
      const double g = 0.5 / std::sqrt(3.0);
      double s = 0;
      for (double u : {0.5 - g, 0.5 + g})
        for (double v : {0.5 - g, 0.5 + g})
          for (double w : {0.5 - g, 0.5 + g}) {
            const double N[8][3] = {{-(1 - v) * (1 - w), -(1 - u) * (1 - w), -(1 - u) * (1 - v)},
                                    {(1 - v) * (1 - w), -u * (1 - w), -u * (1 - v)},
                                    {v * (1 - w), u * (1 - w), -u * v},
                                    {-v * (1 - w), (1 - u) * (1 - w), -(1 - u) * v},
                                    {-(1 - v) * w, -(1 - u) * w, (1 - u) * (1 - v)},
                                    {(1 - v) * w, -u * w, u * (1 - v)},
                                    {v * w, u * w, u * v},
                                    {-v * w, (1 - u) * w, (1 - u) * v}};
            Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
            for (int a = 0; a < 8; ++a)
              for (int k = 0; k < 3; ++k) J.col(k) += N[a][k] * P(a);
            s += 0.125 * J.determinant();
          }
      return s;
    }
  }
  return 0.0;
}

double cell_diameter(const Mesh& m, const CellBlock& b, Index r) {
  double h = 0;
  const int k = nodes_per_cell(b.type);
  for (int a = 0; a < k; ++a)
    for (int c = a + 1; c < k; ++c) h = std::max(h, (pt(m, b, r, a) - pt(m, b, r, c)).norm());
  return h;
}

QualityStats quality_stats(const Mesh& m, const CellBlock& b) {
  QualityStats s;
  s.count = b.size();
  if (s.count == 0) return s;
  s.min_measure = s.min_quality = s.min_h = std::numeric_limits<double>::infinity();
  s.max_measure = s.max_quality = s.max_h = -std::numeric_limits<double>::infinity();
  for (Index r = 0; r < b.size(); ++r) {
    const double v = cell_measure(m, b, r), q = cell_quality(m, b, r), h = cell_diameter(m, b, r);
    s.total_measure += v;
    s.min_measure = std::min(s.min_measure, v), s.max_measure = std::max(s.max_measure, v);
    s.min_quality = std::min(s.min_quality, q), s.max_quality = std::max(s.max_quality, q);
    s.min_h = std::min(s.min_h, h), s.max_h = std::max(s.max_h, h);
  }
  return s;
}

}  // namespace fracfsi
