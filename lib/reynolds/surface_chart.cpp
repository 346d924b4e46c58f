#include "reynolds/surface_chart.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "base/error.hpp"

namespace fracfsi {

namespace {

// The smallest |projected area| / area over the triangles in the chart (s, t).
double worst_projection(const Mesh& surface, const Eigen::Vector3d& s, const Eigen::Vector3d& t) {
  const Eigen::Vector3d n = s.cross(t);
  const CellBlock& tri = surface.cells.at(0);
  double worst = 1.0;
  for (Index e = 0; e < tri.size(); ++e) {
    const Eigen::Vector3d p0 = surface.points.row(tri.conn(e, 0)), p1 = surface.points.row(tri.conn(e, 1)),
                          p2 = surface.points.row(tri.conn(e, 2));
    const Eigen::Vector3d c = (p1 - p0).cross(p2 - p0);
    worst = std::min(worst, std::abs(c.dot(n)) / c.norm());
  }
  return worst;
}

}  // namespace

Mesh planar_chart(const Mesh& surface, Eigen::MatrixXd& position, const std::string& source) {
  const Index n = surface.num_points();
  position = surface.points;
  const Eigen::RowVector3d c = surface.points.colwise().mean();
  const Eigen::MatrixXd d = surface.points.rowwise() - c;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(d.transpose() * d);  // ascending eigenvalues
  const Eigen::Matrix3d ax = es.eigenvectors();
  // The best-fit plane (normal: the smallest principal axis); if a triangle projects to (almost)
  // nothing there, the plane normal to the middle axis (a narrow network of inclined planes, e.g.
  // benchmark3d's channels: longer across the channels than along their width).
  Eigen::Vector3d s = ax.col(2), t = ax.col(1);
  if (!(worst_projection(surface, s, t) > 1e-3) && worst_projection(surface, ax.col(2), ax.col(0)) > 1e-3)
    t = ax.col(0);
  Mesh out = surface;
  out.dim = 2;
  for (Index i = 0; i < n; ++i) out.points.row(i) << d.row(i).dot(s), d.row(i).dot(t), 0.0;
  CellBlock& tri = out.cells.at(0);
  for (Index e = 0; e < tri.size(); ++e) {
    const Eigen::Vector3d p0 = surface.points.row(tri.conn(e, 0)), p1 = surface.points.row(tri.conn(e, 1)),
                          p2 = surface.points.row(tri.conn(e, 2));
    const double area3 = 0.5 * (p1 - p0).cross(p2 - p0).norm();
    const Eigen::Vector3d q0 = out.points.row(tri.conn(e, 0)), q1 = out.points.row(tri.conn(e, 1)),
                          q2 = out.points.row(tri.conn(e, 2));
    const double area2 = 0.5 * (q1 - q0).cross(q2 - q0).z();
    if (!(std::abs(area2) > 1e-3 * area3))
      throw InputError(source + ": triangle " + std::to_string(e) + " is (almost) perpendicular to the surface's "
                       "best-fit plane: the fracture is not a graph over one plane and its output needs one chart "
                       "per plane (not implemented)");
    if (area2 < 0) std::swap(tri.conn(e, 1), tri.conn(e, 2));
  }
  return out;
}

}  // namespace fracfsi
