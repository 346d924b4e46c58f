#include "transfer/solid_interior.hpp"

#include <Eigen/LU>
#include <cmath>

#include "base/error.hpp"

namespace fracfsi {

SolidInterior::SolidInterior(const Mesh& solid) : dim_(solid.dim) {
  std::vector<geom::Aabb> boxes;
  for (const CellBlock& b : solid.cells) {
    if (cell_dim(b.type) != solid.dim) continue;
    if (b.type != CellType::Triangle && b.type != CellType::Tetrahedron)
      throw InputError("solid mesh: the solid interior needs triangles / tetrahedra");
    for (Index r = 0; r < b.size(); ++r) {
      Cell c;
      geom::Aabb box;
      Eigen::Vector3d v[4];
      for (int i = 0; i <= dim_; ++i) {
        v[i].setZero();
        v[i].head(dim_) = solid.points.row(b.conn(r, i)).head(dim_).transpose();
        box.add(geom::Vec3{v[i].x(), v[i].y(), v[i].z()});
      }
      Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
      for (int i = 1; i <= dim_; ++i) M.col(i - 1) = v[i] - v[0];
      if (!(std::abs(M.determinant()) > 0)) continue;  // degenerate: no interior
      c.v0 = v[0];
      c.inv = M.inverse();
      c.tol = 1e-12;
      cells_.push_back(c);
      boxes.push_back(box);
    }
  }
  tree_ = geom::AabbTree(std::move(boxes));
}

bool SolidInterior::contains(const Eigen::Vector3d& x) const {
  bool in = false;
  const geom::Vec3 p{x.x(), x.y(), dim_ == 2 ? 0.0 : x.z()};
  tree_.for_each(geom::Aabb(p, p), [&](Index k) {
    if (in) return;
    const Cell& c = cells_[std::size_t(k)];
    Eigen::Vector3d d = x - c.v0;
    if (dim_ == 2) d.z() = 0;
    const Eigen::Vector3d l = c.inv * d;
    double s = 0;
    bool ok = true;
    for (int i = 0; i < dim_; ++i) ok = ok && l[i] >= -c.tol, s += l[i];
    in = ok && s <= 1 + c.tol;
  });
  return in;
}

}  // namespace fracfsi
