#include "app/side_names.hpp"

#include <algorithm>
#include <cmath>
#include <set>

namespace fracfsi {

namespace {

const char* const kSides[] = {"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"};

// The boundary names the tool's options refer to.
std::set<std::string> named_boundaries(const Options& o) {
  std::set<std::string> out;
  for (const char* list : {"no-slip", "free-slip"})
    for (const auto& v : o.get_all(list))
      for (const auto& n : split(v, ',')) out.insert(n);
  for (const char* keyed : {"velocity", "parabolic-inflow", "pressure", "displace", "traction"})
    for (const auto& v : o.get_all(keyed)) out.insert(v.substr(0, v.find('=')));
  for (const auto& v : o.get_all("contact"))
    for (const auto& n : split(v, ':')) out.insert(n);
  for (const char* single : {"src-boundary", "dst-boundary"}) out.insert(o.get(single));
  return out;
}

}  // namespace

bool is_axis_side(const std::string& name) {
  return std::find(std::begin(kSides), std::end(kSides), name) != std::end(kSides);
}

void add_axis_sides(Mesh& m, const Options& o) {
  if (m.num_points() == 0) return;
  const Eigen::RowVector3d lo = m.points.colwise().minCoeff(), hi = m.points.colwise().maxCoeff();
  const double tol = 1e-9 * std::max((hi - lo).maxCoeff(), 1e-300);
  for (const std::string& name : named_boundaries(o)) {
    if (!is_axis_side(name) || m.boundaries.count(name)) continue;
    const int axis = name[0] - 'x';
    if (axis >= m.dim) continue;  // zmin in 2D: left to the lookup's "no boundary" error
    const double plane = name.compare(1, 3, "min") == 0 ? lo[axis] : hi[axis];
    std::vector<Index> ids;
    Index id = 0;
    for (const CellBlock& b : m.facets)
      for (Index r = 0; r < b.size(); ++r, ++id) {
        bool on = true;
        for (Index a = 0; a < b.conn.cols() && on; ++a) on = std::abs(m.points(b.conn(r, a), axis) - plane) <= tol;
        if (on) ids.push_back(id);
      }
    if (!ids.empty()) m.boundaries[name] = std::move(ids);
  }
}

}  // namespace fracfsi
