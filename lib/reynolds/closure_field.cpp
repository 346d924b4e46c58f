#include "reynolds/closure_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "base/error.hpp"
#include "io/h5file.hpp"
#include "io/mesh_io.hpp"
#include "mesh/lookup.hpp"
#include "reynolds/gap_extension.hpp"

namespace fracfsi {

ClosureSampler::ClosureSampler(const Mesh& solid, const Eigen::VectorXd& gap_ref, const Eigen::VectorXd& gap,
                               const std::string& nonmortar, const std::string& source,
                               const Eigen::VectorXd& constrained) {
  std::map<Index, Index> local;
  auto node = [&](Index n) {
    auto [it, added] = local.emplace(n, Index(xy_.size()));
    if (added) {
      xy_.emplace_back(solid.points(n, 0), solid.points(n, 1));
      value_.push_back(gap_ref[n] - gap[n]);
    }
    return it->second;
  };
  for (Index f : boundary_facets(solid, nonmortar, source)) {
    const auto [blk, r] = solid.locate_facet(f);
    const CellBlock& b = solid.facets[size_t(blk)];
    if (b.type != CellType::Triangle && b.type != CellType::Quadrilateral)
      throw InputError(source + ": boundary '" + nonmortar + "' has " + cell_type_name(b.type) + " facets");
    tri_.push_back({node(b.conn(r, 0)), node(b.conn(r, 1)), node(b.conn(r, 2))});
    if (b.type == CellType::Quadrilateral) tri_.push_back({node(b.conn(r, 0)), node(b.conn(r, 2)), node(b.conn(r, 3))});
  }
  if (tri_.empty()) throw InputError(source + ": boundary '" + nonmortar + "' is empty");
  if (constrained.size() > 0) {
    std::vector<char> defined(value_.size(), 0);
    for (const auto& [n, l] : local) defined[size_t(l)] = constrained[n] > 0.5;
    extend_from_defined(value_, tri_, defined, source + ": boundary '" + nonmortar + "'");
  }
  Eigen::Vector2d hi = xy_[0];
  lo_ = xy_[0];
  for (const auto& p : xy_) lo_ = lo_.cwiseMin(p), hi = hi.cwiseMax(p);
  nb_ = std::max(1, int(std::sqrt(double(tri_.size()))));
  cell_ = ((hi - lo_) / nb_).cwiseMax(Eigen::Vector2d::Constant(1e-300));
  bins_.assign(size_t(nb_) * nb_, {});
  auto bin_of = [&](const Eigen::Vector2d& p, int axis) {
    return std::clamp(int(std::floor((p[axis] - lo_[axis]) / cell_[axis])), 0, nb_ - 1);
  };
  for (Index t = 0; t < Index(tri_.size()); ++t) {
    Eigen::Vector2d a = xy_[size_t(tri_[size_t(t)][0])], b = a;
    for (Index k : tri_[size_t(t)]) a = a.cwiseMin(xy_[size_t(k)]), b = b.cwiseMax(xy_[size_t(k)]);
    for (int j = bin_of(a, 1); j <= bin_of(b, 1); ++j)
      for (int i = bin_of(a, 0); i <= bin_of(b, 0); ++i) bins_[size_t(i + nb_ * j)].push_back(t);
  }
}

double ClosureSampler::operator()(double x, double y) const {
  const Eigen::Vector2d p(x, y);
  const int i = int(std::floor((x - lo_[0]) / cell_[0])), j = int(std::floor((y - lo_[1]) / cell_[1]));
  if (i >= -1 && i <= nb_ && j >= -1 && j <= nb_)
    for (Index t : bins_[size_t(std::clamp(i, 0, nb_ - 1) + nb_ * std::clamp(j, 0, nb_ - 1))]) {
      const auto& n = tri_[size_t(t)];
      const Eigen::Vector2d a = xy_[size_t(n[0])], e1 = xy_[size_t(n[1])] - a, e2 = xy_[size_t(n[2])] - a;
      const double det = e1.x() * e2.y() - e1.y() * e2.x();
      if (std::abs(det) <= 1e-300) continue;
      const Eigen::Vector2d d = p - a;
      const double l1 = (d.x() * e2.y() - d.y() * e2.x()) / det, l2 = (e1.x() * d.y() - e1.y() * d.x()) / det;
      const double tol = 1e-10;
      if (l1 >= -tol && l2 >= -tol && l1 + l2 <= 1 + tol)
        return (1 - l1 - l2) * value_[size_t(n[0])] + l1 * value_[size_t(n[1])] + l2 * value_[size_t(n[2])];
    }
  double best = std::numeric_limits<double>::infinity(), v = 0;
  for (size_t k = 0; k < xy_.size(); ++k) {
    const double d = (xy_[k] - p).squaredNorm();
    if (d < best) best = d, v = value_[k];
  }
  return v;
}

void superpose_closure(FractureSurface& s, const std::vector<ClosureSampler>& samplers) {
  const CellBlock& tri = s.mesh.cell_block();
  if (!s.corner_aperture.size()) {
    s.corner_aperture.resize(tri.size(), 3);
    for (Index t = 0; t < tri.size(); ++t)
      for (int k = 0; k < 3; ++k) s.corner_aperture(t, k) = s.aperture[tri.conn(t, k)];
  }
  // one closure per (plane, node)
  std::map<std::pair<int, Index>, double> closure;
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(s.mesh.num_points());
  Eigen::VectorXi count = Eigen::VectorXi::Zero(s.mesh.num_points());
  for (Index t = 0; t < tri.size(); ++t) {
    const int p = s.plane.empty() ? 0 : s.plane[size_t(t)];
    if (p < 0 || p >= int(samplers.size())) throw InputError("closure: no contact pair for fracture plane " + std::to_string(p));
    for (int k = 0; k < 3; ++k) {
      const Index n = tri.conn(t, k);
      auto it = closure.find({p, n});
      if (it == closure.end())
        it = closure.emplace(std::make_pair(p, n), samplers[size_t(p)](s.mesh.points(n, 0), s.mesh.points(n, 1))).first;
      s.corner_aperture(t, k) = std::max(s.corner_aperture(t, k) - it->second, 0.0);
      sum[n] += s.corner_aperture(t, k), ++count[n];
    }
  }
  for (Index n = 0; n < s.mesh.num_points(); ++n)
    if (count[n]) s.aperture[n] = sum[n] / count[n];
}

std::vector<ClosureSampler> read_closure(const std::string& state, const std::string& reference,
                                         const std::vector<std::string>& pairs) {
  const Mesh solid = read_mesh(state);
  auto gap_of = [&](const std::string& path) {
    const h5::File f = h5::File::open_read(path);
    if (!has_field(f, "gap")) throw InputError(path + ": /fields/gap missing (a solve-contact output has it)");
    const Mesh m = path == state ? solid : read_mesh(path);
    if (m.num_points() != solid.num_points())
      throw InputError(path + ": its mesh differs from " + state + "'s (" + std::to_string(m.num_points()) + " against " +
                       std::to_string(solid.num_points()) + " nodes)");
    const Field g = read_field(f, "gap", solid);
    if (g.components() != 1 || g.location != Location::Point) throw InputError(path + ": /fields/gap must be a scalar point field");
    return Eigen::VectorXd(g.values.col(0));
  };
  const Eigen::VectorXd g = gap_of(state), g0 = gap_of(reference);
  // nodes with a contact row in both states (reynolds/gap_extension.hpp)
  Eigen::VectorXd constrained;
  for (const auto& [path, gap] : {std::make_pair(state, g), std::make_pair(reference, g0)}) {
    const Eigen::VectorXd c = read_constrained(h5::File::open_read(path), solid, gap);
    if (c.size()) constrained = constrained.size() ? Eigen::VectorXd(constrained.cwiseMin(c)) : c;
  }
  std::vector<ClosureSampler> out;
  for (const std::string& pair : pairs) {
    const auto colon = pair.find(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == pair.size())
      throw InputError(state + ": contact pair '" + pair + "' is not MORTAR:NONMORTAR");
    out.emplace_back(solid, g0, g, pair.substr(colon + 1), state, constrained);
  }
  return out;
}

}  // namespace fracfsi
