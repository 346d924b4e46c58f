#include "fluid/boundary_data.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "base/error.hpp"
#include "fe/dirichlet.hpp"
#include "fe/geometry.hpp"
#include "fe/lagrange.hpp"
#include "fe/quadrature.hpp"
#include "la/linear_solver.hpp"
#include "mesh/lookup.hpp"

namespace fracfsi {

namespace {

// Geometry of one facet at quadrature point xi: unit normal (facet_normal orientation), ds factor,
// shape values and surface gradients (nn x sdim).
struct FacetPoint {
  Eigen::Vector3d n;
  double ds = 0;
  ShapeVector N;
  Eigen::MatrixXd dN;
};

FacetPoint facet_point(CellType type, const NodeCoords& X, const Eigen::Vector3d& xi) {
  FacetPoint fp;
  shape_values(type, xi, fp.N);
  NodeMatrix dNref;
  shape_gradients(type, xi, dNref);
  const Jacobian J = jacobian(X, dNref);
  fp.ds = jacobian_determinant(J);
  fp.dN = Eigen::MatrixXd(dNref) * Eigen::MatrixXd(jacobian_inverse(J));
  fp.n = facet_normal(type, X, xi);
  return fp;
}

}  // namespace

std::map<Index, Eigen::Vector3d> nodal_normals(const Mesh& mesh, const std::vector<std::string>& boundaries,
                                               const std::vector<double>& orientation) {
  std::map<Index, Eigen::Vector3d> nn;
  for (const std::string& name : boundaries) {
    for (Index id : boundary_facets(mesh, name)) {
      const auto [b, r] = mesh.locate_facet(id);
      const CellBlock& fb = mesh.facets[b];
      const NodeCoords X = cell_coordinates(mesh, fb, r);
      const Eigen::Vector3d n = orientation[size_t(id)] * facet_normal(fb.type, X, reference_centroid(fb.type)) *
                                element_measure(fb.type, X);
      for (Index a = 0; a < fb.conn.cols(); ++a) {
        auto [pos, inserted] = nn.try_emplace(fb.conn(r, a), Eigen::Vector3d::Zero());
        pos->second += n;
      }
    }
  }
  for (auto& [node, n] : nn)
    if (n.norm() > 0) n.normalize();
  return nn;
}

Eigen::Vector3d boundary_normal(const Mesh& mesh, const std::string& boundary, const std::vector<double>& orientation,
                                double* measure) {
  const std::vector<Index>& facets = boundary_facets(mesh, boundary);
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  double area = 0;
  for (Index id : facets) {
    const auto [b, r] = mesh.locate_facet(id);
    const CellBlock& fb = mesh.facets[b];
    const NodeCoords X = cell_coordinates(mesh, fb, r);
    const double m = element_measure(fb.type, X);
    n += orientation[size_t(id)] * facet_normal(fb.type, X, reference_centroid(fb.type)) * m;
    area += m;
  }
  if (measure) *measure = area;
  return n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : n;
}

std::map<Index, double> developed_profile(const Mesh& mesh, const std::string& boundary) {
  const std::vector<Index>& facets = boundary_facets(mesh, boundary);
  // Local numbering of the boundary's nodes; rim = facet edges (3D) / end points (2D) used once.
  std::map<Index, int> local;
  std::map<std::pair<Index, Index>, int> edge_count;
  for (Index id : facets) {
    const auto [b, r] = mesh.locate_facet(id);
    const CellBlock& fb = mesh.facets[b];
    const int nn = int(fb.conn.cols());
    for (int a = 0; a < nn; ++a) local.try_emplace(fb.conn(r, a), int(local.size()));
    if (mesh.dim == 2) {
      for (int a = 0; a < nn; ++a) edge_count[{fb.conn(r, a), fb.conn(r, a)}]++;
    } else {
      for (int a = 0; a < nn; ++a) {
        Index p = fb.conn(r, a), q = fb.conn(r, (a + 1) % nn);
        edge_count[{std::min(p, q), std::max(p, q)}]++;
      }
    }
  }
  std::set<Index> rim;
  for (const auto& [e, count] : edge_count)
    if (count == 1) rim.insert(e.first), rim.insert(e.second);
  if (rim.empty()) throw InputError("boundary '" + boundary + "' is closed: a developed inflow profile needs a rim");
  const int n = int(local.size());
  std::vector<Eigen::Triplet<double>> t;
  Vector F = Vector::Zero(n);
  for (Index id : facets) {
    const auto [b, r] = mesh.locate_facet(id);
    const CellBlock& fb = mesh.facets[b];
    const NodeCoords X = cell_coordinates(mesh, fb, r);
    const QuadratureRule qr = rule(fb.type, 2);
    const int nn = int(fb.conn.cols());
    for (Index q = 0; q < qr.size(); ++q) {
      const FacetPoint fp = facet_point(fb.type, X, qr.points.row(q).transpose());
      const double w = qr.weights[q] * fp.ds;
      for (int a = 0; a < nn; ++a) {
        F[local[fb.conn(r, a)]] += w * fp.N[a];
        for (int c = 0; c < nn; ++c)
          t.emplace_back(local[fb.conn(r, a)], local[fb.conn(r, c)], w * fp.dN.row(a).dot(fp.dN.row(c)));
      }
    }
  }
  SparseMatrix K(n, n);
  K.setFromTriplets(t.begin(), t.end());
  DirichletBC bc;
  for (Index p : rim) bc.set(local[p], 0.0);
  apply_dirichlet(K, F, bc);
  const Vector phi = solve_linear(K, F, "auto");
  const double mx = phi.maxCoeff();
  if (!(mx > 0))
    throw InputError("boundary '" + boundary + "' has no interior node: too coarse for a developed profile");
  std::map<Index, double> out;
  for (const auto& [node, k] : local) out[node] = std::max(0.0, phi[k] / mx);
  return out;
}

void add_pressure_traction(const Mesh& mesh, const std::string& boundary, double p, const std::vector<double>& orientation,
                           int components, Vector& F) {
  const std::vector<Index>& facets = boundary_facets(mesh, boundary);
  for (Index id : facets) {
    const auto [b, r] = mesh.locate_facet(id);
    const CellBlock& fb = mesh.facets[b];
    const NodeCoords X = cell_coordinates(mesh, fb, r);
    const QuadratureRule qr = rule(fb.type, 2);
    for (Index q = 0; q < qr.size(); ++q) {
      const FacetPoint fp = facet_point(fb.type, X, qr.points.row(q).transpose());
      const Eigen::Vector3d h = -p * orientation[size_t(id)] * fp.n;
      const double w = qr.weights[q] * fp.ds;
      for (Index a = 0; a < fb.conn.cols(); ++a)
        for (int i = 0; i < mesh.dim; ++i) F[fb.conn(r, a) * components + i] += w * h[i] * fp.N[a];
    }
  }
}

}  // namespace fracfsi
