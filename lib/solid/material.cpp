#include "solid/material.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "base/error.hpp"
#include "io/mesh_io.hpp"

namespace fracfsi::solid {

MaterialMap::MaterialMap(const Mesh& mesh, Material fallback) : cells_(std::size_t(mesh.num_cells()), fallback) {}

void MaterialMap::set_young(const Mesh& mesh, const std::string& region, double E, const std::string& source) {
  for (Index c : region_cells(mesh, region, source)) cells_[std::size_t(c)].young = E;
}

void MaterialMap::set_poisson(const Mesh& mesh, const std::string& region, double nu, const std::string& source) {
  for (Index c : region_cells(mesh, region, source)) cells_[std::size_t(c)].poisson = nu;
}

void MaterialMap::validate() const {
  double lo = HUGE_VAL, hi = 0;
  for (const Material& m : cells_) {
    if (!(m.young > 0) || !std::isfinite(m.young))
      throw UsageError("option '--young': Young's modulus must be positive, got " + std::to_string(m.young));
    if (!(m.poisson > -1 && m.poisson < 0.5))
      throw UsageError("option '--poisson': Poisson's ratio must lie in (-1, 0.5), got " + std::to_string(m.poisson));
    lo = std::min(lo, m.young), hi = std::max(hi, m.young);
  }
  // One stiffness matrix holds all bodies: beyond ~1e12 the soft body's entries fall below the
  // stiff one's rounding (eps 2.2e-16 times the condition growth) and the contact pressures come
  // out wrong in sign and size (measured: 1e16 on the patch test; 1e12 still exact).
  if (!cells_.empty() && hi / lo > kMaxStiffnessContrast) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "option '--young': the stiffness contrast E_max/E_min = %.3g (%.3g / %.3g Pa) "
                  "exceeds %.0e, beyond what one double-precision system resolves", hi / lo, hi, lo, kMaxStiffnessContrast);
    throw UsageError(buf);
  }
}

}  // namespace fracfsi::solid
