#include "solidgeo/polygon_mesher.hpp"

#include <gmsh.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "base/error.hpp"

namespace fracfsi::solid {

Mesh mesh_polygons(GmshSession& session, const std::vector<LabeledPolygon>& polys, const PolygonMeshSpec& spec) {
  namespace geo = gmsh::model::geo;
  session.new_model("polygons");
  const bool refine = !spec.refine_toward.empty();
  const double lc = refine ? spec.sizes.h_far : spec.h_uniform;
  struct Edge {
    int line;
    P2 a, b;
    const std::vector<std::string>* names;
  };
  std::vector<int> surfaces;
  std::vector<std::vector<Edge>> edges(polys.size());
  std::vector<int> refine_lines;
  double max_len = 0;
  for (std::size_t k = 0; k < polys.size(); ++k) {
    const auto& p = polys[k];
    std::vector<int> pts, lines;
    for (const auto& v : p.v)
      pts.push_back(spec.dim == 2 ? geo::addPoint(v[0], v[1], 0, lc) : geo::addPoint(v[0], 0, v[1], lc));
    for (std::size_t e = 0; e < p.v.size(); ++e) {
      const int l = geo::addLine(pts[e], pts[(e + 1) % pts.size()]);
      lines.push_back(l);
      const P2 a = p.v[e], b = p.v[(e + 1) % p.v.size()];
      edges[k].push_back({l, a, b, &p.edge_names[e]});
      max_len = std::max(max_len, std::hypot(b[0] - a[0], b[1] - a[1]));
      for (const auto& n : p.edge_names[e])
        if (std::find(spec.refine_toward.begin(), spec.refine_toward.end(), n) != spec.refine_toward.end())
          refine_lines.push_back(l);
    }
    surfaces.push_back(geo::addPlaneSurface({geo::addCurveLoop(lines)}));
  }
  std::vector<EntityNames> cells, facets;
  if (spec.dim == 2) {
    geo::synchronize();
    for (std::size_t k = 0; k < polys.size(); ++k) {
      cells.push_back({surfaces[k], {polys[k].name}});
      for (const auto& e : edges[k]) facets.push_back({e.line, *e.names});
    }
  } else {
    std::vector<gmsh::vectorpair> out(polys.size());
    for (std::size_t k = 0; k < polys.size(); ++k) geo::extrude({{2, surfaces[k]}}, 0, spec.width, 0, out[k]);
    geo::synchronize();
    for (std::size_t k = 0; k < polys.size(); ++k) {
      // out = [top (y = width), volume, lateral surfaces...]; match laterals to edges by bounding box.
      int volume = -1, back = -1;
      std::vector<int> laterals;
      for (const auto& [d, t] : out[k]) {
        if (d == 3) volume = t;
        else if (d == 2 && back < 0) back = t;
        else if (d == 2) laterals.push_back(t);
      }
      if (volume < 0 || back < 0 || laterals.size() != edges[k].size())
        throw SolverError("gmsh: unexpected extrusion result for body '" + polys[k].name + "'");
      cells.push_back({volume, {polys[k].name}});
      facets.push_back({surfaces[k], spec.front_names});
      facets.push_back({back, spec.back_names});
      const double tol = 1e-9 * std::max(max_len, spec.width);
      for (int s : laterals) {
        double x0, y0, z0, x1, y1, z1;
        gmsh::model::getBoundingBox(2, s, x0, y0, z0, x1, y1, z1);
        const Edge* best = nullptr;
        double err_best = std::numeric_limits<double>::infinity();
        for (const auto& e : edges[k]) {
          const double err = std::fabs(x0 - std::min(e.a[0], e.b[0])) + std::fabs(x1 - std::max(e.a[0], e.b[0])) +
                             std::fabs(z0 - std::min(e.a[1], e.b[1])) + std::fabs(z1 - std::max(e.a[1], e.b[1]));
          if (err < err_best) err_best = err, best = &e;
        }
        // gmsh pads bounding boxes slightly; accept a small mismatch relative to the box size.
        if (!best || err_best > 1e-3 * max_len + tol)
          throw SolverError("gmsh: cannot match an extruded face of body '" + polys[k].name + "' to its edge");
        facets.push_back({s, *best->names});
      }
    }
  }
  if (refine) {
    const double h = spec.sizes.h_fracture;
    if (spec.dim == 2) {
      set_size_field({}, refine_lines, {}, int(std::ceil(2.0 * max_len / h)) + 1, spec.sizes);
    } else {
      // gmsh 4.8 samples a SurfacesList face with a point cloud whose density ignores
      // NumPointsPerCurve (hundreds of MB for a few planar faces), so the distance to the planar
      // fracture faces is taken to free points sampling them at spacing <= h_fracture.
      std::vector<int> samples;
      for (std::size_t k = 0; k < polys.size(); ++k)
        for (const auto& e : edges[k]) {
          if (std::find(refine_lines.begin(), refine_lines.end(), e.line) == refine_lines.end()) continue;
          const double len = std::hypot(e.b[0] - e.a[0], e.b[1] - e.a[1]);
          const int ns = int(std::ceil(len / h)), ny = int(std::ceil(spec.width / h));
          for (int i = 0; i <= ns; ++i)
            for (int j = 0; j <= ny; ++j) {
              const double t = double(i) / ns;
              samples.push_back(geo::addPoint(e.a[0] + t * (e.b[0] - e.a[0]), spec.width * j / ny, e.a[1] + t * (e.b[1] - e.a[1])));
            }
        }
      geo::synchronize();
      set_size_field(samples, {}, {}, 20, spec.sizes);
    }
  } else {
    gmsh::option::setNumber("Mesh.MeshSizeFromPoints", 1);
    gmsh::option::setNumber("Mesh.MeshSizeExtendFromBoundary", 1);
    gmsh::option::setNumber("Mesh.MeshSizeFromCurvature", 0);
    gmsh::option::setNumber("Mesh.MeshSizeMin", 0);
    gmsh::option::setNumber("Mesh.MeshSizeMax", spec.h_uniform);
  }
  session.generate(spec.dim, spec.dim == 2 ? "the polygons" : "the extruded polygons");
  return extract_mesh(spec.dim, cells, facets);
}

}  // namespace fracfsi::solid
