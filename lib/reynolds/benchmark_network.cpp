#include "reynolds/benchmark_network.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "base/error.hpp"
#include "reynolds/fracture_network.hpp"
#include "reynolds/network_plane.hpp"

namespace fracfsi {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kUnitDepth = 1.0;  // m: benchmark2d's flow is per unit depth
}  // namespace

BenchmarkNetwork benchmark_network(const BenchmarkNetworkParams& p) {
  const std::string src = p.dim == 2 ? "benchmark2d" : "benchmark3d";
  const double xi = p.x_intersection, a = p.aperture, zc = p.height / 2;
  if (!(a > 0) || !(p.length > 0) || !(p.height > 0) || (p.dim == 3 && !(p.width > 0)))
    throw InputError(src + ": the box and the aperture must be positive");
  if (!(xi > 0 && xi < p.length)) throw InputError(src + ": the intersection x must lie inside the box");
  if (!(p.angle_upper > 0 && p.angle_upper < 90 && p.angle_lower > 0 && p.angle_lower < 90))
    throw InputError(src + ": the branch angles must lie in (0, 90) degrees");
  const double tu = p.angle_upper * kPi / 180, tl = p.angle_lower * kPi / 180;
  if (!(zc + xi * std::tan(tu) < p.height && zc - xi * std::tan(tl) > 0))
    throw InputError(src + ": the branches leave the box");
  const double ly = p.dim == 2 ? kUnitDepth : p.width;
  const int ny = p.dim == 2 ? 1 : std::max(1, int(std::lround(ly / a)));
  const auto constant = [a](double, double) { return a; };
  const auto cells = [a](double len) { return std::max(1, int(std::lround(len / a))); };
  std::vector<std::pair<std::string, FractureSurface>> planes;
  planes.emplace_back("main", network_plane(xi, p.length, ly, cells(p.length - xi), ny, zc, xi, 0.0, constant, src));
  planes.emplace_back("upper", network_plane(0, xi, ly, cells(xi), ny, zc, xi, std::tan(tu), constant, src));
  planes.emplace_back("lower", network_plane(0, xi, ly, cells(xi), ny, zc, xi, -std::tan(tl), constant, src));
  BenchmarkNetwork n;
  n.surface = merge_fracture_planes(planes, 1e-9 * p.length);
  FractureSurface& s = n.surface;
  join_boundaries(s, "inlet", {"upper_left", "lower_left"});
  join_boundaries(s, "outlet", {"main_right"});
  join_boundaries(s, "front", {"main_bottom", "upper_bottom", "lower_bottom"});
  join_boundaries(s, "back", {"main_top", "upper_top", "lower_top"});
  const double depth = p.dim == 2 ? kUnitDepth : 0;
  // the branches descend from the junction line towards x = 0 (upper: z falls with x, lower: rises)
  n.channels.push_back({"main", 0, Eigen::Vector3d(1, 0, 0), p.length - xi, depth});
  n.channels.push_back({"upper", 1, Eigen::Vector3d(std::cos(tu), 0, -std::sin(tu)), xi / std::cos(tu), depth});
  n.channels.push_back({"lower", 2, Eigen::Vector3d(std::cos(tl), 0, std::sin(tl)), xi / std::cos(tl), depth});
  return n;
}

double channel_flow_rate(const FractureSurface& s, const ReynoldsSolution& sol, const NetworkChannel& c) {
  const auto& conn = s.mesh.cells[0].conn;
  double sum = 0;
  for (Index t = 0; t < conn.rows(); ++t) {
    if (s.plane[size_t(t)] != c.plane || !sol.open[size_t(t)]) continue;
    const Eigen::Vector3d x0 = s.mesh.points.row(conn(t, 0)).transpose(),
                          x1 = s.mesh.points.row(conn(t, 1)).transpose(),
                          x2 = s.mesh.points.row(conn(t, 2)).transpose();
    const double area = 0.5 * (x1 - x0).cross(x2 - x0).norm();
    sum += area * sol.flux.row(t).dot(c.tangent.transpose());
  }
  const double q = sum / c.length;
  return c.unit_depth > 0 ? q / c.unit_depth : q;
}

}  // namespace fracfsi
