#include "fluid/diagnostics.hpp"

#include <Eigen/Geometry>
#include <array>
#include <cmath>

#include "base/error.hpp"
#include "base/parse.hpp"
#include "fe/assembly.hpp"
#include "fe/geometry.hpp"
#include "fe/lagrange.hpp"
#include "mesh/lookup.hpp"

namespace fracfsi {

namespace {

Vector interleave(const Eigen::MatrixXd& v) {
  Vector x(v.size());
  for (Index k = 0; k < v.rows(); ++k)
    for (Index i = 0; i < v.cols(); ++i) x[k * v.cols() + i] = v(k, i);
  return x;
}

const int kQuadTris[2][3] = {{0, 1, 2}, {0, 2, 3}};
const int kHexTets[6][4] = {{0, 1, 2, 6}, {0, 2, 3, 6}, {0, 3, 7, 6}, {0, 7, 4, 6}, {0, 4, 5, 6}, {0, 5, 1, 6}};

// Velocity . n at reference point xi of cell (block b, row r).
double vn_at(const Mesh& m, const CellBlock& b, Index r, const Eigen::MatrixXd& v, const Eigen::Vector3d& xi,
             const Eigen::Vector3d& n) {
  const ShapeVector N = shape_values(b.type, xi);
  double s = 0;
  for (Index a = 0; a < b.conn.cols(); ++a)
    for (int i = 0; i < m.dim; ++i) s += N[a] * v(b.conn(r, a), i) * n[i];
  return s;
}

}  // namespace

double boundary_flow_rate(const Mesh& mesh, const Eigen::MatrixXd& v, const std::string& boundary,
                          const std::vector<double>& orientation) {
  double q = 0;
  for (Index id : boundary_facets(mesh, boundary)) {
    const auto [b, r] = mesh.locate_facet(id);
    const CellBlock& fb = mesh.facets[b];
    ElementValues ev(mesh, fb, 2);  // cheap for facets; one per facet keeps the code simple
    ev.reinit(r);
    for (int qp = 0; qp < ev.num_points(); ++qp) {
      const Eigen::Vector3d n = orientation[size_t(id)] * ev.normal(qp);
      double vn = 0;
      for (int a = 0; a < ev.num_nodes(); ++a)
        for (int i = 0; i < mesh.dim; ++i) vn += ev.N(qp, a) * v(ev.node(a), i) * n[i];
      q += vn * ev.JxW(qp);
    }
  }
  return q;
}

FluxPlane parse_flux_plane(const std::string& option, const std::string& value, int dim) {
  auto [name, nums] = name_numbers(option, value);
  if (int(nums.size()) != 2 * dim)
    throw UsageError("option '--" + option + "': expected NAME=POINT,NORMAL with " + std::to_string(2 * dim) +
                     " numbers in " + std::to_string(dim) + "D, got '" + value + "'");
  FluxPlane p;
  p.name = name;
  for (int i = 0; i < dim; ++i) p.point[i] = nums[size_t(i)], p.normal[i] = nums[size_t(dim + i)];
  if (!(p.normal.norm() > 0)) throw UsageError("option '--" + option + "': the normal of '" + name + "' is zero");
  p.normal.normalize();
  return p;
}

double plane_flow_rate(const Mesh& mesh, const Eigen::MatrixXd& v, const FluxPlane& plane, const FluidPoint& in_fluid) {
  const Eigen::Vector3d& n = plane.normal;
  double q = 0;
  Index offset = 0;  // global id of the block's first cell
  for (const CellBlock& b : mesh.cells) {
    offset += b.size();
    if (cell_dim(b.type) != mesh.dim) continue;
    const Index first = offset - b.size();
    const Points ref = reference_nodes(b.type);
    std::vector<std::vector<int>> simplices;
    if (b.type == CellType::Quadrilateral)
      for (const auto& t : kQuadTris) simplices.push_back({t[0], t[1], t[2]});
    else if (b.type == CellType::Hexahedron)
      for (const auto& t : kHexTets) simplices.push_back({t[0], t[1], t[2], t[3]});
    else
      simplices.push_back(mesh.dim == 2 ? std::vector<int>{0, 1, 2} : std::vector<int>{0, 1, 2, 3});
    for (Index r = 0; r < b.size(); ++r) {
      const NodeCoords X = cell_coordinates(mesh, b, r);
      std::array<double, 8> phi{};
      bool pos = false, neg = false;
      for (Index a = 0; a < b.conn.cols(); ++a) {
        Eigen::Vector3d x = Eigen::Vector3d::Zero();
        x.head(mesh.dim) = X.row(a).transpose();
        phi[size_t(a)] = (x - plane.point).dot(n);
        (phi[size_t(a)] >= 0 ? pos : neg) = true;
      }
      if (!pos || !neg) continue;
      for (const auto& s : simplices) {
        // cut points (reference and physical) on edges whose ends lie on different sides
        std::vector<Eigen::Vector3d> cut_ref;
        std::vector<int> plus, minus;
        for (int k : s) (phi[size_t(k)] >= 0 ? plus : minus).push_back(k);
        if (plus.empty() || minus.empty()) continue;
        auto cut = [&](int a, int c) {
          const double t = phi[size_t(a)] / (phi[size_t(a)] - phi[size_t(c)]);
          return Eigen::Vector3d(ref.row(a).transpose() + t * (ref.row(c) - ref.row(a)).transpose());
        };
        if (mesh.dim == 2) {
          for (int a : plus)
            for (int c : minus) cut_ref.push_back(cut(a, c));
        } else if (plus.size() == 2 && minus.size() == 2) {
          cut_ref = {cut(plus[0], minus[0]), cut(plus[0], minus[1]), cut(plus[1], minus[1]), cut(plus[1], minus[0])};
        } else {
          for (int a : plus)
            for (int c : minus) cut_ref.push_back(cut(a, c));
        }
        auto phys = [&](const Eigen::Vector3d& xi) { return map_to_physical(b.type, X, xi); };
        // v . n at a reference point, 0 where in_fluid says solid (the cut cells' rock part)
        auto vn = [&](const Eigen::Vector3d& xi) {
          return !in_fluid || in_fluid(first + r, phys(xi)) ? vn_at(mesh, b, r, v, xi, n) : 0.0;
        };
        if (mesh.dim == 2) {
          if (cut_ref.size() != 2) continue;
          const double len = (phys(cut_ref[1]) - phys(cut_ref[0])).norm();
          const double g = 0.5 / std::sqrt(3.0);
          for (double t : {0.5 - g, 0.5 + g}) q += 0.5 * len * vn(cut_ref[0] + t * (cut_ref[1] - cut_ref[0]));
        } else {
          for (size_t k = 1; k + 1 < cut_ref.size(); ++k) {  // fan triangles
            const Eigen::Vector3d &A = cut_ref[0], &B = cut_ref[k], &C = cut_ref[k + 1];
            const double area = 0.5 * (phys(B) - phys(A)).cross(phys(C) - phys(A)).norm();
            const double w[3][3] = {{2. / 3, 1. / 6, 1. / 6}, {1. / 6, 2. / 3, 1. / 6}, {1. / 6, 1. / 6, 2. / 3}};
            for (const auto& l : w) q += area / 3.0 * vn(l[0] * A + l[1] * B + l[2] * C);
          }
        }
      }
    }
  }
  return q;
}

double divergence_l2(const Mesh& mesh, const Eigen::MatrixXd& v) {
  const Vector x = interleave(v);
  const int d = int(v.cols());
  double s = 0;
  for_each_element(mesh, cell_sets(mesh), 2, [&](const ElementValues& ev) {
    for (int q = 0; q < ev.num_points(); ++q) {
      double div = 0;
      for (int i = 0; i < mesh.dim; ++i) div += ev.gradient(x, q, d, i)[i];
      s += div * div * ev.JxW(q);
    }
  });
  return std::sqrt(s);
}

double gradient_l2(const Mesh& mesh, const Eigen::MatrixXd& v) {
  const Vector x = interleave(v);
  const int d = int(v.cols());
  double s = 0;
  for_each_element(mesh, cell_sets(mesh), 2, [&](const ElementValues& ev) {
    for (int q = 0; q < ev.num_points(); ++q)
      for (int i = 0; i < mesh.dim; ++i) s += ev.gradient(x, q, d, i).squaredNorm() * ev.JxW(q);
  });
  return std::sqrt(s);
}

}  // namespace fracfsi
