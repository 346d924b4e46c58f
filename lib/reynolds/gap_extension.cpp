#include "reynolds/gap_extension.hpp"

#include <algorithm>

#include "base/error.hpp"
#include "io/mesh_io.hpp"

namespace fracfsi {

Index extend_from_defined(std::vector<double>& values, const std::vector<std::array<Index, 3>>& triangles,
                          std::vector<char> defined, const std::string& what) {
  const std::size_t n = values.size();
  if (std::find(defined.begin(), defined.end(), 1) == defined.end())
    throw InputError(what + ": no node carries a contact row (no gap defined on the surface)");
  std::vector<std::vector<Index>> neighbours(n);
  for (const auto& t : triangles)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        if (a != b) neighbours[std::size_t(t[std::size_t(a)])].push_back(t[std::size_t(b)]);
  Index filled = 0;
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<char> next = defined;
    for (std::size_t i = 0; i < n; ++i) {
      if (defined[i]) continue;
      double sum = 0;
      int count = 0;
      for (Index j : neighbours[i])
        if (defined[std::size_t(j)]) sum += values[std::size_t(j)], ++count;
      if (count > 0) values[i] = sum / count, next[i] = 1, changed = true, ++filled;
    }
    defined.swap(next);
  }
  return filled;
}

Index extend_from_defined(std::vector<double>& values, const Mesh& surface, std::vector<char> defined,
                          const std::string& what) {
  const CellBlock& tb = surface.cells.front();
  std::vector<std::array<Index, 3>> tris(std::size_t(tb.size()));
  for (Index t = 0; t < tb.size(); ++t)
    for (int c = 0; c < 3; ++c) tris[std::size_t(t)][std::size_t(c)] = tb.conn(t, c);
  return extend_from_defined(values, tris, std::move(defined), what);
}

Eigen::VectorXd read_constrained(const h5::File& f, const Mesh& solid, const Eigen::VectorXd& gap) {
  if (has_field(f, "constrained")) return read_field(f, "constrained", solid).values.col(0);
  if (!has_field(f, "active")) return {};
  const Eigen::VectorXd active = read_field(f, "active", solid).values.col(0);
  Eigen::VectorXd c(gap.size());
  for (Index i = 0; i < gap.size(); ++i) c[i] = gap[i] != 0 || active[i] > 0.5 ? 1 : 0;
  return c;
}

}  // namespace fracfsi
