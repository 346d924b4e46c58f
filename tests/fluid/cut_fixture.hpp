// Test fixture of the cut-cell fluid formulation (issue 18): exact CutCells (transfer/cut_cells.hpp)
// of a Q1 box mesh against solids that are half-spaces {x : n . x < c} (the rock slabs of a slot:
// solid where y < a or y > b, also tilted), built directly so the fluid side is verified without the
// geometry kernel. 2D: each cell is clipped by the half-planes (Sutherland-Hodgman; the fluid part
// of a convex cell is a convex polygon), its fluid part fan-triangulated with a triangle Gauss rule,
// the wall = the clipped polygon's edges on a plane, with a line Gauss rule. 3D: half-spaces with
// normals +-e_y only (the fluid part of a box cell is a box, tensor Gauss). Ghost faces: the faces
// shared by two active cells of which one is cut (a full cell with the wall on a face is cut). The half-spaces must not overlap inside the mesh.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "fe/geometry.hpp"
#include "fe/quadrature.hpp"
#include "mesh/mesh.hpp"
#include "transfer/cut_cells.hpp"

namespace fracfsi::test {

struct HalfSpace {
  Eigen::Vector3d n;  // unit: out of the solid into the fluid
  double c = 0;       // solid: n . x < c
  std::string region;
};

// The lower and upper walls of a slot a < y < b (normals +e_y, -e_y), optionally tilted by `angle`
// (radians) about the point (x0, a) / (x0, b) (both walls parallel: the gap across them stays b - a).
inline std::vector<HalfSpace> slot_walls(double a, double b, double angle = 0, double x0 = 0) {
  const Eigen::Vector3d n(-std::sin(angle), std::cos(angle), 0);
  const Eigen::Vector3d pa(x0, a, 0), pb(x0, b, 0);
  return {{n, n.dot(pa), "lower"}, {-n, -n.dot(pb), "upper"}};
}

namespace cut_detail {

using Poly = std::vector<Eigen::Vector3d>;

inline Poly clip(const Poly& P, const HalfSpace& s) {
  Poly out;
  const size_t m = P.size();
  for (size_t i = 0; i < m; ++i) {
    const Eigen::Vector3d &A = P[i], &B = P[(i + 1) % m];
    const double da = s.n.dot(A) - s.c, db = s.n.dot(B) - s.c;
    if (da >= 0) out.push_back(A);
    if ((da >= 0) != (db >= 0)) out.push_back(A + da / (da - db) * (B - A));
  }
  return out;
}

inline double area(const Poly& P) {
  double a = 0;
  for (size_t i = 0; i < P.size(); ++i) {
    const Eigen::Vector3d &A = P[i], &B = P[(i + 1) % P.size()];
    a += A.x() * B.y() - B.x() * A.y();
  }
  return 0.5 * a;
}

}  // namespace cut_detail

inline CutCells half_space_cut_cells(const Mesh& m, const std::vector<HalfSpace>& solids, int order = 4) {
  using namespace cut_detail;
  const CellBlock& cb = m.cell_block();
  const int d = m.dim, nn = int(cb.conn.cols());
  const Index nc = cb.size();
  CutCells cc;
  cc.dim = d;
  cc.state.assign(size_t(nc), CutState::Fluid);
  cc.fluid_fraction.assign(size_t(nc), 1.0);
  for (const HalfSpace& s : solids) cc.region_names.push_back(s.region);
  cc.volume_offset.assign(size_t(nc) + 1, 0);
  cc.wall_offset.assign(size_t(nc) + 1, 0);
  const QuadratureRule tri = rule(CellType::Triangle, order), line = rule(CellType::Line, order);
  const QuadratureRule hexr = rule(CellType::Hexahedron, order), quadr = rule(CellType::Quadrilateral, order);
  for (Index r = 0; r < nc; ++r) {
    const NodeCoords X = cell_coordinates(m, cb, r);
    auto ref_of = [&](const Eigen::Vector3d& x) { return map_to_reference(cb.type, X, x).xi; };
    const double vol = element_measure(cb.type, X);
    auto add_wall = [&](const Eigen::Vector3d& x, double w, size_t k) {
      WallPoint p;
      p.x = x;
      p.ref = ref_of(x);
      p.w = w;
      p.normal = solids[k].n;
      p.bary.setZero();
      p.region = int(k);
      cc.wall.push_back(p);
    };
    double hcell = std::pow(vol, 1.0 / d);
    double fluid = 0;
    if (d == 2) {
      Poly P;
      for (int a = 0; a < nn; ++a) P.push_back(Eigen::Vector3d(X(a, 0), X(a, 1), 0));
      for (const HalfSpace& s : solids) P = clip(P, s);
      fluid = P.size() >= 3 ? area(P) : 0.0;
      if (fluid > 1e-14 * vol)
        for (size_t t = 1; t + 1 < P.size(); ++t) {  // fan triangles
          const Eigen::Vector3d e1 = P[t] - P[0], e2 = P[t + 1] - P[0];
          const double det = std::abs(e1.x() * e2.y() - e1.y() * e2.x());
          if (det <= 0) continue;
          for (Index q = 0; q < tri.size(); ++q) {
            CutPoint p;
            p.x = P[0] + tri.points(q, 0) * e1 + tri.points(q, 1) * e2;
            p.ref = ref_of(p.x);
            p.w = tri.weights[q] * det;
            cc.volume.push_back(p);
          }
        }
      if (fluid > 1e-14 * vol)
        for (size_t k = 0; k < solids.size(); ++k)
          for (size_t i = 0; i < P.size(); ++i) {
            const Eigen::Vector3d &A = P[i], &B = P[(i + 1) % P.size()];
            const double tol = 1e-12 * hcell;
            if (std::abs(solids[k].n.dot(A) - solids[k].c) > tol || std::abs(solids[k].n.dot(B) - solids[k].c) > tol)
              continue;
            const double len = (B - A).norm();
            if (len <= tol) continue;
            for (Index q = 0; q < line.size(); ++q) add_wall(A + line.points(q, 0) * (B - A), line.weights[q] * len, k);
          }
    } else {
      // 3D: walls y = const only; the fluid part of the box cell is the box [y_lo, y_hi].
      const Eigen::Vector3d lo = X.colwise().minCoeff().transpose(), hi = X.colwise().maxCoeff().transpose();
      double ylo = lo.y(), yhi = hi.y();
      for (const HalfSpace& s : solids) {
        if (std::abs(std::abs(s.n.y()) - 1) > 1e-14) throw std::invalid_argument("3D fixture: normals +-e_y only");
        const double yw = s.c / s.n.y();
        if (s.n.y() > 0) ylo = std::max(ylo, yw);
        else yhi = std::min(yhi, yw);
      }
      fluid = yhi > ylo ? vol * (yhi - ylo) / (hi.y() - lo.y()) : 0.0;
      const Eigen::Vector3d blo(lo.x(), ylo, lo.z()), bhi(hi.x(), yhi, hi.z());
      if (fluid > 1e-14 * vol)
        for (Index q = 0; q < hexr.size(); ++q) {
          CutPoint p;
          p.x = blo + Eigen::Vector3d(hexr.points.row(q).transpose()).cwiseProduct(bhi - blo);
          p.ref = ref_of(p.x);
          p.w = hexr.weights[q] * fluid;
          cc.volume.push_back(p);
        }
      if (fluid > 1e-14 * vol)
        for (size_t k = 0; k < solids.size(); ++k) {
          const double yw = solids[k].c / solids[k].n.y();
          if (yw < lo.y() - 1e-12 * hcell || yw > hi.y() + 1e-12 * hcell) continue;
          if (std::abs(yw - (solids[k].n.y() > 0 ? ylo : yhi)) > 1e-12 * hcell) continue;
          const double a = (hi.x() - lo.x()) * (hi.z() - lo.z());
          for (Index q = 0; q < quadr.size(); ++q)
            add_wall(Eigen::Vector3d(lo.x() + quadr.points(q, 0) * (hi.x() - lo.x()), yw,
                                     lo.z() + quadr.points(q, 1) * (hi.z() - lo.z())),
                     quadr.weights[q] * a, k);
        }
    }
    const double frac = std::clamp(fluid / vol, 0.0, 1.0);
    cc.fluid_fraction[size_t(r)] = frac;
    // A full cell whose face carries the wall counts as cut (as compute_cut_cells has it): its faces get
    // the ghost penalty, so the method is continuous as a wall slides onto a grid line.
    const bool has_wall = Index(cc.wall.size()) > cc.wall_offset[size_t(r)];
    cc.state[size_t(r)] = frac <= 1e-12                       ? CutState::Solid
                          : frac >= 1 - 1e-12 && !has_wall ? CutState::Fluid
                                                             : CutState::Cut;
    if (cc.state[size_t(r)] == CutState::Solid) cc.wall.resize(size_t(cc.wall_offset[size_t(r)]));
    if (cc.state[size_t(r)] != CutState::Cut) cc.volume.resize(size_t(cc.volume_offset[size_t(r)]));
    cc.volume_offset[size_t(r) + 1] = Index(cc.volume.size());
    cc.wall_offset[size_t(r) + 1] = Index(cc.wall.size());
    cc.fluid_volume += fluid;
  }
  for (const WallPoint& w : cc.wall) cc.wall_measure += w.w;
  // Ghost faces: cell faces (sorted node sets) shared by two active cells, one at least cut.
  const std::vector<std::vector<int>> faces =
      d == 2 ? std::vector<std::vector<int>>{{0, 1}, {1, 2}, {2, 3}, {3, 0}}
             : std::vector<std::vector<int>>{{0, 1, 2, 3}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  std::map<std::vector<Index>, std::vector<std::pair<Index, int>>> owners;
  for (Index r = 0; r < nc; ++r)
    for (int f = 0; f < int(faces.size()); ++f) {
      std::vector<Index> key;
      for (int a : faces[size_t(f)]) key.push_back(cb.conn(r, a));
      std::sort(key.begin(), key.end());
      owners[key].push_back({r, f});
    }
  const QuadratureRule frule = rule(d == 2 ? CellType::Line : CellType::Quadrilateral, 3);
  for (const auto& [key, own] : owners) {
    if (own.size() != 2) continue;
    const Index c0 = std::min(own[0].first, own[1].first), c1 = std::max(own[0].first, own[1].first);
    const CutState s0 = cc.state[size_t(c0)], s1 = cc.state[size_t(c1)];
    if (s0 == CutState::Solid || s1 == CutState::Solid || (s0 != CutState::Cut && s1 != CutState::Cut)) continue;
    const int f = own[0].first == c0 ? own[0].second : own[1].second;
    const NodeCoords X0 = cell_coordinates(m, cb, c0), X1 = cell_coordinates(m, cb, c1);
    std::vector<Eigen::Vector3d> V;
    for (int a : faces[size_t(f)]) V.push_back(Eigen::Vector3d(X0(a, 0), X0(a, 1), d == 3 ? X0(a, 2) : 0.0));
    GhostFace g;
    g.cell[0] = c0, g.cell[1] = c1;
    const Eigen::Vector3d ctr0 = vertex_centroid(X0), ctr1 = vertex_centroid(X1);
    Eigen::Vector3d n;
    if (d == 2) n = Eigen::Vector3d(V[1].y() - V[0].y(), V[0].x() - V[1].x(), 0);
    else n = (V[1] - V[0]).cross(V[3] - V[0]);
    n.normalize();
    if (n.dot(ctr1 - ctr0) < 0) n = -n;
    g.normal = n;
    for (size_t i = 0; i < V.size(); ++i) g.h = std::max(g.h, (V[(i + 1) % V.size()] - V[i]).norm());
    for (Index q = 0; q < frule.size(); ++q) {
      Eigen::Vector3d x;
      double w;
      if (d == 2) {
        x = V[0] + frule.points(q, 0) * (V[1] - V[0]);
        w = frule.weights[q] * (V[1] - V[0]).norm();
      } else {  // parallelogram face
        x = V[0] + frule.points(q, 0) * (V[1] - V[0]) + frule.points(q, 1) * (V[3] - V[0]);
        w = frule.weights[q] * (V[1] - V[0]).cross(V[3] - V[0]).norm();
      }
      g.x.push_back(x);
      g.ref0.push_back(map_to_reference(cb.type, X0, x).xi);
      g.ref1.push_back(map_to_reference(cb.type, X1, x).xi);
      g.w.push_back(w);
    }
    cc.ghost_faces.push_back(g);
  }
  return cc;
}

}  // namespace fracfsi::test
