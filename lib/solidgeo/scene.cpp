#include "solidgeo/scene.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "base/error.hpp"
#include "base/resources.hpp"
#include "io/mesh_io.hpp"
#include "io/operator_io.hpp"
#include "mesh/validate.hpp"
#include "solidgeo/benchmark.hpp"
#include "solidgeo/polygon_mesher.hpp"
#include "solidgeo/rough_scene.hpp"

namespace fracfsi::solid {

namespace {

std::string fmt(const char* f, double a, double b = 0, double c = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

bool is_benchmark(const std::string& s) { return s == "benchmark2d" || s == "benchmark3d"; }

}  // namespace

namespace {

void add_region_reports(SceneResult& res, const Mesh& m, const std::vector<std::string>& regions, const std::string& unit) {
  for (const auto& name : regions) {
    const RegionQuality q = region_quality(m, name);
    res.results.push_back({"volume_" + name, q.measure, unit});
    res.results.push_back({"cells_" + name, double(q.cells), "1"});
    res.results.push_back({"quality_min_" + name, q.min_quality, "1"});
    res.results.push_back({"quality_mean_" + name, q.mean_quality, "1"});
  }
}

void add_checks(SceneResult& res, const std::string& unit) {
  for (const auto& c : res.checks) {
    res.results.push_back({"check_closed_" + c.name, c.closed ? 1.0 : 0.0, "1"});
    res.results.push_back({"check_outward_" + c.name, c.outward ? 1.0 : 0.0, "1"});
    res.results.push_back({"check_self_intersecting_" + c.name, c.self_intersecting ? 1.0 : 0.0, "1"});
    res.results.push_back({"boundary_measure_" + c.name, c.measure, unit});
  }
}

double region_measure(const Mesh& m, const std::string& r) { return region_quality(m, r).measure; }

void check_named(const Mesh& m, const std::string& what) {
  for (const auto& [name, ids] : m.boundaries)
    if (ids.empty()) throw SolverError(what + ": boundary '" + name + "' is empty");
  for (const auto& [name, ids] : m.regions)
    if (ids.empty()) throw SolverError(what + ": region '" + name + "' is empty");
  try {
    validate_mesh(m, what);
  } catch (const InputError& e) {
    throw SolverError(e.what());
  }
}

SceneResult build_benchmark(const SceneRequest& r, const Logger& log) {
  SceneResult res;
  res.scene = r.scene;
  BenchmarkParams bp;
  bp.dim = r.scene == "benchmark2d" ? 2 : 3;
  bp.length = r.size[0];
  if (bp.dim == 2) bp.height = r.size[1];
  else bp.width = r.size[1], bp.height = r.size[2];
  bp.aperture = r.aperture;
  bp.x_intersection = r.x_intersection;
  bp.angle_upper = r.angle_upper, bp.angle_lower = r.angle_lower;
  // 1. Layout and its checks (CGAL on the polygons: simple, counter-clockwise, pairwise disjoint).
  const BenchmarkLayout lay = benchmark_layout(bp);
  for (const auto& b : lay.bodies) res.checks.push_back(check_polygon(b));
  const BodyCheck fluid_check = check_polygon(lay.fluid);
  for (const auto& c : res.checks) require_valid(c);
  require_valid(fluid_check);
  for (const auto& [a, b] : intersecting_polygons(lay.bodies))
    throw SolverError("bodies '" + a + "' and '" + b + "' intersect");
  double poly_area = 0;
  for (const auto& b : lay.bodies) poly_area += polygon_area(b);
  const double box2 = bp.length * bp.height;
  log(fmt("layout: solid %.6g mm^2 + channels %.6g mm^2 = box %.6g mm^2", 1e6 * poly_area, 1e6 * polygon_area(lay.fluid),
          1e6 * box2));
  // 2. Solid mesh refined toward the channel walls.
  GmshSession gmsh(r.verbose);
  PolygonMeshSpec spec;
  spec.dim = bp.dim;
  spec.width = bp.width;
  spec.sizes = r.sizes;
  spec.refine_toward = {"upper_plate_fracture", "wedge_upper_fracture", "wedge_lower_fracture", "lower_plate_fracture"};
  spec.front_names = {"front"};
  spec.back_names = {"back"};
  auto t0 = std::chrono::steady_clock::now();
  res.solid = mesh_polygons(gmsh, lay.bodies, spec);
  const double t_solid = seconds_since(t0);
  log(fmt("solid mesh: %.0f cells (%.2f s)", double(res.solid.num_cells()), t_solid));
  t0 = std::chrono::steady_clock::now();
  check_named(res.solid, "solid mesh");
  std::vector<std::string> names;
  for (const auto& b : lay.bodies) names.push_back(b.name);
  // 3D: the bodies' boundary triangulations through CGAL Polygon_mesh_processing as well.
  if (bp.dim == 3) {
    res.checks.clear();
    std::vector<BodySurface> surf;
    for (const auto& n : names) surf.push_back(region_boundary(res.solid, n));
    for (const auto& s : surf) res.checks.push_back(check_surface(s));
    for (const auto& c : res.checks) require_valid(c);
    for (const auto& [a, b] : intersecting_surfaces(surf)) throw SolverError("bodies '" + a + "' and '" + b + "' intersect");
  }
  log(fmt("checks (%.2f s)", seconds_since(t0)));
  const std::string unit = bp.dim == 2 ? "m^2" : "m^3";
  add_region_reports(res, res.solid, names, unit);
  add_checks(res, unit);
  double solid_measure = 0;
  for (const auto& n : names) solid_measure += region_measure(res.solid, n);
  const double box = bp.dim == 2 ? box2 : box2 * bp.width;
  // 3. Body-fitted fluid mesh of the channels.
  double fluid_measure = bp.dim == 2 ? polygon_area(lay.fluid) : polygon_area(lay.fluid) * bp.width;
  if (r.fluid) {
    PolygonMeshSpec fs;
    fs.dim = bp.dim;
    fs.width = bp.width;
    fs.h_uniform = r.h_fluid;
    fs.front_names = {"walls", "front"};
    fs.back_names = {"walls", "back"};
    t0 = std::chrono::steady_clock::now();
    res.fluid = mesh_polygons(gmsh, {lay.fluid}, fs);
    res.has_fluid = true;
    check_named(res.fluid, "fluid mesh");
    fluid_measure = region_measure(res.fluid, "fluid");
    const RegionQuality q = region_quality(res.fluid, "fluid");
    res.fluid_results = {{"volume_fluid", fluid_measure, unit},
                         {"cells_fluid", double(q.cells), "1"},
                         {"quality_min_fluid", q.min_quality, "1"},
                         {"quality_mean_fluid", q.mean_quality, "1"},
                         {"box_volume", box, unit},
                         {"mesh_time", seconds_since(t0), "s"}};
  }
  res.volume_error = std::fabs(solid_measure + fluid_measure - box) / box;
  res.results.push_back({"volume_solid", solid_measure, unit});
  res.results.push_back({"volume_channels", fluid_measure, unit});
  res.results.push_back({"box_volume", box, unit});
  res.results.push_back({"volume_relative_error", res.volume_error, "1"});
  res.results.push_back({"mesh_time", t_solid, "s"});
  res.layout = {{"length", bp.length}, {"height", bp.height}, {"aperture", bp.aperture},
                {"x_intersection", bp.x_intersection}, {"angle_upper_deg", bp.angle_upper},
                {"angle_lower_deg", bp.angle_lower}, {"h_fracture", r.sizes.h_fracture}, {"h_far", r.sizes.h_far},
                {"grading", r.sizes.grading}};
  if (bp.dim == 3) res.layout["width"] = bp.width;
  if (r.fluid) res.layout["h_fluid"] = r.h_fluid;
  res.decisions["benchmark channels"] = fmt("aperture %.3g mm for all three channels, branches at %.3g and %.3g degrees",
                                            1e3 * bp.aperture, bp.angle_upper, bp.angle_lower) +
                                        fmt(" meeting the main channel's centre line at x = %.3g mm", 1e3 * bp.x_intersection);
  res.summary = std::to_string(res.solid.num_cells()) + " " + cell_type_name(res.solid.cell_block().type) +
                " cells in 3 bodies" +
                (res.has_fluid ? ", fluid " + std::to_string(res.fluid.num_cells()) + " cells" : std::string()) +
                fmt(", solid + channels = box within %.2e", res.volume_error);
  return res;
}

// The top and bottom bodies' fracture faces face the wedge left of x_tip and each other right of
// it: their parts get names of their own (..._branch, ..._main; the whole faces keep theirs), so
// that each contact pair of docs/geometry.md projects onto the one surface in front of it.
void split_at_wedge_tip(Mesh& m, double x_tip) {
  for (const char* face : {"top_body_fracture", "bottom_body_fracture"}) {
    std::vector<Index> branch, main;
    for (Index f : m.boundaries.at(face)) {
      const auto [b, r] = m.locate_facet(f);
      double x = 0;
      const auto& conn = m.facets[b].conn;
      for (Index a = 0; a < conn.cols(); ++a) x += m.points(conn(r, a), 0);
      (x / double(conn.cols()) < x_tip ? branch : main).push_back(f);
    }
    m.boundaries[std::string(face) + "_branch"] = std::move(branch);
    m.boundaries[std::string(face) + "_main"] = std::move(main);
  }
}

// The box sides per body (BODY_left, ...): the bodies share no nodes, so a facet's body is its
// first node's. Lets a scene hold one body (the wedge) without holding the others.
void split_sides_by_body(Mesh& m) {
  std::vector<int> body(std::size_t(m.num_points()), -1);
  std::vector<std::string> names;
  for (const auto& [name, cells] : m.regions) {
    for (Index c : cells) {
      const auto [b, r] = m.locate_cell(c);
      for (Index a = 0; a < m.cells[b].conn.cols(); ++a) body[std::size_t(m.cells[b].conn(r, a))] = int(names.size());
    }
    names.push_back(name);
  }
  for (const char* side : {"left", "right", "front", "back", "top", "bottom"}) {
    auto it = m.boundaries.find(side);
    if (it == m.boundaries.end()) continue;
    std::map<int, std::vector<Index>> parts;
    for (Index f : it->second) {
      const auto [b, r] = m.locate_facet(f);
      parts[body[std::size_t(m.facets[b].conn(r, 0))]].push_back(f);
    }
    for (auto& [k, facets] : parts)
      if (k >= 0) m.boundaries[names[std::size_t(k)] + "_" + side] = std::move(facets);
  }
}

SceneResult build_rough3(const SceneRequest& r, const std::vector<rough::FracturePair>& fr, const Logger& log) {
  SceneResult res;
  res.scene = r.scene;
  RoughSceneParams p;
  p.lx = r.size[0], p.ly = r.size[1], p.lz = r.size[2];
  p.x_intersection = r.x_intersection;
  p.angle_upper = r.angle_upper, p.angle_lower = r.angle_lower;
  p.min_aperture = r.min_aperture;
  p.tip_thickness = r.tip_thickness;
  p.origin = r.origin, p.origin_given = r.origin_given;
  p.sizes = r.sizes;
  // 1. Heights of the four rough faces on the face grid; the wedge tip.
  const RoughLayout lay = rough_layout(p, fr);
  for (const auto& n : lay.notes) {
    const auto colon = n.find(':');
    res.decisions["rough3 " + n.substr(0, colon)] = n.substr(colon + 2);
  }
  log(fmt("face grid %g x %g cells, wedge tip at x = %.4g mm", lay.nx, lay.ny, 1e3 * lay.x_tip));
  // 2. Closed body triangulations, checked with CGAL.
  GmshSession gmsh(r.verbose);
  auto t0 = std::chrono::steady_clock::now();
  const std::vector<BodySurface> bodies = rough_body_surfaces(gmsh, lay, p);
  const double t_faces = seconds_since(t0);
  for (const auto& b : bodies) res.checks.push_back(check_surface(b));
  for (const auto& c : res.checks) require_valid(c);
  for (const auto& [a, b] : intersecting_surfaces(bodies)) throw SolverError("bodies '" + a + "' and '" + b + "' intersect");
  // 3. Tetrahedra refined toward the rough faces.
  t0 = std::chrono::steady_clock::now();
  res.solid = mesh_body_surfaces(gmsh, bodies, r.sizes);
  const double t_vol = seconds_since(t0);
  check_named(res.solid, "solid mesh");
  split_at_wedge_tip(res.solid, lay.x_tip);
  split_sides_by_body(res.solid);
  std::vector<std::string> names;
  for (const auto& b : bodies) names.push_back(b.name);
  add_region_reports(res, res.solid, names, "m^3");
  add_checks(res, "m^3");
  double solid = 0;
  for (const auto& n : names) solid += region_measure(res.solid, n);
  const double box = p.lx * p.ly * p.lz;
  res.volume_error = std::fabs(solid + lay.void_volume - box) / box;
  // the meshed bodies against the face-grid integrals
  double worst = 0;
  for (std::size_t b = 0; b < 3; ++b)
    worst = std::max(worst, std::fabs(region_measure(res.solid, names[b]) - lay.volumes[b]) / box);
  res.results.push_back({"volume_solid", solid, "m^3"});
  res.results.push_back({"void_volume", lay.void_volume, "m^3"});
  res.results.push_back({"box_volume", box, "m^3"});
  res.results.push_back({"volume_relative_error", res.volume_error, "1"});
  res.results.push_back({"body_volume_vs_heightfields", worst, "1"});
  res.results.push_back({"wedge_tip_x", lay.x_tip, "m"});
  res.results.push_back({"x_intersection", lay.x_intersection, "m"});
  res.results.push_back({"lifted_nodes", double(lay.lifted[0] + lay.lifted[1] + lay.lifted[2]), "1"});
  res.results.push_back({"face_time", t_faces, "s"});
  res.results.push_back({"mesh_time", t_vol, "s"});
  res.layout = {{"length", p.lx}, {"width", p.ly}, {"height", p.lz}, {"x_intersection", lay.x_intersection},
                {"x_tip", lay.x_tip}, {"tip_thickness", lay.tip_thickness}, {"angle_upper_deg", p.angle_upper},
                {"angle_lower_deg", p.angle_lower}, {"min_aperture", p.min_aperture},
                {"face_grid_nx", double(lay.nx)}, {"face_grid_ny", double(lay.ny)},
                {"origin_x", r.origin_given ? p.origin[0] : fr[0].upper.x0},
                {"origin_y", r.origin_given ? p.origin[1] : fr[0].upper.y0}, {"h_fracture", r.sizes.h_fracture},
                {"h_far", r.sizes.h_far}, {"grading", r.sizes.grading}};
  res.summary = std::to_string(res.solid.num_cells()) + " tetrahedra in 3 bodies" +
                fmt(", bodies + void = box within %.2e", res.volume_error);
  return res;
}

}  // namespace

SceneResult build_scene(const SceneRequest& r, const std::vector<rough::FracturePair>& fractures, const Logger& log) {
  if (is_benchmark(r.scene) && !fractures.empty())
    throw UsageError("scene " + r.scene + " takes no fracture surfaces (it has flat walls)");
  try {
    return is_benchmark(r.scene) ? build_benchmark(r, log) : build_rough3(r, fractures, log);
  } catch (const std::string& e) {  // the gmsh API throws its error messages as strings
    throw SolverError("gmsh: " + e);
  }
}

namespace {
void write_numbers(h5::File& f, const std::vector<SceneNumber>& v) {
  for (const auto& n : v) write_result(f, n.name, {n.value}, n.units.empty() ? "1" : n.units);
}
void write_layout(h5::File& f, const SceneResult& s) {
  f.make_groups("/scene");
  f.set_attr("/scene", "name", s.scene);
  for (const auto& [k, v] : s.layout) f.set_attr("/scene", k, v);
}
}  // namespace

void write_solid(h5::File& f, const SceneResult& s) {
  write_mesh(f, s.solid);
  write_numbers(f, s.results);
  write_layout(f, s);
}

void write_fluid(h5::File& f, const SceneResult& s) {
  write_mesh(f, s.fluid);
  write_numbers(f, s.fluid_results);
  write_layout(f, s);
}

}  // namespace fracfsi::solid
