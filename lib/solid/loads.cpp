#include "solid/loads.hpp"

#include <cmath>

#include "base/error.hpp"
#include "base/parse.hpp"
#include "fe/assembly.hpp"
#include "io/h5file.hpp"
#include "io/mesh_io.hpp"
#include "mesh/lookup.hpp"

namespace fracfsi::solid {

namespace {

std::vector<std::string> components(const std::string& option, const std::string& rest, int dim, const char* what) {
  auto parts = split(rest, ',');
  if (int(parts.size()) != dim)
    throw UsageError("option '--" + option + "': expected NAME=" + what + " with " + std::to_string(dim) +
                     " components, got '" + rest + "'");
  return parts;
}

}  // namespace

DisplacementSpec parse_displacement(const std::string& option, const std::string& text, int dim) {
  auto [name, rest] = name_value(option, text);
  DisplacementSpec s;
  s.boundary = name;
  const auto parts = components(option, rest, dim, dim == 2 ? "UX,UY" : "UX,UY,UZ");
  for (int c = 0; c < dim; ++c) {
    if (parts[c] == "free") continue;
    s.value[c] = to_double(option, parts[c]);
    s.fixed[c] = true;
  }
  return s;
}

TractionSpec parse_traction(const std::string& option, const std::string& text, int dim) {
  auto [name, rest] = name_value(option, text);
  TractionSpec s;
  s.boundary = name;
  const auto parts = components(option, rest, dim, dim == 2 ? "TX,TY" : "TX,TY,TZ");
  for (int c = 0; c < dim; ++c) s.traction[c] = to_double(option, parts[c]);
  return s;
}

void check_load_boundaries(const Mesh& mesh, const LoadCase& loads, const std::string& source) {
  for (const DisplacementSpec& s : loads.displace) boundary_facets(mesh, s.boundary, source + ": option '--displace'");
  for (const TractionSpec& s : loads.traction) boundary_facets(mesh, s.boundary, source + ": option '--traction'");
}

DirichletBC dirichlet_conditions(const Mesh& mesh, const LoadCase& loads) {
  DirichletBC bc;
  const int d = mesh.dim;
  for (const DisplacementSpec& s : loads.displace)
    for (Index p : boundary_nodes(mesh, s.boundary))
      for (int c = 0; c < d; ++c)
        if (s.fixed[c]) bc.set(p * d + c, s.value[c]);
  return bc;
}

Vector external_forces(const Mesh& mesh, const LoadCase& loads) {
  const int d = mesh.dim;
  AssemblyOptions opt;
  opt.components = d;
  Vector f = Vector::Zero(mesh.num_points() * d);
  for (const TractionSpec& t : loads.traction) {
    const Eigen::Vector3d tv = t.traction;
    f += boundary_traction_vector(mesh, t.boundary, [tv](const Eigen::Vector3d&, const Eigen::Vector3d&) { return tv; },
                                  opt);
  }
  if (loads.body_force.norm() > 0) {
    const Eigen::Vector3d b = loads.body_force;
    f += vector_load_vector(mesh, [b](const Eigen::Vector3d&) { return b; }, opt);
  }
  if (loads.nodal_force.size() > 0)
    for (Index p = 0; p < mesh.num_points(); ++p)
      for (int c = 0; c < d; ++c) f[p * d + c] += loads.nodal_force(p, c);
  return f;
}

Eigen::MatrixXd read_nodal_force(const std::string& path, const Mesh& mesh) {
  const h5::File f = h5::File::open_read(path);
  const Field fld = read_field(f, "force", mesh);
  const std::string ds = "/fields/force";
  if (fld.location != Location::Point) throw InputError(f.where(ds) + "expected a point field (location = point)");
  const int d = mesh.dim;
  if (fld.components() != d && fld.components() != 3)
    throw InputError(f.where(ds) + "wrong shape, expected " + std::to_string(d) + " (or 3) columns, found " +
                     std::to_string(fld.components()));
  if (fld.units != "N" && fld.units != "N/m" && fld.units != "1")
    throw InputError(f.where(ds) + "units '" + fld.units + "', expected N (nodal forces; N/m in 2D)");
  Eigen::MatrixXd F = fld.values.leftCols(d);
  if (fld.components() == 3 && d == 2 && fld.values.col(2).cwiseAbs().maxCoeff() > 0)
    throw InputError(f.where(ds) + "2D mesh but the z column of the force is not zero");
  return F;
}

}  // namespace fracfsi::solid
