#include "reynolds/contact_gap_field.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "base/error.hpp"
#include "io/h5file.hpp"
#include "io/mesh_io.hpp"
#include "mesh/lookup.hpp"
#include "reynolds/fracture_network.hpp"
#include "reynolds/gap_extension.hpp"

namespace fracfsi {

FractureSurface gap_surface(const Mesh& solid, const Eigen::VectorXd& gap, const Eigen::MatrixXd& displacement,
                            const std::string& nonmortar, const std::string& source,
                            const Eigen::VectorXd& constrained) {
  if (solid.dim != 3)
    throw InputError(source + ": the Reynolds surface of a contact state needs a 3D mesh (2D: a channel network)");
  // 1. The facets' triangles, in the solid's node numbers.
  std::vector<std::array<Index, 3>> tris;
  for (Index f : boundary_facets(solid, nonmortar, source)) {
    const auto [blk, r] = solid.locate_facet(f);
    const CellBlock& b = solid.facets[size_t(blk)];
    if (b.type == CellType::Triangle) {
      tris.push_back({b.conn(r, 0), b.conn(r, 1), b.conn(r, 2)});
    } else if (b.type == CellType::Quadrilateral) {
      tris.push_back({b.conn(r, 0), b.conn(r, 1), b.conn(r, 2)});
      tris.push_back({b.conn(r, 0), b.conn(r, 2), b.conn(r, 3)});
    } else {
      throw InputError(source + ": boundary '" + nonmortar + "' has " + cell_type_name(b.type) + " facets");
    }
  }
  if (tris.empty()) throw InputError(source + ": boundary '" + nonmortar + "' is empty");
  // 2. Its own nodes, in the deformed configuration.
  std::map<Index, Index> local;
  for (const auto& t : tris)
    for (Index n : t) local.emplace(n, 0);
  FractureSurface s;
  s.mesh.dim = 3;
  s.mesh.points.resize(Index(local.size()), 3);
  s.aperture.resize(Index(local.size()));
  Index k = 0;
  for (auto& [n, l] : local) {
    l = k;
    s.mesh.points.row(k) = solid.points.row(n);
    for (int c = 0; c < std::min<int>(3, int(displacement.cols())); ++c) s.mesh.points(k, c) += displacement(n, c);
    s.aperture[k] = std::max(gap[n], 0.0);
    ++k;
  }
  CellBlock tb;
  tb.type = CellType::Triangle;
  tb.conn.resize(Index(tris.size()), 3);
  for (size_t t = 0; t < tris.size(); ++t)
    for (int c = 0; c < 3; ++c) tb.conn(Index(t), c) = local[tris[t][size_t(c)]];
  // 3. The rim: edges of exactly one triangle.
  std::map<std::pair<Index, Index>, int> edges;
  for (Index t = 0; t < tb.size(); ++t)
    for (int c = 0; c < 3; ++c) {
      Index a = tb.conn(t, c), b = tb.conn(t, (c + 1) % 3);
      edges[{std::min(a, b), std::max(a, b)}]++;
    }
  CellBlock rim;
  rim.type = CellType::Line;
  std::vector<std::pair<Index, Index>> once;
  for (const auto& [e, count] : edges)
    if (count == 1) once.push_back(e);
  rim.conn.resize(Index(once.size()), 2);
  for (size_t i = 0; i < once.size(); ++i) rim.conn(Index(i), 0) = once[i].first, rim.conn(Index(i), 1) = once[i].second;
  s.mesh.cells = {tb};
  s.mesh.facets = {rim};
  auto& ids = s.mesh.boundaries["rim"];
  for (Index i = 0; i < rim.size(); ++i) ids.push_back(i);
  s.plane.assign(tris.size(), 0);
  if (constrained.size() > 0) {  // nodes without a contact row: the gap of their neighbours
    std::vector<char> defined(local.size(), 0);
    for (const auto& [node, l] : local) defined[std::size_t(l)] = constrained[node] > 0.5;
    std::vector<double> a(s.aperture.data(), s.aperture.data() + s.aperture.size());
    extend_from_defined(a, s.mesh, defined, source + ": boundary '" + nonmortar + "'");
    for (size_t k = 0; k < a.size(); ++k) s.aperture[Index(k)] = a[k];
  }
  return s;
}

std::vector<std::string> contact_pairs_of(const std::string& path) {
  const h5::File f = h5::File::open_read(path);
  if (!f.exists("/results/contact_force"))
    throw InputError(path + ": no /results/contact_force: not a solve-contact output or fsi-step state (or name the "
                     "pairs with --contact MORTAR:NONMORTAR)");
  return f.children("/results/contact_force");
}

FractureSurface read_contact_gap(const std::string& path, const std::vector<std::string>& pairs) {
  const Mesh solid = read_mesh(path);
  const h5::File f = h5::File::open_read(path);
  for (const char* name : {"gap", "displacement"})
    if (!has_field(f, name)) throw InputError(path + ": /fields/" + name + " missing (a solve-contact output has it)");
  const Field gap = read_field(f, "gap", solid), u = read_field(f, "displacement", solid);
  if (gap.location != Location::Point || gap.components() != 1)
    throw InputError(path + ": /fields/gap must be a scalar point field");
  if (u.location != Location::Point || u.components() != solid.dim)
    throw InputError(path + ": /fields/displacement must be a point field with " + std::to_string(solid.dim) +
                     " components");
  const Eigen::VectorXd constrained = read_constrained(f, solid, gap.values.col(0));
  const Eigen::VectorXd active =
      has_field(f, "active") ? Eigen::VectorXd(read_field(f, "active", solid).values.col(0)) : Eigen::VectorXd();
  std::vector<std::string> nonmortars;
  for (const std::string& pair : pairs) {
    const auto colon = pair.find(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == pair.size())
      throw InputError(path + ": contact pair '" + pair + "' is not MORTAR:NONMORTAR");
    nonmortars.push_back(pair.substr(colon + 1));
  }
  return contact_gap_surface(solid, gap.values.col(0), active, constrained, u.values, nonmortars, path);
}

FractureSurface contact_gap_surface(const Mesh& solid, Eigen::VectorXd gap, const Eigen::VectorXd& active,
                                    const Eigen::VectorXd& constrained, const Eigen::MatrixXd& displacement,
                                    const std::vector<std::string>& nonmortars, const std::string& source) {
  // Contact: the active nodes, whose deformed gap is 0 only to round-off (|g| ~ 1e-19 m seen), and
  // gaps within the contact solve's tolerance (1e-9 of the largest, solid/semismooth_newton): an
  // open triangle of a ~ 1e-19 m has T ~ 1e-57 and makes the Reynolds matrix singular in floating point.
  const double round_off = 1e-9 * gap.cwiseAbs().maxCoeff();
  for (Index i = 0; i < gap.size(); ++i)
    if ((active.size() && active[i] > 0.5) || std::abs(gap[i]) <= round_off) gap[i] = 0;
  std::vector<std::pair<std::string, FractureSurface>> planes;
  for (const std::string& nonmortar : nonmortars)
    planes.emplace_back(nonmortar, gap_surface(solid, gap, displacement, nonmortar, source, constrained));
  if (planes.empty()) throw InputError(source + ": no contact pair");
  const double size = (solid.points.colwise().maxCoeff() - solid.points.colwise().minCoeff()).maxCoeff();
  return merge_fracture_planes(planes, 1e-9 * std::max(size, 1e-300));
}

}  // namespace fracfsi
