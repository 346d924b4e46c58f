#include "reynolds/aperture_field.hpp"

#include <cmath>

#include "base/error.hpp"
#include "io/h5file.hpp"
#include "io/mesh_io.hpp"
#include "reynolds/contact_gap_field.hpp"

namespace fracfsi {

FractureSurface read_aperture_grid(const std::string& path) {
  const Mesh grid = read_mesh(path);
  FractureSurface s;
  s.mesh = triangulate_surface(grid, path);  // a surface of triangles or quadrilaterals
  const h5::File f = h5::File::open_read(path);
  if (!has_field(f, "aperture"))
    throw InputError(path + ": no point field /fields/aperture (a synth-fracture output has one)");
  const Field a = read_field(f, "aperture", grid);
  if (a.location != Location::Point || a.components() != 1)
    throw InputError(path + ": /fields/aperture must be a scalar point field");
  s.aperture = a.values.col(0);
  for (Index i = 0; i < s.aperture.size(); ++i)
    if (!std::isfinite(s.aperture[i]) || s.aperture[i] < 0)
      throw InputError(path + ": /fields/aperture must be finite and >= 0 (node " + std::to_string(i) + ": " +
                       std::to_string(s.aperture[i]) + ")");
  s.plane.assign(size_t(s.mesh.num_cells()), 0);
  return s;
}

double read_mismatch_length(const std::string& path) {
  const h5::File f = h5::File::open_read(path);
  if (!f.exists("/surface") || !f.has_attr("/surface", "mismatch_length")) return 0;
  const double l = f.attr_double("/surface", "mismatch_length");
  return std::isfinite(l) && l > 0 ? l : 0;
}

FractureSurface read_fracture_surface(const std::string& path, const std::vector<std::string>& pairs,
                                      std::string* route) {
  bool aperture = false, gap = false;
  {
    const h5::File f = h5::File::open_read(path);
    aperture = has_field(f, "aperture");
    gap = has_field(f, "gap");
  }
  if (aperture) {
    if (route) *route = "aperture grid (/fields/aperture)";
    return read_aperture_grid(path);
  }
  if (!gap)
    throw InputError(path + ": neither /fields/aperture (synth-fracture) nor /fields/gap (solve-contact, fsi-step)");
  const std::vector<std::string> p = pairs.empty() ? contact_pairs_of(path) : pairs;
  if (route) {
    *route = "deformed normal gap (/fields/gap) on the non-mortar surface of";
    for (const auto& q : p) *route += " " + q;
  }
  return read_contact_gap(path, p);
}

}  // namespace fracfsi
