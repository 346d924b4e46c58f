// Helpers shared by the fluid tests: channel meshes, a one-level local refinement with hanging
// nodes (Mesh::constraints), merged solid meshes, least-squares rates, line sampling.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "fe/lagrange.hpp"
#include "fluid/fluid_solver.hpp"
#include "mesh/box.hpp"
#include "mesh/mesh.hpp"

namespace fracfsi::test {

inline Mesh box2(double lx, double ly, int nx, int ny, bool simplex = false, double x0 = 0, double y0 = 0) {
  BoxSpec s;
  s.dim = 2;
  s.lo = {x0, y0, 0};
  s.hi = {x0 + lx, y0 + ly, 1};
  s.n = {nx, ny, 1};
  s.simplex = simplex;
  return make_box(s);
}

inline Mesh box3(std::array<double, 3> lo, std::array<double, 3> hi, std::array<int, 3> n, bool simplex = false) {
  BoxSpec s;
  s.dim = 3;
  s.lo = lo;
  s.hi = hi;
  s.n = n;
  s.simplex = simplex;
  return make_box(s);
}

// Least-squares slope of log(e) against log(h).
inline double slope(const std::vector<double>& h, const std::vector<double>& e) {
  const int n = int(h.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int i = 0; i < n; ++i) {
    const double x = std::log(h[size_t(i)]), y = std::log(e[size_t(i)]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// Interleaved nodal vector (d components) of an n x d matrix.
inline Vector interleave(const Eigen::MatrixXd& v) {
  Vector x(v.size());
  for (Index k = 0; k < v.rows(); ++k)
    for (Index i = 0; i < v.cols(); ++i) x[k * v.cols() + i] = v(k, i);
  return x;
}

// Merges meshes (no node sharing); each input's cells become region names[i].
inline Mesh merge(const std::vector<Mesh>& parts, const std::vector<std::string>& names) {
  Mesh m;
  m.dim = parts[0].dim;
  Index np = 0;
  for (const Mesh& p : parts) np += p.num_points();
  m.points.resize(np, 3);
  CellBlock cb;
  cb.type = parts[0].cell_block().type;
  Index nc = 0;
  for (const Mesh& p : parts) nc += p.num_cells();
  cb.conn.resize(nc, nodes_per_cell(cb.type));
  Index po = 0, co = 0;
  for (size_t i = 0; i < parts.size(); ++i) {
    const Mesh& p = parts[i];
    m.points.middleRows(po, p.num_points()) = p.points;
    const Connectivity& c = p.cell_block().conn;
    std::vector<Index> ids;
    for (Index r = 0; r < c.rows(); ++r) {
      for (Index a = 0; a < c.cols(); ++a) cb.conn(co + r, a) = c(r, a) + po;
      ids.push_back(co + r);
    }
    m.regions[names[i]] = ids;
    po += p.num_points();
    co += c.rows();
  }
  m.cells.push_back(std::move(cb));
  return m;
}

// One level of local refinement of a structured Q1 box mesh (2D quads / 3D hexes): every cell
// whose centroid satisfies `refine` is split into 2^d children. Nodes created on the boundary of
// an unrefined neighbour are hanging: constrained to that neighbour's Q1 interpolation. Boundary
// facets are regenerated from the box sides (names left/right/bottom/top/front/back).
inline Mesh refine_box(const Mesh& coarse, const std::function<bool(const Eigen::Vector3d&)>& refine) {
  const int d = coarse.dim;
  const CellBlock& cb = coarse.cell_block();
  const int nn = nodes_per_cell(cb.type);
  // Integer keys on a grid 2x finer than the coarse one (coordinates are dyadic per direction).
  Eigen::Vector3d lo = coarse.points.colwise().minCoeff().transpose(), hi = coarse.points.colwise().maxCoeff().transpose();
  std::array<double, 3> h{1, 1, 1};
  for (int k = 0; k < d; ++k) {  // smallest spacing per direction
    std::vector<double> xs;
    for (Index p = 0; p < coarse.num_points(); ++p) xs.push_back(coarse.points(p, k));
    std::sort(xs.begin(), xs.end());
    xs.erase(std::unique(xs.begin(), xs.end(), [](double a, double b) { return std::abs(a - b) < 1e-12; }), xs.end());
    h[size_t(k)] = xs[1] - xs[0];
  }
  auto key = [&](const Eigen::Vector3d& x) {
    std::array<long, 3> k{0, 0, 0};
    for (int i = 0; i < d; ++i) k[size_t(i)] = std::lround((x[i] - lo[i]) / (0.5 * h[size_t(i)]));
    return k;
  };
  Mesh m;
  m.dim = d;
  std::map<std::array<long, 3>, Index> index;
  std::vector<Eigen::Vector3d> pts;
  auto node = [&](const Eigen::Vector3d& x) {
    const auto k = key(x);
    auto it = index.find(k);
    if (it != index.end()) return it->second;
    index[k] = Index(pts.size());
    pts.push_back(x);
    return Index(pts.size()) - 1;
  };
  for (Index p = 0; p < coarse.num_points(); ++p) node(coarse.points.row(p).transpose());
  const Points ref = reference_nodes(cb.type);
  std::vector<std::vector<Index>> cells;
  std::vector<Index> kept;  // unrefined coarse cells
  for (Index r = 0; r < cb.size(); ++r) {
    Eigen::MatrixXd X(nn, 3);
    for (int a = 0; a < nn; ++a) X.row(a) = coarse.points.row(cb.conn(r, a));
    const Eigen::Vector3d c = X.colwise().mean().transpose();
    if (!refine(c)) {
      cells.push_back(std::vector<Index>(cb.conn.row(r).data(), cb.conn.row(r).data() + nn));
      kept.push_back(r);
      continue;
    }
    const int nchild = d == 2 ? 4 : 8;
    for (int ch = 0; ch < nchild; ++ch) {
      const Eigen::Vector3d off(ch & 1 ? 0.5 : 0.0, ch & 2 ? 0.5 : 0.0, ch & 4 ? 0.5 : 0.0);
      std::vector<Index> conn;
      for (int a = 0; a < nn; ++a) {
        const Eigen::Vector3d xi = off + 0.5 * ref.row(a).transpose();
        const ShapeVector N = shape_values(cb.type, xi);
        Eigen::Vector3d x = Eigen::Vector3d::Zero();
        for (int b = 0; b < nn; ++b) x += N[b] * X.row(b).transpose();
        conn.push_back(node(x));
      }
      cells.push_back(conn);
    }
  }
  m.points.resize(Index(pts.size()), 3);
  for (size_t i = 0; i < pts.size(); ++i) m.points.row(Index(i)) = pts[i].transpose();
  CellBlock out;
  out.type = cb.type;
  out.conn.resize(Index(cells.size()), nn);
  for (size_t i = 0; i < cells.size(); ++i)
    for (int a = 0; a < nn; ++a) out.conn(Index(i), a) = cells[i][size_t(a)];
  // Hanging nodes: new nodes lying on the closure of a kept coarse cell.
  std::vector<char> is_new(pts.size(), 0);
  for (size_t i = size_t(coarse.num_points()); i < pts.size(); ++i) is_new[i] = 1;
  std::map<Index, NodeConstraint> cons;
  for (Index r : kept) {
    Eigen::Vector3d a = Eigen::Vector3d::Constant(1e300), b = Eigen::Vector3d::Constant(-1e300);
    for (int k = 0; k < nn; ++k) {
      a = a.cwiseMin(coarse.points.row(cb.conn(r, k)).transpose());
      b = b.cwiseMax(coarse.points.row(cb.conn(r, k)).transpose());
    }
    for (size_t p = 0; p < pts.size(); ++p) {
      if (!is_new[p] || cons.count(Index(p))) continue;
      bool inside = true;
      for (int i = 0; i < d; ++i) inside = inside && pts[p][i] >= a[i] - 1e-12 && pts[p][i] <= b[i] + 1e-12;
      if (!inside) continue;
      Eigen::Vector3d xi = Eigen::Vector3d::Zero();
      for (int i = 0; i < d; ++i) xi[i] = (pts[p][i] - a[i]) / (b[i] - a[i]);
      const ShapeVector N = shape_values(cb.type, xi);
      NodeConstraint nc;
      nc.node = Index(p);
      for (int k = 0; k < nn; ++k)
        if (std::abs(N[k]) > 1e-12) nc.masters.push_back(cb.conn(r, k)), nc.weights.push_back(N[k]);
      cons[Index(p)] = nc;
    }
  }
  for (auto& [p, nc] : cons) m.constraints.push_back(nc);
  m.cells.push_back(std::move(out));
  std::vector<Index> all(size_t(m.num_cells()));
  for (Index c = 0; c < m.num_cells(); ++c) all[size_t(c)] = c;
  m.regions["domain"] = all;
  // Boundary facets from the cell faces on the box sides.
  CellBlock fb;
  fb.type = d == 2 ? CellType::Line : CellType::Quadrilateral;
  const int faces2[4][2] = {{0, 3}, {1, 2}, {0, 1}, {2, 3}};  // left right bottom top (x=0,x=1,y=0,y=1), outward
  const int faces3[6][4] = {{0, 4, 7, 3}, {1, 2, 6, 5}, {0, 1, 5, 4}, {3, 7, 6, 2}, {0, 3, 2, 1}, {4, 5, 6, 7}};
  const char* side_names[6] = {"left", "right", "bottom", "top", "front", "back"};
  std::vector<std::vector<Index>> rows;
  const Connectivity& cc = m.cells[0].conn;
  for (int s = 0; s < 2 * d; ++s) {
    const int axis = s / 2;
    const double val = s % 2 ? hi[axis] : lo[axis];
    std::vector<Index> ids;
    for (Index r = 0; r < cc.rows(); ++r) {
      const int fn = d == 2 ? 2 : 4;
      std::vector<Index> f;
      bool on = true;
      for (int k = 0; k < fn; ++k) {
        const Index p = cc(r, d == 2 ? faces2[s][k] : faces3[s][k]);
        f.push_back(p);
        on = on && std::abs(m.points(p, axis) - val) < 1e-12;
      }
      if (!on) continue;
      if (d == 2 && s == 0) std::swap(f[0], f[1]);  // keep outward orientation
      ids.push_back(Index(rows.size()));
      rows.push_back(f);
    }
    m.boundaries[side_names[s]] = ids;
  }
  fb.conn.resize(Index(rows.size()), d == 2 ? 2 : 4);
  for (size_t i = 0; i < rows.size(); ++i)
    for (size_t k = 0; k < rows[i].size(); ++k) fb.conn(Index(i), Index(k)) = rows[i][k];
  m.facets.push_back(std::move(fb));
  return m;
}

// Linear interpolation of nodal values along the nodes lying on the line x[axis] = c (2D).
inline double sample_line(const Mesh& m, const Eigen::VectorXd& values, int axis, double c, double s) {
  const int other = 1 - axis;
  std::vector<std::pair<double, double>> pts;
  for (Index p = 0; p < m.num_points(); ++p)
    if (std::abs(m.points(p, axis) - c) < 1e-10) pts.push_back({m.points(p, other), values[p]});
  std::sort(pts.begin(), pts.end());
  for (size_t i = 0; i + 1 < pts.size(); ++i)
    if (s >= pts[i].first - 1e-12 && s <= pts[i + 1].first + 1e-12) {
      const double t = (s - pts[i].first) / (pts[i + 1].first - pts[i].first);
      return (1 - t) * pts[i].second + t * pts[i + 1].second;
    }
  return NAN;
}

}  // namespace fracfsi::test
