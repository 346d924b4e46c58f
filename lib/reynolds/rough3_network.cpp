#include "reynolds/rough3_network.hpp"

#include <algorithm>
#include <cmath>

#include "base/error.hpp"
#include "reynolds/aperture_field.hpp"
#include "reynolds/fracture_network.hpp"
#include "reynolds/network_plane.hpp"

namespace fracfsi {

namespace {

constexpr double kPi = 3.14159265358979323846;

// One plane: x in [x0, x1] of the box, nodes every ~dx, dy; z = zc + slope (XI - x); aperture
// from `a` at origin + (x, y) times cos(atan(slope)).
FractureSurface strip(double x0, double x1, double ly, double dx, double dy, double zc, double xi, double slope,
                      const rough::Heightfield& a, const std::array<double, 2>& origin) {
  const double c = std::cos(std::atan(std::abs(slope)));
  return network_plane(x0, x1, ly, int(std::lround((x1 - x0) / dx)), int(std::lround(ly / dy)), zc, xi, slope,
                       [&](double x, double y) { return std::max(a.sample(origin[0] + x, origin[1] + y), 0.0) * c; },
                       a.source);
}

}  // namespace

rough::Heightfield read_aperture_heightfield(const std::string& path) {
  const FractureSurface g = read_aperture_grid(path);
  const Points& x = g.mesh.points;
  rough::Heightfield h;
  h.source = path;
  h.x0 = x.col(0).minCoeff(), h.y0 = x.col(1).minCoeff();
  const double x1 = x.col(0).maxCoeff(), y1 = x.col(1).maxCoeff();
  // a synth-fracture grid: node i + nx j at (x0 + i dx, y0 + j dy)
  h.nx = 1;
  while (h.nx < x.rows() && x(h.nx, 1) == x(0, 1)) ++h.nx;
  h.ny = int(x.rows() / h.nx);
  if (h.nx < 2 || h.ny < 2 || Index(h.nx) * h.ny != x.rows())
    throw InputError(path + ": /mesh/points: not a regular node grid (a synth-fracture output is one)");
  h.dx = (x1 - h.x0) / (h.nx - 1), h.dy = (y1 - h.y0) / (h.ny - 1);
  for (int j = 0; j < h.ny; ++j)
    for (int i = 0; i < h.nx; ++i) {
      const Index k = i + Index(h.nx) * j;
      if (std::abs(x(k, 0) - h.x(i)) > 1e-9 * (x1 - h.x0) || std::abs(x(k, 1) - h.y(j)) > 1e-9 * (y1 - h.y0))
        throw InputError(path + ": /mesh/points: not a regular node grid in i + nx j order");
    }
  h.z.assign(g.aperture.data(), g.aperture.data() + g.aperture.size());
  return h;
}

FractureSurface rough3_network(const Rough3NetworkParams& p, const std::vector<rough::Heightfield>& apertures) {
  if (apertures.size() != 3) throw InputError("rough3: three aperture grids (main, upper branch, lower branch)");
  const double xi = p.x_intersection < 0 ? 0.4 * p.lx : p.x_intersection;
  if (!(xi > 0 && xi < p.lx)) throw InputError("rough3: the intersection x must lie inside the box");
  const rough::Heightfield& m = apertures[0];
  const std::array<double, 2> origin = p.origin_given ? p.origin : std::array<double, 2>{m.x0, m.y0};
  for (const auto& a : apertures)
    if (!a.covers(origin[0], origin[1], origin[0] + p.lx, origin[1] + p.ly))
      throw InputError(a.source + ": the grid does not cover the box's footprint at the surface origin");
  const double zc = p.lz / 2, tu = std::tan(p.angle_upper * kPi / 180), tl = std::tan(p.angle_lower * kPi / 180);
  if (!(zc + xi * tu < p.lz && zc - xi * tl > 0)) throw InputError("rough3: the branches leave the box");
  std::vector<std::pair<std::string, FractureSurface>> planes;
  planes.emplace_back("main", strip(xi, p.lx, p.ly, m.dx, m.dy, zc, xi, 0.0, apertures[0], origin));
  planes.emplace_back("upper", strip(0, xi, p.ly, m.dx, m.dy, zc, xi, tu, apertures[1], origin));
  planes.emplace_back("lower", strip(0, xi, p.ly, m.dx, m.dy, zc, xi, -tl, apertures[2], origin));
  FractureSurface s = merge_fracture_planes(planes, 1e-9 * p.lx);
  join_boundaries(s, "left", {"upper_left", "lower_left"});
  join_boundaries(s, "right", {"main_right"});
  join_boundaries(s, "front", {"main_bottom", "upper_bottom", "lower_bottom"});
  join_boundaries(s, "back", {"main_top", "upper_top", "lower_top"});
  return s;
}

}  // namespace fracfsi
