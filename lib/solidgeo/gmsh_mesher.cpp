#include "solidgeo/gmsh_mesher.hpp"

#include <gmsh.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "base/error.hpp"
#include "mesh/orientation.hpp"
#include "mesh/quality.hpp"

namespace fracfsi::solid {

namespace {

std::string last_gmsh_error() {
  std::string e;
  try {
    gmsh::logger::getLastError(e);
  } catch (...) {
  }
  return e;
}

}  // namespace

GmshSession::GmshSession(bool verbose) {
  gmsh::initialize(0, nullptr, false);
  gmsh::option::setNumber("General.Terminal", verbose ? 1 : 0);
  gmsh::option::setNumber("General.Verbosity", verbose ? 5 : 1);
  gmsh::option::setNumber("General.NumThreads", 1);
  gmsh::option::setNumber("Mesh.Algorithm", 6);    // Frontal-Delaunay 2D
  gmsh::option::setNumber("Mesh.Algorithm3D", 10);  // HXT (one thread): better slivers than Delaunay here
  gmsh::option::setNumber("Mesh.Optimize", 1);
  gmsh::option::setNumber("Mesh.RandomSeed", 1);
}

GmshSession::~GmshSession() {
  try {
    gmsh::finalize();
  } catch (...) {
  }
}

void GmshSession::new_model(const std::string& name) {
  gmsh::clear();
  gmsh::model::add(name);
}

void GmshSession::generate(int dim, const std::string& what) {
  try {
    gmsh::model::mesh::generate(dim);
  } catch (const std::exception& e) {
    throw SolverError("gmsh failed to mesh " + what + ": " + e.what());
  } catch (const std::string& e) {
    throw SolverError("gmsh failed to mesh " + what + ": " + e);
  } catch (...) {
    throw SolverError("gmsh failed to mesh " + what + ": " + last_gmsh_error());
  }
  const std::string e = last_gmsh_error();
  if (!e.empty() && e.find("No elements in") != std::string::npos) throw SolverError("gmsh failed to mesh " + what + ": " + e);
}

void set_size_field(const std::vector<int>& points, const std::vector<int>& curves, const std::vector<int>& surfaces,
                    int samples, const SizeSpec& s) {
  namespace fld = gmsh::model::mesh::field;
  const int d = fld::add("Distance");
  auto dbl = [](const std::vector<int>& v) { return std::vector<double>(v.begin(), v.end()); };
  if (!points.empty()) fld::setNumbers(d, "PointsList", dbl(points));
  if (!curves.empty()) fld::setNumbers(d, "CurvesList", dbl(curves));
  if (!surfaces.empty()) fld::setNumbers(d, "SurfacesList", dbl(surfaces));
  fld::setNumber(d, "NumPointsPerCurve", std::max(20, samples));
  const int t = fld::add("Threshold");
  fld::setNumber(t, "InField", d);
  fld::setNumber(t, "SizeMin", s.h_fracture);
  fld::setNumber(t, "SizeMax", s.h_far);
  fld::setNumber(t, "DistMin", s.h_fracture);
  fld::setNumber(t, "DistMax", s.dist_max());
  fld::setAsBackgroundMesh(t);
  gmsh::option::setNumber("Mesh.MeshSizeExtendFromBoundary", 0);
  gmsh::option::setNumber("Mesh.MeshSizeFromPoints", 0);
  gmsh::option::setNumber("Mesh.MeshSizeFromCurvature", 0);
  gmsh::option::setNumber("Mesh.MeshSizeMin", s.h_fracture);
  gmsh::option::setNumber("Mesh.MeshSizeMax", s.h_far);
}

Mesh extract_mesh(int dim, const std::vector<EntityNames>& cells, const std::vector<EntityNames>& facets) {
  const int cell_type = dim == 2 ? 2 : 4, facet_type = dim == 2 ? 1 : 2;
  const int kc = dim == 2 ? 3 : 4, kf = dim == 2 ? 2 : 3;
  std::vector<std::size_t> all_tags;
  std::vector<double> all_xyz, par;
  gmsh::model::mesh::getNodes(all_tags, all_xyz, par, -1, -1, false, false);
  std::size_t max_tag = 0;
  for (auto t : all_tags) max_tag = std::max(max_tag, t);
  std::vector<Index> index(max_tag + 1, -1);
  Mesh m;
  m.dim = dim;
  std::vector<std::size_t> cell_nodes, facet_nodes;
  auto collect = [&](int edim, int type, const std::vector<EntityNames>& ents, std::vector<std::size_t>& nodes,
                     std::map<std::string, std::vector<Index>>& sets) {
    for (const auto& e : ents) {
      std::vector<std::size_t> et, nt;
      gmsh::model::mesh::getElementsByType(type, et, nt, e.tag);
      const int k = edim == dim ? kc : kf;
      const Index first = Index(nodes.size() / k);
      nodes.insert(nodes.end(), nt.begin(), nt.end());
      for (const auto& n : e.names) {
        auto& ids = sets[n];
        for (Index i = 0; i < Index(nt.size() / k); ++i) ids.push_back(first + i);
      }
    }
  };
  collect(dim, cell_type, cells, cell_nodes, m.regions);
  collect(dim - 1, facet_type, facets, facet_nodes, m.boundaries);
  // Nodes: those referenced, numbered in ascending gmsh tag order.
  std::vector<char> need(max_tag + 1, 0);
  for (auto t : cell_nodes) need.at(t) = 1;
  for (auto t : facet_nodes) need.at(t) = 1;
  std::vector<std::size_t> pos(max_tag + 1, 0);
  for (std::size_t k = 0; k < all_tags.size(); ++k) pos[all_tags[k]] = k;
  Index n = 0;
  for (std::size_t t = 0; t <= max_tag; ++t)
    if (need[t]) index[t] = n++;
  m.points.resize(n, 3);
  for (std::size_t t = 0; t <= max_tag; ++t)
    if (need[t]) {
      const std::size_t k = pos[t];
      for (int c = 0; c < 3; ++c) m.points(index[t], c) = dim == 2 && c == 2 ? 0.0 : all_xyz[3 * k + c];
    }
  auto block = [&](CellType type, int k, const std::vector<std::size_t>& nodes) {
    CellBlock b;
    b.type = type;
    b.conn.resize(Index(nodes.size() / k), k);
    for (Index r = 0; r < b.conn.rows(); ++r)
      for (int a = 0; a < k; ++a) b.conn(r, a) = index[nodes[r * k + a]];
    return b;
  };
  m.cells.push_back(block(dim == 2 ? CellType::Triangle : CellType::Tetrahedron, kc, cell_nodes));
  if (!facet_nodes.empty()) m.facets.push_back(block(dim == 2 ? CellType::Line : CellType::Triangle, kf, facet_nodes));
  for (auto* sets : {&m.regions, &m.boundaries})
    for (auto& [name, ids] : *sets) {
      std::sort(ids.begin(), ids.end());
      ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    }
  orient_mesh(m);
  return m;
}

void orient_mesh(Mesh& m) {
  for (auto& b : m.cells) orient_cells_positive(m.points, b);
  const std::vector<FacetCells> adj = orient_facets_outward(m);
  for (Index f = 0; f < Index(adj.size()); ++f)
    if (adj[std::size_t(f)].count == 0)
      throw SolverError("mesh: boundary facet " + std::to_string(f) + " bounds no cell");
}

RegionQuality region_quality(const Mesh& m, const std::string& region) {
  RegionQuality q;
  auto it = m.regions.find(region);
  if (it == m.regions.end() || m.cells.empty()) return q;
  q.min_quality = std::numeric_limits<double>::infinity();
  q.min_h = std::numeric_limits<double>::infinity();
  double sum = 0;
  for (Index id : it->second) {
    const auto [blk, row] = m.locate_cell(id);
    const CellBlock& b = m.cells[blk];
    const double qual = cell_quality(m, b, row), h = cell_diameter(m, b, row);
    q.measure += cell_measure(m, b, row);
    q.min_quality = std::min(q.min_quality, qual);
    sum += qual;
    q.min_h = std::min(q.min_h, h);
    q.max_h = std::max(q.max_h, h);
    ++q.cells;
  }
  q.mean_quality = q.cells ? sum / double(q.cells) : 0;
  return q;
}

}  // namespace fracfsi::solid
