#include "solid/material.hpp"

#include <cmath>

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
  for (const Material& m : cells_) {
    if (!(m.young > 0) || !std::isfinite(m.young))
      throw UsageError("option '--young': Young's modulus must be positive, got " + std::to_string(m.young));
    if (!(m.poisson > -1 && m.poisson < 0.5))
      throw UsageError("option '--poisson': Poisson's ratio must lie in (-1, 0.5), got " + std::to_string(m.poisson));
  }
}

}  // namespace fracfsi::solid
