#include "reynolds/surface_chart.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>

#include "base/error.hpp"

namespace fracfsi {

Mesh planar_chart(const Mesh& surface, Eigen::MatrixXd& position, const std::string& source) {
  const Index n = surface.num_points();
  position = surface.points;
  const Eigen::RowVector3d c = surface.points.colwise().mean();
  const Eigen::MatrixXd d = surface.points.rowwise() - c;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(d.transpose() * d);  // ascending eigenvalues
  const Eigen::Vector3d s = es.eigenvectors().col(2), t = es.eigenvectors().col(1);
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
