// Isotropic linear elastic materials (Hooke) per cell of a multibody mesh.
// Lamé parameters lambda = E nu / ((1+nu)(1-2nu)), mu = E / (2(1+nu)); in 2D plane strain
// (eps_zz = 0) with the same lambda, mu and sigma_zz = lambda tr(eps).
#pragma once

#include <string>
#include <vector>

#include "mesh/mesh.hpp"

namespace fracfsi::solid {

struct Material {
  double young = 1e10;   // E (Pa); the paper's granodiorite
  double poisson = 0.33; // nu
  double lambda() const { return young * poisson / ((1 + poisson) * (1 - 2 * poisson)); }
  double mu() const { return young / (2 * (1 + poisson)); }
};

// The largest ratio of Young's moduli in one system that the solvers resolve (MaterialMap::validate).
constexpr double kMaxStiffnessContrast = 1e12;

// One material per volume cell (global cell id): a default, overridden region by region in order.
class MaterialMap {
 public:
  MaterialMap(const Mesh& mesh, Material fallback);
  // E (or nu) of every cell of `region` (InputError naming `source` if the region is unknown).
  void set_young(const Mesh& mesh, const std::string& region, double E, const std::string& source);
  void set_poisson(const Mesh& mesh, const std::string& region, double nu, const std::string& source);
  const Material& operator[](Index cell) const { return cells_[std::size_t(cell)]; }
  Index size() const { return Index(cells_.size()); }
  // Throws UsageError unless E > 0 and -1 < nu < 0.5 everywhere and max E / min E <= kMaxStiffnessContrast.
  void validate() const;

 private:
  std::vector<Material> cells_;
};

}  // namespace fracfsi::solid
