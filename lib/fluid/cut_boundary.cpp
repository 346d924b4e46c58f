#include "fluid/cut_boundary.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "base/error.hpp"
#include "fe/geometry.hpp"
#include "fe/lagrange.hpp"

namespace fracfsi {

std::vector<FacetPart> cut_boundary_facets(const Mesh& mesh, const CutCells& cc, const std::string& boundary) {
  auto bit = mesh.boundaries.find(boundary);
  if (bit == mesh.boundaries.end()) throw InputError("no boundary named '" + boundary + "' in the fluid mesh");
  const int d = mesh.dim;
  // Cell faces by their sorted nodes: (cell, axis k, side s).
  struct Face {
    Index cell;
    int k, s;
  };
  std::map<std::vector<Index>, Face> faces;
  Index off = 0;
  for (const CellBlock& b : mesh.cells) {
    const Points ref = reference_nodes(b.type);
    for (Index r = 0; r < b.size(); ++r)
      for (int k = 0; k < d; ++k)
        for (int s = 0; s < 2; ++s) {
          std::vector<Index> key;
          for (Index a = 0; a < b.conn.cols(); ++a)
            if (std::abs(ref(a, k) - s) < 1e-12) key.push_back(b.conn(r, a));
          std::sort(key.begin(), key.end());
          faces[key] = {off + r, k, s};
        }
    off += b.size();
  }
  std::vector<FacetPart> out;
  for (Index f : bit->second) {
    const auto [fb, fr] = mesh.locate_facet(f);
    const Connectivity& fc = mesh.facets[size_t(fb)].conn;
    std::vector<Index> key(fc.row(fr).data(), fc.row(fr).data() + fc.cols());
    std::sort(key.begin(), key.end());
    auto it = faces.find(key);
    if (it == faces.end()) throw InputError("boundary '" + boundary + "': a facet is no face of a fluid cell");
    const Face& face = it->second;
    const CutState st = cc.state[size_t(face.cell)];
    if (st == CutState::Solid) continue;
    const auto [cb, cr] = mesh.locate_cell(face.cell);
    const CellBlock& b = mesh.cells[size_t(cb)];
    const NodeCoords X = cell_coordinates(mesh, b, cr);
    const Jacobian J = jacobian(b.type, X, reference_centroid(b.type));
    const Jacobian Jinv = jacobian_inverse(J);
    const Eigen::VectorXd gk = Jinv.row(face.k).transpose();  // J^-T e_k
    FacetPart p;
    p.normal.setZero();
    p.normal.head(d) = (face.s ? 1.0 : -1.0) * gk / gk.norm();
    const Points ref = reference_nodes(b.type);
    std::vector<int> local;
    for (Index a = 0; a < b.conn.cols(); ++a)
      if (std::abs(ref(a, face.k) - face.s) < 1e-12) local.push_back(int(a)), p.nodes.push_back(b.conn(cr, a));
    p.weight.assign(local.size(), 0.0);
    if (st == CutState::Fluid) {  // the whole face: |det J| |J^-T e_k|, a quarter / half per node
      const double meas = std::abs(jacobian_determinant(J)) * gk.norm();
      for (double& w : p.weight) w = meas / double(local.size());
    } else {
      const Eigen::VectorXd a = J.col(face.k);  // J e_k
      const double c = 1.0 - face.s;
      ShapeVector N;
      auto m_at = [&](Eigen::Vector3d xi, Eigen::VectorXd& m) {
        xi[face.k] = face.s;
        shape_values(b.type, xi, N);
        for (size_t i = 0; i < local.size(); ++i) m[Index(i)] = N[local[i]];
      };
      Eigen::VectorXd m(Index(local.size())), acc = Eigen::VectorXd::Zero(Index(local.size()));
      for (Index q = cc.volume_offset[size_t(face.cell)]; q < cc.volume_offset[size_t(face.cell) + 1]; ++q) {
        m_at(cc.volume[size_t(q)].ref, m);
        acc += cc.volume[size_t(q)].w * m;
      }
      for (Index q = cc.wall_offset[size_t(face.cell)]; q < cc.wall_offset[size_t(face.cell) + 1]; ++q) {
        const WallPoint& wp = cc.wall[size_t(q)];
        m_at(wp.ref, m);
        const double an = -a.dot(wp.normal.head(d));  // (J e_k) . n_f
        acc -= wp.w * (wp.ref[face.k] - c) * an * m;
      }
      acc *= gk.norm();
      for (size_t i = 0; i < local.size(); ++i) p.weight[i] = std::max(acc[Index(i)], 0.0);
    }
    out.push_back(std::move(p));
  }
  return out;
}

double cut_boundary_flow_rate(const Mesh& mesh, const CutCells& cc, const Eigen::MatrixXd& v, const std::string& boundary) {
  double q = 0;
  for (const FacetPart& p : cut_boundary_facets(mesh, cc, boundary))
    for (size_t i = 0; i < p.nodes.size(); ++i)
      q += p.weight[i] * v.row(p.nodes[i]).head(mesh.dim).dot(p.normal.head(mesh.dim));
  return q;
}

}  // namespace fracfsi
