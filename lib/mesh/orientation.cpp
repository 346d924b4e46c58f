#include "mesh/orientation.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <map>
#include <utility>

#include "base/error.hpp"

namespace fracfsi {

namespace {

Eigen::Vector3d point(const Mesh& m, Index n) { return m.points.row(n).transpose(); }

// Right-hand-rule normal of a facet's node order (not normalised): 2D (t_y, -t_x); a triangle
// (p1 - p0) x (p2 - p0); a bilinear quadrilateral at its centre, parallel to (p2 - p0) x (p3 - p1).
Eigen::Vector3d node_order_normal(const Mesh& m, CellType t, const Index* f) {
  if (t == CellType::Line) {
    const Eigen::Vector3d d = point(m, f[1]) - point(m, f[0]);
    return {d.y(), -d.x(), 0};
  }
  if (t == CellType::Triangle) return (point(m, f[1]) - point(m, f[0])).cross(point(m, f[2]) - point(m, f[0]));
  if (t == CellType::Quadrilateral) return (point(m, f[2]) - point(m, f[0])).cross(point(m, f[3]) - point(m, f[1]));
  return Eigen::Vector3d::Zero();  // not a facet type: no orientation
}

void flip_facet(CellType t, Index* f) {
  if (t == CellType::Line)
    std::swap(f[0], f[1]);
  else if (t == CellType::Triangle)
    std::swap(f[1], f[2]);
  else if (t == CellType::Quadrilateral)
    std::swap(f[1], f[3]);
}

}  // namespace

double signed_measure(const Points& p, CellType t, const Index* c) {
  auto P = [&](int a) { return Eigen::Vector3d(p.row(c[a]).transpose()); };
  switch (t) {
    case CellType::Triangle: {
      const Eigen::Vector3d a = P(1) - P(0), b = P(2) - P(0);
      return 0.5 * (a.x() * b.y() - a.y() * b.x());
    }
    case CellType::Quadrilateral: {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += p(c[k], 0) * p(c[(k + 1) % 4], 1) - p(c[(k + 1) % 4], 0) * p(c[k], 1);
      return 0.5 * s;
    }
    case CellType::Tetrahedron: return (P(1) - P(0)).dot((P(2) - P(0)).cross(P(3) - P(0))) / 6.0;
    case CellType::Hexahedron: {
      const Eigen::Vector3d dx = P(1) - P(0) + P(2) - P(3) + P(5) - P(4) + P(6) - P(7);
      const Eigen::Vector3d dy = P(3) - P(0) + P(2) - P(1) + P(7) - P(4) + P(6) - P(5);
      const Eigen::Vector3d dz = P(4) - P(0) + P(5) - P(1) + P(6) - P(2) + P(7) - P(3);
      return dx.dot(dy.cross(dz));
    }
    default: return 1.0;
  }
}

void orient_cells_positive(const Points& p, CellBlock& b) {
  for (Index r = 0; r < b.size(); ++r) {
    Index* c = b.conn.row(r).data();
    if (!(signed_measure(p, b.type, c) < 0)) continue;
    switch (b.type) {
      case CellType::Triangle:
      case CellType::Tetrahedron: std::swap(c[1], c[2]); break;
      case CellType::Quadrilateral: std::swap(c[1], c[3]); break;
      case CellType::Hexahedron:
        for (int k = 0; k < 4; ++k) std::swap(c[k], c[k + 4]);
        break;
      default: break;
    }
  }
}

Index first_overlapping_cell(const Points& p, const CellBlock& b) {
  static const std::vector<std::vector<int>> tri = {{0, 1}, {1, 2}, {2, 0}}, quad = {{0, 1}, {1, 2}, {2, 3}, {3, 0}},
                                             tet = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}},
                                             hex = {{0, 1, 2, 3}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                                    {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  const std::vector<std::vector<int>>* faces = nullptr;
  switch (b.type) {
    case CellType::Triangle: faces = &tri; break;
    case CellType::Quadrilateral: faces = &quad; break;
    case CellType::Tetrahedron: faces = &tet; break;
    case CellType::Hexahedron: faces = &hex; break;
    default: return -1;
  }
  auto P = [&](Index n) { return Eigen::Vector3d(p.row(n).transpose()); };
  struct Seen {
    Eigen::Vector3d point, normal;
    double side;
    Index row;
    int count;
  };
  std::map<std::array<Index, 4>, Seen> seen;
  const Index nn = b.conn.cols();
  for (Index r = 0; r < b.size(); ++r) {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (Index a = 0; a < nn; ++a) centre += P(b.conn(r, a));
    centre /= double(nn);
    for (const auto& f : *faces) {
      std::array<Index, 4> key{-1, -1, -1, -1};
      for (std::size_t k = 0; k < f.size(); ++k) key[k] = b.conn(r, f[k]);
      std::sort(key.begin(), key.begin() + long(f.size()));
      auto it = seen.find(key);
      if (it == seen.end()) {
        Eigen::Vector3d q = P(b.conn(r, f[0])), n;
        if (f.size() == 2) {
          const Eigen::Vector3d d = P(b.conn(r, f[1])) - q;
          n = {d.y(), -d.x(), 0};
        } else if (f.size() == 3) {
          n = (P(b.conn(r, f[1])) - q).cross(P(b.conn(r, f[2])) - q);
        } else {
          n = (P(b.conn(r, f[2])) - q).cross(P(b.conn(r, f[3])) - P(b.conn(r, f[1])));
        }
        seen.emplace(key, Seen{q, n, n.dot(centre - q), r, 1});
        continue;
      }
      Seen& s = it->second;
      if (++s.count > 2) continue;
      const double side = s.normal.dot(centre - s.point);
      if ((side > 0 && s.side > 0) || (side < 0 && s.side < 0)) return std::max(r, s.row);
    }
  }
  return -1;
}

double outward_sign(const Mesh& m, const CellBlock& fb, Index row, Index cell) {
  const auto [cb, cr] = m.locate_cell(cell);
  const Connectivity& c = m.cells[std::size_t(cb)].conn;
  const Index* f = fb.conn.row(row).data();
  Eigen::Vector3d cc = Eigen::Vector3d::Zero(), fc = Eigen::Vector3d::Zero();
  for (Index a = 0; a < c.cols(); ++a) cc += point(m, c(cr, a));
  for (Index a = 0; a < fb.conn.cols(); ++a) fc += point(m, f[a]);
  cc /= double(c.cols());
  fc /= double(fb.conn.cols());
  return node_order_normal(m, fb.type, f).dot(fc - cc) >= 0 ? 1.0 : -1.0;
}

std::vector<double> outward_signs(const Mesh& m, const std::vector<Index>& facets) {
  const std::vector<FacetCells> adj = facet_cells(m, facets);
  std::vector<double> sign(facets.size(), 1.0);
  for (std::size_t i = 0; i < facets.size(); ++i) {
    if (adj[i].count == 0) continue;
    const auto [b, r] = m.locate_facet(facets[i]);
    sign[i] = outward_sign(m, m.facets[std::size_t(b)], r, adj[i].first());
  }
  return sign;
}

std::vector<double> facet_orientation(const Mesh& m) {
  const std::vector<FacetCells> adj = facet_cells(m);
  std::vector<double> sign(adj.size(), 1.0);
  for (Index id = 0; id < Index(adj.size()); ++id) {
    if (adj[std::size_t(id)].count == 0)
      throw InputError("boundary facet " + std::to_string(id) + " bounds no cell of the mesh");
    const auto [b, r] = m.locate_facet(id);
    sign[std::size_t(id)] = outward_sign(m, m.facets[std::size_t(b)], r, adj[std::size_t(id)].first());
  }
  return sign;
}

std::vector<FacetCells> orient_facets_outward(Mesh& m) {
  const std::vector<FacetCells> adj = facet_cells(m);
  Index id = 0;
  for (CellBlock& fb : m.facets)
    for (Index r = 0; r < fb.size(); ++r, ++id) {
      const FacetCells& fc = adj[std::size_t(id)];
      if (fc.count == 1 && outward_sign(m, fb, r, fc.first()) < 0) flip_facet(fb.type, fb.conn.row(r).data());
    }
  return adj;
}

}  // namespace fracfsi
