// Surfaces for the Reynolds tests: a flat rectangle of triangles with an aperture function, and a
// planar strip placed in space.
#pragma once

#include <functional>

#include "mesh/box.hpp"
#include "reynolds/fracture_surface.hpp"

namespace fracfsi::test {

// [0, lx] x [0, ly] with nx x ny squares split into triangles; boundaries left, right, bottom, top.
inline FractureSurface box_surface(int nx, int ny, double lx, double ly,
                                   const std::function<double(double, double)>& aperture) {
  BoxSpec b;
  b.dim = 2;
  b.hi = {lx, ly, 0};
  b.n = {nx, ny, 1};
  b.simplex = true;
  FractureSurface s;
  s.mesh = triangulate_surface(make_box(b), "box");
  s.aperture.resize(s.mesh.num_points());
  for (Index i = 0; i < s.mesh.num_points(); ++i) s.aperture[i] = aperture(s.mesh.points(i, 0), s.mesh.points(i, 1));
  s.plane.assign(size_t(s.mesh.num_cells()), 0);
  return s;
}

// The same surface mapped into space: x -> origin + x * u + y * v (u, v orthonormal), dim 3.
inline FractureSurface place(FractureSurface s, const Eigen::Vector3d& origin, const Eigen::Vector3d& u,
                             const Eigen::Vector3d& v) {
  for (Index i = 0; i < s.mesh.num_points(); ++i) {
    const double x = s.mesh.points(i, 0), y = s.mesh.points(i, 1);
    s.mesh.points.row(i) = (origin + x * u + y * v).transpose();
  }
  s.mesh.dim = 3;
  return s;
}

}  // namespace fracfsi::test
