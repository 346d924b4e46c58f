#include "reynolds/network_plane.hpp"

#include <algorithm>

#include "mesh/box.hpp"

namespace fracfsi {

FractureSurface network_plane(double x0, double x1, double ly, int nx, int ny, double zc, double xi, double slope,
                              const std::function<double(double, double)>& aperture, const std::string& source) {
  BoxSpec b;
  b.dim = 2;
  b.lo = {x0, 0, 0};
  b.hi = {x1, ly, 0};
  b.n = {std::max(1, nx), std::max(1, ny), 1};
  b.simplex = true;
  FractureSurface s;
  s.mesh = triangulate_surface(make_box(b), source);
  s.mesh.dim = 3;
  s.aperture.resize(s.mesh.num_points());
  for (Index i = 0; i < s.mesh.num_points(); ++i) {
    const double x = s.mesh.points(i, 0), y = s.mesh.points(i, 1);
    s.aperture[i] = aperture(x, y);
    s.mesh.points(i, 2) = zc + slope * (xi - x);
  }
  s.plane.assign(size_t(s.mesh.num_cells()), 0);
  return s;
}

void join_boundaries(FractureSurface& s, const std::string& name, const std::vector<std::string>& parts) {
  auto& dst = s.mesh.boundaries[name];
  for (const auto& q : parts) {
    const auto& ids = s.mesh.boundaries.at(q);
    dst.insert(dst.end(), ids.begin(), ids.end());
  }
  std::sort(dst.begin(), dst.end());
  dst.erase(std::unique(dst.begin(), dst.end()), dst.end());
}

}  // namespace fracfsi
