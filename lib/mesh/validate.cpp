#include "mesh/validate.hpp"

#include <cmath>

#include "base/error.hpp"
#include "mesh/quality.hpp"

namespace fracfsi {

void validate_mesh(const Mesh& m, const std::string& src) {
  if (m.dim != 2 && m.dim != 3) throw InputError(src + ": mesh dimension must be 2 or 3, found " + std::to_string(m.dim));
  for (Index i = 0; i < m.num_points(); ++i)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(m.points(i, k)))
        throw InputError(src + ": /mesh/points: non-finite coordinate (NaN or Inf) at point " + std::to_string(i));
  if (m.cells.empty() || m.num_cells() == 0) throw InputError(src + ": /mesh/cells: the mesh has no cells");
  auto check_block = [&](const CellBlock& b, const std::string& where, bool volume) {
    if (b.conn.cols() != nodes_per_cell(b.type))
      throw InputError(src + ": " + where + ": expected " + std::to_string(nodes_per_cell(b.type)) + " nodes per " +
                       cell_type_name(b.type) + ", found " + std::to_string(b.conn.cols()));
    for (Index r = 0; r < b.size(); ++r)
      for (Index a = 0; a < b.conn.cols(); ++a)
        if (b.conn(r, a) < 0 || b.conn(r, a) >= m.num_points())
          throw InputError(src + ": " + where + ": node index " + std::to_string(b.conn(r, a)) + " of cell " +
                           std::to_string(r) + " out of range [0, " + std::to_string(m.num_points()) + ")");
    if (!volume) return;
    double total = 0;
    for (Index r = 0; r < b.size(); ++r) {
      const double q = cell_quality(m, b, r);
      if (!(q > 1e-12))
        throw InputError(src + ": " + where + ": cell " + std::to_string(r) + " is " +
                         (q < -1e-12 ? "inverted" : "degenerate") + " (scaled Jacobian " + std::to_string(q) + ")");
      // The scaled Jacobian is scale-free: a box of 1e300 m has perfect cells of infinite measure.
      const double v = cell_measure(m, b, r);
      total += v;
      if (!(v > 0) || !std::isfinite(v) || !std::isfinite(total))
        throw InputError(src + ": " + where + ": cell " + std::to_string(r) + " has " +
                         (std::isfinite(v) && std::isfinite(total) ? "a zero measure" : "a measure beyond double range") +
                         " (coordinates too small or too large)");
    }
  };
  for (const auto& b : m.cells) {
    if (cell_dim(b.type) != m.dim)
      throw InputError(src + ": /mesh/cells/" + cell_type_name(b.type) + ": cell dimension does not match mesh dimension " +
                       std::to_string(m.dim));
    check_block(b, std::string("/mesh/cells/") + cell_type_name(b.type), true);
  }
  for (const auto& b : m.facets) check_block(b, std::string("/mesh/facets/") + cell_type_name(b.type), false);
  for (const auto& [name, ids] : m.regions)
    for (Index c : ids)
      if (c < 0 || c >= m.num_cells())
        throw InputError(src + ": /mesh/regions/" + name + ": cell id " + std::to_string(c) + " out of range");
  for (const auto& [name, ids] : m.boundaries)
    for (Index f : ids)
      if (f < 0 || f >= m.num_facets())
        throw InputError(src + ": /mesh/boundaries/" + name + ": facet id " + std::to_string(f) + " out of range");
  for (const auto& c : m.constraints) {
    if (c.node < 0 || c.node >= m.num_points() || c.masters.size() != c.weights.size())
      throw InputError(src + ": /mesh/constraints: malformed constraint of node " + std::to_string(c.node));
    for (Index k : c.masters)
      if (k < 0 || k >= m.num_points()) throw InputError(src + ": /mesh/constraints: master node out of range");
  }
}

}  // namespace fracfsi
