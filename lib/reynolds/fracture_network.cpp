#include "reynolds/fracture_network.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "base/error.hpp"

namespace fracfsi {

FractureSurface merge_fracture_planes(const std::vector<std::pair<std::string, FractureSurface>>& planes,
                                      double tolerance) {
  if (planes.empty()) throw InputError("no fracture planes to merge");
  if (!(tolerance > 0)) throw InputError("merge tolerance must be > 0");
  // Nodes are binned on a grid of cell `tolerance`; a new node is merged with a kept node within the
  // tolerance in its own or a neighbouring bin.
  using Key = std::tuple<long, long, long>;
  std::map<Key, std::vector<Index>> bins;
  std::vector<Eigen::Vector3d> pts;
  std::vector<double> a_sum;
  std::vector<int> a_count;
  auto key_of = [&](const Eigen::Vector3d& x) {
    return Key{long(std::floor(x[0] / tolerance)), long(std::floor(x[1] / tolerance)), long(std::floor(x[2] / tolerance))};
  };
  auto find_or_add = [&](const Eigen::Vector3d& x, double a) {
    const Key k = key_of(x);
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dz = -1; dz <= 1; ++dz) {
          auto it = bins.find(Key{std::get<0>(k) + dx, std::get<1>(k) + dy, std::get<2>(k) + dz});
          if (it == bins.end()) continue;
          for (Index j : it->second)
            if ((pts[size_t(j)] - x).norm() <= tolerance) {
              a_sum[size_t(j)] += a, ++a_count[size_t(j)];
              return j;
            }
        }
    const Index j = Index(pts.size());
    pts.push_back(x);
    a_sum.push_back(a);
    a_count.push_back(1);
    bins[k].push_back(j);
    return j;
  };

  FractureSurface out;
  out.mesh.dim = 3;
  Index nt = 0, nf = 0;
  for (const auto& [name, s] : planes) nt += s.mesh.cell_block().size(), nf += s.mesh.num_facets();
  CellBlock tri, lines;
  tri.type = CellType::Triangle;
  tri.conn.resize(nt, 3);
  lines.type = CellType::Line;
  lines.conn.resize(nf, 2);
  out.corner_aperture.resize(nt, 3);
  Index t0 = 0, f0 = 0;
  for (size_t p = 0; p < planes.size(); ++p) {
    const auto& [name, s] = planes[p];
    std::vector<Index> map(size_t(s.mesh.num_points()));
    for (Index i = 0; i < s.mesh.num_points(); ++i)
      map[size_t(i)] = find_or_add(s.mesh.points.row(i).transpose(), s.aperture[i]);
    const CellBlock& b = s.mesh.cell_block();
    for (Index t = 0; t < b.size(); ++t) {
      for (int k = 0; k < 3; ++k) {
        tri.conn(t0 + t, k) = map[size_t(b.conn(t, k))];
        out.corner_aperture(t0 + t, k) = s.corner(t, k);
      }
      out.plane.push_back(int(p));
      out.mesh.regions[name].push_back(t0 + t);
    }
    Index fl = 0;  // facets of this plane, renumbered in order of their blocks
    std::vector<Index> facet_id;
    for (const CellBlock& fb : s.mesh.facets) {
      if (fb.type != CellType::Line) throw InputError("plane '" + name + "': boundary facets must be lines");
      for (Index r = 0; r < fb.size(); ++r, ++fl) {
        lines.conn(f0 + fl, 0) = map[size_t(fb.conn(r, 0))];
        lines.conn(f0 + fl, 1) = map[size_t(fb.conn(r, 1))];
      }
    }
    for (const auto& [bname, ids] : s.mesh.boundaries) {
      auto& dst = out.mesh.boundaries[name + "_" + bname];
      for (Index id : ids) dst.push_back(f0 + id);
    }
    t0 += b.size();
    f0 += fl;
  }
  out.mesh.points.resize(Index(pts.size()), 3);
  out.aperture.resize(Index(pts.size()));
  for (size_t i = 0; i < pts.size(); ++i) {
    out.mesh.points.row(Index(i)) = pts[i].transpose();
    out.aperture[Index(i)] = a_sum[i] / a_count[i];
  }
  out.mesh.cells = {tri};
  out.mesh.facets = {lines};
  return out;
}

}  // namespace fracfsi
